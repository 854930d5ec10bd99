# CLI tests of `dustcake aggregate` (exit codes, JSON keys, error messages). Files go to the build tree.
set(_agg_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_aggregate)
file(MAKE_DIRECTORY ${_agg_dir})
set(_dc $<TARGET_FILE:dustcake_cli>)

add_test(NAME cli.aggregate.build_bpca_json
         COMMAND ${_dc} aggregate build bpca --grains 300 --seed 4 -o ${_agg_dir}/b.h5 --xyz ${_agg_dir}/b.xyz --json)
set_tests_properties(cli.aggregate.build_bpca_json PROPERTIES LABELS unit FIXTURES_SETUP agg_b
  PASS_REGULAR_EXPRESSION "\"grains\": 300.*\"filling_factor\": 0\\.[0-9]+.*\"coordination_mean\": 1\\.99.*\"radius_of_gyration_m\": [0-9.e-]+.*\"fractal_dimension\": [23]\\.")

add_test(NAME cli.aggregate.stats_json COMMAND ${_dc} aggregate stats ${_agg_dir}/b.h5 --json)
set_tests_properties(cli.aggregate.stats_json PROPERTIES LABELS unit FIXTURES_REQUIRED agg_b
  PASS_REGULAR_EXPRESSION "\"grains\": 300,.*\"filling_factor\":.*\"coordination_mean\":.*\"radius_of_gyration_m\":.*\"fractal_dimension\":")

add_test(NAME cli.aggregate.stats_xyz COMMAND ${_dc} aggregate stats ${_agg_dir}/b.xyz --json)
set_tests_properties(cli.aggregate.stats_xyz PROPERTIES LABELS unit FIXTURES_REQUIRED agg_b
  PASS_REGULAR_EXPRESSION "\"grains\": 300,.*\"contacts\": 299,")

add_test(NAME cli.aggregate.cake
         COMMAND ${_dc} aggregate build rbd --periodic --cut cylinder:13.2um:13.2um --filling-factor 0.1458 -o ${_agg_dir}/cake.h5 --json)
set_tests_properties(cli.aggregate.cake PROPERTIES LABELS unit FIXTURES_SETUP agg_cake
  PASS_REGULAR_EXPRESSION "\"grains\": 29[012],.*\"filling_factor\": 0\\.14[5-6][0-9]*,.*\"filling_factor_method\": \"cut-shape\"")

add_test(NAME cli.aggregate.inner_cylinder COMMAND ${_dc} aggregate stats ${_agg_dir}/cake.h5 --inner-cylinder 6um --json)
set_tests_properties(cli.aggregate.inner_cylinder PROPERTIES LABELS unit FIXTURES_REQUIRED agg_cake
  PASS_REGULAR_EXPRESSION "\"inner_cylinder\": {.*\"radius_m\": 6e-06,.*\"filling_factor\": 0\\.1[0-9]+,.*\"filling_factor_narrow\":.*\"error\":")

add_test(NAME cli.aggregate.stats_text COMMAND ${_dc} aggregate stats ${_agg_dir}/cake.h5 --profile 1.2um)
set_tests_properties(cli.aggregate.stats_text PROPERTIES LABELS unit FIXTURES_REQUIRED agg_cake
  PASS_REGULAR_EXPRESSION "filling factor +0\\.14.*coordination mean.*  z ")

add_test(NAME cli.aggregate.plot COMMAND ${_dc} aggregate plot fractal ${_agg_dir}/b.h5 -o ${_agg_dir}/f.svg)
set_tests_properties(cli.aggregate.plot PROPERTIES LABELS unit FIXTURES_REQUIRED agg_b PASS_REGULAR_EXPRESSION "wrote .*f.svg")

# Errors: exit code 2 (InputError) or 1 (IoError) with messages naming the parameter.
add_test(NAME cli.aggregate.bad_kind COMMAND ${_dc} aggregate build dla -o ${_agg_dir}/x.h5)
set_tests_properties(cli.aggregate.bad_kind PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "invalid aggregate kind = dla; allowed: pca, bpca")
add_test(NAME cli.aggregate.bad_kind_code COMMAND ${_dc} aggregate build dla -o ${_agg_dir}/x.h5)
set_tests_properties(cli.aggregate.bad_kind_code PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli.aggregate.bad_bcca COMMAND ${_dc} aggregate build bcca -n 1000 -o ${_agg_dir}/x.h5)
set_tests_properties(cli.aggregate.bad_bcca PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "invalid grains = 1000; allowed: a power of two")
add_test(NAME cli.aggregate.bad_radius COMMAND ${_dc} aggregate build bpca -n 10 --radius 0.6 -o ${_agg_dir}/x.h5)
set_tests_properties(cli.aggregate.bad_radius PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "radius")
add_test(NAME cli.aggregate.bad_cut COMMAND ${_dc} aggregate build rbd -n 10 --cut sphere:3um -o ${_agg_dir}/x.h5)
set_tests_properties(cli.aggregate.bad_cut PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "invalid --cut = sphere:3um; allowed: cylinder:D:H")
add_test(NAME cli.aggregate.missing_file COMMAND ${_dc} aggregate stats ${_agg_dir}/nope.h5)
set_tests_properties(cli.aggregate.missing_file PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "nope.h5': no such file")
add_test(NAME cli.aggregate.missing_file_code COMMAND ${_dc} aggregate stats ${_agg_dir}/nope.h5)
set_tests_properties(cli.aggregate.missing_file_code PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli.aggregate.not_hdf5 COMMAND ${_dc} aggregate stats ${CMAKE_CURRENT_SOURCE_DIR}/cli/aggregate.cmake)
set_tests_properties(cli.aggregate.not_hdf5 PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "unknown aggregate file type")
add_test(NAME cli.aggregate.bad_inner COMMAND ${_dc} aggregate stats ${_agg_dir}/b.h5 --inner-cylinder 0.1um)
set_tests_properties(cli.aggregate.bad_inner PROPERTIES LABELS unit FIXTURES_REQUIRED agg_b
  PASS_REGULAR_EXPRESSION "invalid inner cylinder radius = 1e-07 m; allowed: > the grain radius")
