# CLI tests of the N-body subcommands (collide, wave chain, vibrate): exit codes, messages and JSON keys.
set(_dc $<TARGET_FILE:dustcake_cli>)
# The commands default to the paper's model (--model default); --model elastic is the undamped JKR + Wada set
# these tests were written for (the default before the paper's model became every command's default).
add_test(NAME cli_collide_json COMMAND ${_dc} collide --radius 0.6um --target sphere --velocity 0.1:0.2m/s
         --samples 2 --model elastic --sliding none --rolling none --twisting none --json)
set_tests_properties(cli_collide_json PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"v_crit_measured_m_per_s\": 0\\.132[0-9]*.*")
add_test(NAME cli_collide_analytic_keys COMMAND ${_dc} collide --target flat --velocity 1m/s --samples 1 --no-vcrit --json)
set_tests_properties(cli_collide_analytic_keys PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "hysteresis_cycle_m_per_s.*breaking_energy_m_per_s.*dominik_tielens_1997_m_per_s.*chokshi_1993_m_per_s")
# ice-wada has no asperity calibration (eps = 0): asking for the pd08 asperity model must fail.
add_test(NAME cli_collide_asperity_needs_eps COMMAND ${_dc} collide --material ice-wada --radius 0.1um --target flat --asperity pd08 --velocity 1m/s)
add_test(NAME cli_collide_asperity_zero_eps COMMAND ${_dc} collide --target flat --asperity pd08 --asperity-epsilon 0J/m^2 --velocity 1m/s)
set_tests_properties(cli_collide_asperity_needs_eps PROPERTIES LABELS unit WILL_FAIL TRUE)
set_tests_properties(cli_collide_asperity_zero_eps PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli_collide_bad_model COMMAND ${_dc} collide --damping bogus)
set_tests_properties(cli_collide_bad_model PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli_collide_bad_model_message COMMAND ${_dc} collide --damping bogus)
set_tests_properties(cli_collide_bad_model_message PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "damping sub-model.*none\\|pd08\\|viscoelastic")
add_test(NAME cli_collide_huge_dt COMMAND ${_dc} collide --dt-fraction 0.9 --velocity 1m/s)
set_tests_properties(cli_collide_huge_dt PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli_wave_chain_json COMMAND ${_dc} wave chain --grains 50 --amplitude 0.1 --json)
set_tests_properties(cli_wave_chain_json PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"sound_speed_measured_m_per_s\": 50[0-9]\\..*\"sound_speed_analytic_m_per_s\": 503\\.")
add_test(NAME cli_wave_needs_subcommand COMMAND ${_dc} wave)
set_tests_properties(cli_wave_needs_subcommand PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli_vibrate_csv COMMAND ${_dc} vibrate --periods 110 --model jkr-only --damping pd08
         -o ${CMAKE_CURRENT_BINARY_DIR}/vibrate_test.csv --json)
set_tests_properties(cli_vibrate_csv PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"damped_energy_left_after_100_periods\": 0\\.04[89]")
add_test(NAME cli_vibrate_bad_dir COMMAND ${_dc} vibrate --periods 2 -o /nonexistent-dir/x.csv)
set_tests_properties(cli_vibrate_bad_dir PROPERTIES LABELS unit WILL_FAIL TRUE)
# The issue's spelling `--velocity 0.05:3` (bare numbers in m/s) is part of the public contract.
add_test(NAME cli_collide_bare_velocity_range COMMAND ${_dc} collide --target sphere --velocity 0.05:3 --model elastic --json)
set_tests_properties(cli_collide_bare_velocity_range PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"v_crit_measured_m_per_s\": 0\\.132")
# --model presets (registry.cpp): lammps-2021 selects the LAMMPS-equivalent set; explicit keywords override it.
add_test(NAME cli_collide_list_models_presets COMMAND ${_dc} collide --list-models)
set_tests_properties(cli_collide_list_models_presets PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "jkr/lammps-2021.*linear_history.*presets.*lammps-2021 +normal=jkr/lammps-2021 damping=pd08 rolling=sds sliding=linear_history twisting=sds")
# v_crit = sqrt(2 E_cycle,LAMMPS / mu) = 0.0931549 m/s (docs/validation.md), damping overridden to none
add_test(NAME cli_collide_model_lammps COMMAND ${_dc} collide --model lammps-2021 --damping none --velocity 0.05:0.2
         --samples 2 --json)
set_tests_properties(cli_collide_model_lammps PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"normal\": \"jkr/lammps-2021\",[^}]*\"damping\": \"none\".*\"v_crit_predicted_m_per_s\": 0\\.093154.*\"v_crit_measured_m_per_s\": 0\\.0931[0-9]*,")
add_test(NAME cli_collide_bad_preset COMMAND ${_dc} collide --model bogus)
set_tests_properties(cli_collide_bad_preset PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--model.*bogus.*default\\|lammps-2021")
add_test(NAME cli_collide_bad_preset_rc COMMAND ${_dc} collide --model bogus)
set_tests_properties(cli_collide_bad_preset_rc PROPERTIES LABELS unit WILL_FAIL TRUE)
# dustcake plot: columns of a CSV into an SVG; unknown columns are named in the error.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/plot_test.csv "# comment\nx,y,g\n1,2,a\n2,4,a\n1,3,b\n")
add_test(NAME cli_plot_csv COMMAND ${_dc} plot ${CMAKE_CURRENT_BINARY_DIR}/plot_test.csv --x x --y y --group g
         -o ${CMAKE_CURRENT_BINARY_DIR}/plot_test.svg)
set_tests_properties(cli_plot_csv PROPERTIES LABELS unit)
add_test(NAME cli_plot_bad_column COMMAND ${_dc} plot ${CMAKE_CURRENT_BINARY_DIR}/plot_test.csv --x x --y nope
         -o ${CMAKE_CURRENT_BINARY_DIR}/plot_bad.svg)
set_tests_properties(cli_plot_bad_column PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "column.*nope.*one of x, y, g")
add_test(NAME cli_collide_unresolved COMMAND ${_dc} collide --target sphere --rolling none --sliding none --twisting none
         --velocity 0.13 --samples 1 --no-event-resolution --phase 0.05 --dt-fraction 0.05 --json)
# the plain scheme at T/20 is ~9 % off (docs/validation.md): v_crit far from 0.1326
set_tests_properties(cli_collide_unresolved PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "\"v_crit_measured_m_per_s\": 0\\.14[0-9]")
# The default model is the paper's for every command: onto a flat, PD08's measured 1.2 m/s (the calibrated
# asperities; JKR alone gives 0.149 m/s), with the preset named in the JSON.
add_test(NAME cli_collide_flat_default_paper COMMAND ${_dc} collide --target flat --velocity 1m/s --samples 1 --json)
set_tests_properties(cli_collide_flat_default_paper PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"asperity\": \"pd08\".*\"preset\": \"default\".*\"v_crit_predicted_m_per_s\": 1\\.2,.*\"v_crit_measured_m_per_s\": 1\\.20[0-9]*,")
# ... and the vibrating pair's weak damping leaves PD08's 5 % after 100 periods.
add_test(NAME cli_vibrate_default_paper COMMAND ${_dc} vibrate --periods 110 --json)
set_tests_properties(cli_vibrate_default_paper PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"damping\": \"pd08\".*\"damped_energy_left_after_100_periods\": 0\\.050")
