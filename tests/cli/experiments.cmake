# CLI tests of `dustcake compress` and `dustcake wave AGGREGATE` (exit codes, JSON keys, error messages).
set(_exp_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_experiments)
file(MAKE_DIRECTORY ${_exp_dir})
set(_dc $<TARGET_FILE:dustcake_cli>)

add_test(NAME cli.experiments.build_cake COMMAND ${_dc} aggregate build bpca --grains 40 --seed 3 -o ${_exp_dir}/cake.h5)
set_tests_properties(cli.experiments.build_cake PROPERTIES LABELS unit FIXTURES_SETUP exp_cake)

add_test(NAME cli.experiments.compress_json
         COMMAND ${_dc} compress ${_exp_dir}/cake.h5 --walls flat --speed 2m/s --start-contacts 1 --max-time 1e-6s
                 --sample 5nm -o ${_exp_dir}/c.csv --h5 ${_exp_dir}/c.h5 --plot ${_exp_dir}/c.svg --json)
set_tests_properties(cli.experiments.compress_json PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  PASS_REGULAR_EXPRESSION "\"grains\": 40,.*\"curve\": \\[.*\"pressure_Pa\": [-0-9.e]+,.*\"filling_factor\": 0\\.[0-9]+")

add_test(NAME cli.experiments.compress_checkpoint
         COMMAND ${_dc} compress ${_exp_dir}/cake.h5 --speed 2m/s --start-contacts 1 --stop-after 3000
                 --checkpoint ${_exp_dir}/ck.h5 -o ${_exp_dir}/part.csv)
set_tests_properties(cli.experiments.compress_checkpoint PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  FIXTURES_SETUP exp_ck PASS_REGULAR_EXPRESSION "stopped early \\(resume with --resume")
add_test(NAME cli.experiments.compress_resume
         COMMAND ${_dc} compress --resume ${_exp_dir}/ck.h5 --max-time 1e-6s -o ${_exp_dir}/rest.csv --json)
set_tests_properties(cli.experiments.compress_resume PROPERTIES LABELS unit FIXTURES_REQUIRED exp_ck
  PASS_REGULAR_EXPRESSION "\"steps\": [0-9]+,.*\"curve\"")

add_test(NAME cli.experiments.wave_json
         COMMAND ${_dc} wave ${_exp_dir}/cake.h5 --force 5e-8N --duration 2e-7s --json)
set_tests_properties(cli.experiments.wave_json PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  PASS_REGULAR_EXPRESSION "\"runs\": \\[.*\"far_mean_speed_m_per_s\":.*\"profile\":.*\"speed_vs_filling_factor\"")
add_test(NAME cli.experiments.wave_chain_still_works COMMAND ${_dc} wave chain --grains 10 --json)
set_tests_properties(cli.experiments.wave_chain_still_works PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"sound_speed_measured_m_per_s\"")

# Errors: InputError -> exit code 2 with a message naming the parameter; IoError -> 1.
add_test(NAME cli.experiments.bad_walls COMMAND ${_dc} compress ${_exp_dir}/cake.h5 --walls round -o ${_exp_dir}/x.csv)
set_tests_properties(cli.experiments.bad_walls PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  PASS_REGULAR_EXPRESSION "invalid --walls = round; allowed: grains")
add_test(NAME cli.experiments.bad_walls_code COMMAND ${_dc} compress ${_exp_dir}/cake.h5 --walls round -o ${_exp_dir}/x.csv)
set_tests_properties(cli.experiments.bad_walls_code PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake WILL_FAIL TRUE)
add_test(NAME cli.experiments.bad_speed COMMAND ${_dc} compress ${_exp_dir}/cake.h5 --speed 5kg -o ${_exp_dir}/x.csv)
set_tests_properties(cli.experiments.bad_speed PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake PASS_REGULAR_EXPRESSION "--speed")
add_test(NAME cli.experiments.no_file COMMAND ${_dc} compress -o ${_exp_dir}/x.csv)
set_tests_properties(cli.experiments.no_file PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "AGGREGATE")
add_test(NAME cli.experiments.bad_resume COMMAND ${_dc} compress --resume ${_exp_dir}/cake.h5 -o ${_exp_dir}/x.csv)
set_tests_properties(cli.experiments.bad_resume PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  PASS_REGULAR_EXPRESSION "not a dustcake checkpoint")
add_test(NAME cli.experiments.wave_bad_force COMMAND ${_dc} wave ${_exp_dir}/cake.h5 --force 5m)
set_tests_properties(cli.experiments.wave_bad_force PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake PASS_REGULAR_EXPRESSION "--force")
add_test(NAME cli.experiments.wave_nothing COMMAND ${_dc} wave)
set_tests_properties(cli.experiments.wave_nothing PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "subcommand \\(chain\\) or AGGREGATE")
