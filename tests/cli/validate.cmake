# CLI tests of `dustcake validate`: the quick suite for silica-pd08 (its report kept in build/validate-report, the
# CI artefact the main job points to), the JSON contract, skipping without lmp, bad input.
set(DC $<TARGET_FILE:dustcake_cli>)
add_test(NAME cli.validate.quick_silica
         COMMAND ${CMAKE_COMMAND} -DDC=${DC} "-DARGS=--quick --material silica-pd08" -DOUT=${CMAKE_BINARY_DIR}/validate-report
                 -DEXPECT_PLOTS=1 -P ${CMAKE_CURRENT_LIST_DIR}/scripts/validate_run.cmake)
set_tests_properties(cli.validate.quick_silica PROPERTIES LABELS unit TIMEOUT 600)
# The full suite (adds the aggregate-level comparisons; ~1 min): label validation.
add_test(NAME cli.validate.full_silica
         COMMAND ${CMAKE_COMMAND} -DDC=${DC} "-DARGS=--full --material silica-pd08" -DOUT=${CMAKE_BINARY_DIR}/validate-report-full
                 -DEXPECT_PLOTS=1 -P ${CMAKE_CURRENT_LIST_DIR}/scripts/validate_run.cmake)
set_tests_properties(cli.validate.full_silica PROPERTIES LABELS validation TIMEOUT 1800)
# --engine lammps without a LAMMPS binary: every check skipped with the reason, exit 0.
add_test(NAME cli.validate.lammps_missing
         COMMAND ${CMAKE_COMMAND} -DDC=${DC} "-DARGS=--engine lammps --lmp /nonexistent/lmp --only jkr" -DSTATUS=skipped
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate-nolmp -P ${CMAKE_CURRENT_LIST_DIR}/scripts/validate_run.cmake)
set_tests_properties(cli.validate.lammps_missing PROPERTIES LABELS unit)
add_test(NAME cli.validate.lammps_missing_reason
         COMMAND ${DC} validate --engine lammps --lmp /nonexistent/lmp --only jkr -o ${CMAKE_CURRENT_BINARY_DIR}/validate-nolmp2)
set_tests_properties(cli.validate.lammps_missing_reason PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "skipped.*no LAMMPS binary")
# One check or group with --only; --list names them.
add_test(NAME cli.validate.only
         COMMAND ${CMAKE_COMMAND} -DDC=${DC} "-DARGS=--only waves.chain_speed_n" -DSTATUS=pass
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate-only -P ${CMAKE_CURRENT_LIST_DIR}/scripts/validate_run.cmake)
set_tests_properties(cli.validate.only PROPERTIES LABELS unit)
add_test(NAME cli.validate.list COMMAND ${DC} validate --list)
set_tests_properties(cli.validate.list PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "jkr.pull_off_force.*sticking.vcrit_flat_jkr.*lattice.tensile_strength")
# Bad input: exit 2 and a message naming the parameter.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/validate_bad_material.toml
     "name = \"bad\"\nsurface_energy = \"-25 mJ/m^2\"\nyoungs_modulus = \"5.4e11 dyn/cm^2\"\npoisson_ratio = 0.17\n"
     "density = \"2.65 g/cm^3\"\nxi_crit = \"2 nm\"\ndefault_radius = \"0.6um\"\nreferences = [\"test\"]\n")
foreach(case "material|--material ${CMAKE_CURRENT_BINARY_DIR}/validate_bad_material.toml|surface_energy"
             "radius|--radius=-1um|radius.*allowed"
             "only|--only nonsense|--only.*a check or group name"
             "unknown_material|--material unobtainium|material.*one of silica-pd08")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 tag)
  list(GET parts 1 opt)
  list(GET parts 2 regex)
  set(optstr "${opt}")
  separate_arguments(opt UNIX_COMMAND "${opt}")
  add_test(NAME cli.validate.err.${tag} COMMAND ${DC} validate ${opt} -o ${CMAKE_CURRENT_BINARY_DIR}/validate-err)
  set_tests_properties(cli.validate.err.${tag} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${regex}")
  add_test(NAME cli.validate.err.${tag}_exit
           COMMAND ${CMAKE_COMMAND} -DDC=${DC} "-DARGS=${optstr}" -DEXPECT=2 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate-err2
                   -P ${CMAKE_CURRENT_LIST_DIR}/scripts/validate_exit.cmake)
  set_tests_properties(cli.validate.err.${tag}_exit PROPERTIES LABELS unit)
endforeach()
add_test(NAME cli.validate.err.no_output COMMAND ${DC} validate --only jkr)
set_tests_properties(cli.validate.err.no_output PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "-o.*report directory")
