# CLI tests of `dustcake calibrate` (docs/cli.md): refused inputs (exit 2, the option named, no output written).
# The calibration itself is tested in tests/tables/test_calibrate.cpp (optimiser on stub objectives, one tiny real
# recovery); the full calibration of silica-lab is a validation run (docs/validation.md).
set(_cal ${CMAKE_CURRENT_BINARY_DIR}/cli_calibrate)
set(_caldc $<TARGET_FILE:dustcake_cli>)
set(_calexpect ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/expect.cmake)
file(MAKE_DIRECTORY ${_cal})
file(WRITE ${_cal}/good.csv "# a target\nphi,Sigma [kPa]\n0.2,1\n0.25,2\n0.3,4kPa\n")
file(WRITE ${_cal}/no_header.csv "0.2,1000\n0.25,2000\n0.3,4000\n")
file(WRITE ${_cal}/decreasing.csv "phi,Sigma\n0.2,1000Pa\n0.19,2000Pa\n0.3,4000Pa\n")
file(WRITE ${_cal}/negative.csv "phi,Sigma\n0.2,1000\n0.25,-2000\n0.3,4000\n")
file(WRITE ${_cal}/wrong_unit.csv "phi,Sigma\n0.2,1000\n0.25,2 m/s\n0.3,4000\n")
file(WRITE ${_cal}/short.csv "phi,Sigma\n0.2,1000\n0.25,2000\n")
file(WRITE ${_cal}/phi_big.csv "phi,Sigma\n0.2,1000\n0.25,2000\n1.3,4000\n")

function(dustcake_calibrate_test name)
  cmake_parse_arguments(T "" "RC;MATCH" "ARGS;ABSENT" ${ARGN})
  string(REPLACE ";" "|" cmdq "${_caldc};calibrate;${T_ARGS}")
  set(extra -DRC=${T_RC} "-DMATCH=${T_MATCH}")
  if(T_ABSENT)
    string(REPLACE ";" "|" v "${T_ABSENT}")
    list(APPEND extra "-DABSENT=${v}")
  endif()
  add_test(NAME cli.calibrate.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmdq}" ${extra} -P ${_calexpect})
  set_tests_properties(cli.calibrate.${name} PROPERTIES LABELS unit)
endfunction()

set(_m ${_cal}/out.toml)
dustcake_calibrate_test(target_missing RC 2 ARGS --target ${_cal}/nope.csv --write-material ${_m} MATCH "--target" ABSENT ${_m})
dustcake_calibrate_test(target_no_header RC 2 ARGS --target ${_cal}/no_header.csv --write-material ${_m}
                        MATCH "header naming the columns phi and Sigma" ABSENT ${_m})
dustcake_calibrate_test(target_decreasing RC 2 ARGS --target ${_cal}/decreasing.csv --write-material ${_m}
                        MATCH "line 3 phi.*strictly increasing" ABSENT ${_m})
dustcake_calibrate_test(target_negative RC 2 ARGS --target ${_cal}/negative.csv MATCH "line 3 Sigma")
dustcake_calibrate_test(target_wrong_unit RC 2 ARGS --target ${_cal}/wrong_unit.csv MATCH "line 3 Sigma")
dustcake_calibrate_test(target_short RC 2 ARGS --target ${_cal}/short.csv MATCH ">= 3 rows")
dustcake_calibrate_test(target_phi_range RC 2 ARGS --target ${_cal}/phi_big.csv MATCH "line 4 phi")
dustcake_calibrate_test(grains_small RC 2 ARGS --target ${_cal}/good.csv --grains 3 --write-material ${_m}
                        MATCH "--grains = 3" ABSENT ${_m})
dustcake_calibrate_test(seeds_zero RC 2 ARGS --seeds 0 MATCH "--seeds = 0")
dustcake_calibrate_test(grid_unsorted RC 2 ARGS --rolling-grid 1,4,2 MATCH "--rolling-grid = 2.*strictly increasing")
dustcake_calibrate_test(grid_zero RC 2 ARGS --sliding-grid 0,1 MATCH "--sliding-grid")
dustcake_calibrate_test(radius_negative RC 2 ARGS --radius=-1um MATCH "--radius")
dustcake_calibrate_test(material_unknown RC 2 ARGS --material unobtainium MATCH "unobtainium")
dustcake_calibrate_test(initial_bad RC 2 ARGS --initial xyz MATCH "--initial")
dustcake_calibrate_test(name_without_output RC 2 ARGS --name foo MATCH "--name = foo")
dustcake_calibrate_test(output_is_target RC 2 ARGS --target ${_cal}/good.csv --write-material ${_cal}/good.csv
                        MATCH "never replaces an input")
