# CLI tests of `dustcake analytic` and `dustcake materials`: exit codes, JSON keys, error messages.
set(DC $<TARGET_FILE:dustcake_cli>)

function(dustcake_cli_test name)
  cmake_parse_arguments(T "FAIL" "REGEX" "ARGS" ${ARGN})
  add_test(NAME cli.${name} COMMAND ${DC} ${T_ARGS})
  set(props LABELS unit)
  if(T_REGEX)
    list(APPEND props PASS_REGULAR_EXPRESSION "${T_REGEX}")
  endif()
  if(T_FAIL)
    list(APPEND props WILL_FAIL TRUE)
  endif()
  set_tests_properties(cli.${name} PROPERTIES ${props})
endfunction()

# JSON keys of the public contract, each checked separately.
foreach(key reduced_radius_m pull_off_force_N contact_radius_m overlap_equilibrium_m overlap_critical_m
            normal_stiffness_N_per_m breaking_energy_J rolling_energy_J sound_speed_chain_m_per_s
            sound_speed_rolling_m_per_s v_crit_m_per_s dominik_tielens_1997 chokshi_1993 breaking_energy
            hysteresis_cycle asperity_calibrated)
  dustcake_cli_test(analytic.json.${key} ARGS analytic --material silica-pd08 --radius 0.6um --json
                    REGEX "\"${key}\": ")
endforeach()
dustcake_cli_test(analytic.chain_speed ARGS analytic --material silica-pd08 --radius 0.6um --chain-length 50 --json
                  REGEX "\"sound_speed_chain_m_per_s\": 503\\.4")
dustcake_cli_test(analytic.flat_calibrated ARGS analytic --radius 0.6um --geometry sphere-flat --json
                  REGEX "\"asperity_calibrated\": 1\\.(2|19999)")
dustcake_cli_test(analytic.predict_025 ARGS analytic --radius 0.25um --geometry sphere-flat --json
                  REGEX "\"asperity_calibrated\": 2\\.48[89]")
dustcake_cli_test(analytic.table ARGS analytic REGEX "pull-off force")
dustcake_cli_test(analytic.ice ARGS analytic --material ice-dt97 --radius 0.1um --chain-length 100 --json
                  REGEX "\"sound_speed_chain_m_per_s\": 884\\.")
dustcake_cli_test(analytic.cgs_radius ARGS analytic --radius 6e-5cm --json REGEX "\"reduced_radius_m\": 3(\\.0+[0-9]*)?e-07")

# Bad input: non-zero exit and a message naming the parameter and the allowed range.
dustcake_cli_test(analytic.err.negative_radius ARGS analytic --radius=-1um REGEX "radius.*allowed: \\(0, 0\\.01\\) m")
dustcake_cli_test(analytic.err.negative_radius_exit ARGS analytic --radius=-1um FAIL)
dustcake_cli_test(analytic.err.zero_radius ARGS analytic --radius 0um REGEX "invalid radius = 0 m")
dustcake_cli_test(analytic.err.zero_radius_exit ARGS analytic --radius 0um FAIL)
dustcake_cli_test(analytic.err.unknown_material ARGS analytic --material unobtainium REGEX "invalid material.*one of silica-pd08")
dustcake_cli_test(analytic.err.unknown_material_exit ARGS analytic --material unobtainium FAIL)
dustcake_cli_test(analytic.err.short_chain ARGS analytic --chain-length 1 REGEX "chain-length = 1.*>= 2")
dustcake_cli_test(analytic.err.short_chain_exit ARGS analytic --chain-length 1 FAIL)
dustcake_cli_test(analytic.err.missing_unit ARGS analytic --radius 0.6 REGEX "--radius.*unit is required")
dustcake_cli_test(analytic.err.missing_unit_exit ARGS analytic --radius 0.6 FAIL)
dustcake_cli_test(analytic.err.wrong_unit ARGS analytic --radius 0.6s REGEX "--radius")
dustcake_cli_test(analytic.err.wrong_unit_exit ARGS analytic --radius 0.6s FAIL)
dustcake_cli_test(analytic.err.geometry_exit ARGS analytic --geometry cube FAIL)

dustcake_cli_test(materials.list ARGS materials REGEX "silica-pd08.*ice-dt97")
dustcake_cli_test(materials.show ARGS materials show silica-pd08 REGEX "surface energy gamma +0\\.025 J/m\\^2")
dustcake_cli_test(materials.show_json ARGS materials show ice-wada --json REGEX "\"surface_energy_J_per_m2\": 0\\.1")
dustcake_cli_test(materials.show_unknown ARGS materials show nope FAIL)

# --plot writes an SVG (checked by a second test that reads it back).
add_test(NAME cli.analytic.plot COMMAND ${DC} analytic --plot ${CMAKE_CURRENT_BINARY_DIR}/jkr_curve_test.svg)
add_test(NAME cli.analytic.plot_file COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/jkr_curve_test.svg)
set_tests_properties(cli.analytic.plot PROPERTIES LABELS unit FIXTURES_SETUP jkr_plot)
set_tests_properties(cli.analytic.plot_file PROPERTIES LABELS unit FIXTURES_REQUIRED jkr_plot
                     PASS_REGULAR_EXPRESSION "<svg .*stable JKR branch")
