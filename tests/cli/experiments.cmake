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

# Periodic box: checkpoint/resume with the same CSV (a fast, fragmenting run: only the bookkeeping is tested),
# expansion probes (--probe-phi, JSON keys) and snapshots on the sc lattice, tensile.
set(_per --periodic --speed 5m/s --max-filling-factor 0.2)
add_test(NAME cli.experiments.periodic_full
         COMMAND ${_dc} compress ${_exp_dir}/cake.h5 ${_per} --probe-phi 0.1 --probe-strain 0.02 -o ${_exp_dir}/per_full.csv -q)
set_tests_properties(cli.experiments.periodic_full PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake FIXTURES_SETUP exp_per_full)
add_test(NAME cli.experiments.periodic_checkpoint
         COMMAND ${_dc} compress ${_exp_dir}/cake.h5 ${_per} --probe-phi 0.1 --probe-strain 0.02 --stop-after 2100
                 --checkpoint ${_exp_dir}/per_ck.h5 -o ${_exp_dir}/per_part.csv)
set_tests_properties(cli.experiments.periodic_checkpoint PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  FIXTURES_SETUP exp_per_ck PASS_REGULAR_EXPRESSION "stopped early \\(resume with --resume")
add_test(NAME cli.experiments.periodic_resume
         COMMAND ${_dc} compress --resume ${_exp_dir}/per_ck.h5 -o ${_exp_dir}/per_resumed.csv --json -q)
set_tests_properties(cli.experiments.periodic_resume PROPERTIES LABELS unit FIXTURES_REQUIRED exp_per_ck
  FIXTURES_SETUP exp_per_resumed PASS_REGULAR_EXPRESSION "\"complete\": true.*\"probes\": \\[.*\"filling_factor\"")
add_test(NAME cli.experiments.periodic_resume_same_csv
         COMMAND ${CMAKE_COMMAND} -E compare_files ${_exp_dir}/per_full.csv ${_exp_dir}/per_resumed.csv)
set_tests_properties(cli.experiments.periodic_resume_same_csv PROPERTIES LABELS unit
  FIXTURES_REQUIRED "exp_per_full;exp_per_resumed")
add_test(NAME cli.experiments.periodic_bad_probe_phi
         COMMAND ${_dc} compress ${_exp_dir}/cake.h5 ${_per} --probe-phi 0.3 -o ${_exp_dir}/x.csv)
set_tests_properties(cli.experiments.periodic_bad_probe_phi PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  PASS_REGULAR_EXPRESSION "invalid --probe-phi = 0\\.3; allowed: \\(0\\.[0-9e-]+, 0\\.2\\)")
add_test(NAME cli.experiments.probe_phi_needs_periodic
         COMMAND ${_dc} compress ${_exp_dir}/cake.h5 --probe-phi 0.3 -o ${_exp_dir}/x.csv)
set_tests_properties(cli.experiments.probe_phi_needs_periodic PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  PASS_REGULAR_EXPRESSION "--probe-phi.*only with --periodic")

add_test(NAME cli.experiments.build_sc COMMAND ${_dc} aggregate build sc --periodic -n 125 -o ${_exp_dir}/sc.h5)
set_tests_properties(cli.experiments.build_sc PROPERTIES LABELS unit FIXTURES_SETUP exp_sc)
# Probes on the periodic sc lattice (phi0 = 0.5238): compressed by a linear strain 1.8e-4, then expanded: K ~ 1.7e8 Pa (1.22e8 at delta0).
add_test(NAME cli.experiments.periodic_probes
         COMMAND ${_dc} compress ${_exp_dir}/sc.h5 --periodic --speed 0.01m/s --max-filling-factor 0.6 --max-pressure 1e7Pa --probe-phi 0.5241
                 --probe-strain 1e-3 --modulus-strain 1e-5 --smoothing-strain 0 --snapshot 0.524 -o ${_exp_dir}/sc_per.csv --json -q)
set_tests_properties(cli.experiments.periodic_probes PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "\"probes\": \\[.*\"filling_factor\": 0\\.524[0-9]*,.*\"pressure_Pa\": [0-9.e+]+,.*\"bulk_modulus_Pa\": 1[4-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][.0-9]*,.*\"bulk_modulus_sigma_Pa\": [0-9.e+-]+,.*\"tensile_strength_Pa\": [0-9.e+]+,.*\"tensile_strain\": [0-9.e-]+,.*\"coordination\": 6")
add_test(NAME cli.experiments.periodic_snapshot_stats COMMAND ${_dc} aggregate stats ${_exp_dir}/sc_per.csv.phi0.524.h5)
set_tests_properties(cli.experiments.periodic_snapshot_stats PROPERTIES LABELS unit DEPENDS cli.experiments.periodic_probes
  FIXTURES_REQUIRED exp_sc PASS_REGULAR_EXPRESSION "contacts +375")
add_test(NAME cli.experiments.tensile_json
         COMMAND ${_dc} tensile ${_exp_dir}/sc.h5 --speed 0.01m/s --max-strain 1e-3 --modulus-strain 1e-5
                 --sample-steps 1 --smoothing-strain 0 -o ${_exp_dir}/sc_tensile.csv --json)
set_tests_properties(cli.experiments.tensile_json PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "\"bulk_modulus_Pa\": 1[12][0-9][0-9][0-9][0-9][0-9][0-9][0-9][.0-9]*,.*\"tensile_strength_Pa\": 4[89][0-9][0-9][0-9][.0-9]*,.*\"stop_reason\": \"linear strain reached --probe-strain\"")
# The +/- moduli probes of the sc lattice (K = k_n/(3 d0) ~ 1.22e8 Pa, linear: converged) and the pulse speed's
# zero-push control (no push: no grain reached, no speed).
add_test(NAME cli.experiments.tensile_moduli_json
         COMMAND ${_dc} tensile ${_exp_dir}/sc.h5 --mode moduli --amplitude 2e-5 --strain-rate 2e4 --json)
set_tests_properties(cli.experiments.tensile_moduli_json PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "\"bulk_modulus_Pa\": 1[12][0-9][0-9][0-9][0-9][0-9][0-9][0-9][.0-9]*,.*\"converged\": true")
# The stress relaxation of the sc lattice (K(t) = k_n/(3 d0) ~ 1.22e8 Pa at every time, nothing dissipated beyond
# the control) and its refusals: an oscillation shorter than two periods, the LAMMPS engine.
add_test(NAME cli.experiments.tensile_relaxation_json
         COMMAND ${_dc} tensile ${_exp_dir}/sc.h5 --mode relaxation --amplitudes 2e-5 --rise-time 0.2ns --hold-time 2ns
                 --relaxation-modes bulk -o ${_exp_dir}/sc_relax.csv --json)
set_tests_properties(cli.experiments.tensile_relaxation_json PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "\"affine_bulk_modulus_Pa\": 1[12][0-9][0-9][0-9][0-9][0-9][0-9][0-9][.0-9]*,.*\"curves\": \\[.*\"mode\": \"bulk\",.*\"instant_modulus_Pa\": 1[12][0-9][0-9][0-9][0-9][0-9][0-9][0-9][.0-9]*,.*\"final_modulus_Pa\": 1[12][0-9][0-9][0-9][0-9][0-9][0-9][0-9][.0-9]*,.*\"half_time_s\": 0,.*\"excess_dissipation_J\": {[^}]*\"rolling\": 0,[^}]*\"sliding\": 0,[^}]*\"twisting\": 0,")
add_test(NAME cli.experiments.tensile_relaxation_short_oscillation
         COMMAND ${_dc} tensile ${_exp_dir}/sc.h5 --mode relaxation --period 1ns --hold-time 1ns)
set_tests_properties(cli.experiments.tensile_relaxation_short_oscillation PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "invalid relaxation hold time = 1e-09 s; allowed: >= 2 periods")
add_test(NAME cli.experiments.tensile_relaxation_lammps
         COMMAND ${_dc} tensile ${_exp_dir}/sc.h5 --mode relaxation --engine lammps)
set_tests_properties(cli.experiments.tensile_relaxation_lammps PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "invalid --engine = lammps; allowed: embedded")
add_test(NAME cli.experiments.wave_control_zero_push
         COMMAND ${_dc} wave ${_exp_dir}/sc.h5 --control --force 0N --duration 1e-8s --json)
set_tests_properties(cli.experiments.wave_control_zero_push PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "\"responded_grains\": 0,.*\"paired_control\": true,.*\"pulse_measured\": false")
add_test(NAME cli.experiments.tensile_not_periodic COMMAND ${_dc} tensile ${_exp_dir}/cake.h5)
set_tests_properties(cli.experiments.tensile_not_periodic PROPERTIES LABELS unit FIXTURES_REQUIRED exp_cake
  PASS_REGULAR_EXPRESSION "invalid snapshot = not periodic; allowed: periodic in x, y and z")
add_test(NAME cli.experiments.tensile_bad_strain COMMAND ${_dc} tensile ${_exp_dir}/sc.h5 --max-strain 2)
set_tests_properties(cli.experiments.tensile_bad_strain PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "--max-strain = 2")
# tensile --snapshot/--trajectory in every mode (the final state as a snapshot that wave/aggregate stats read,
# frames with per-grain coordination, a ParaView collection) and its bad paths (exit 2, nothing written).
add_test(NAME cli.experiments.tensile_frames
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/tensile_frames.sh $<TARGET_FILE:dustcake_cli> ${_exp_dir})
set_tests_properties(cli.experiments.tensile_frames PROPERTIES LABELS unit FIXTURES_REQUIRED exp_sc
  PASS_REGULAR_EXPRESSION "tensile frames: all checks passed")
