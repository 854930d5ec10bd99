# CLI tests of `dustcake lammps export|run`: exit codes, JSON keys, messages. The `run` tests need
# the real lmp (CI installs it); they are skipped (not added) when it is absent.
set(DCL $<TARGET_FILE:dustcake_cli>)
set(DCL_OUT ${CMAKE_CURRENT_BINARY_DIR}/lammps_cli)

function(dustcake_lammps_cli_test name)
  cmake_parse_arguments(T "FAIL" "REGEX;DEPENDS" "ARGS" ${ARGN})
  add_test(NAME cli.lammps.${name} COMMAND ${DCL} ${T_ARGS})
  set(props LABELS unit)
  if(T_REGEX)
    list(APPEND props PASS_REGULAR_EXPRESSION "${T_REGEX}")
  endif()
  if(T_FAIL)
    list(APPEND props WILL_FAIL TRUE)
  endif()
  if(T_DEPENDS)
    list(APPEND props FIXTURES_REQUIRED ${T_DEPENDS})
  endif()
  set_tests_properties(cli.lammps.${name} PROPERTIES ${props})
endfunction()

# export: JSON keys and the mapping table with status.
foreach(key dir experiment input data grains types timestep_s steps mapping warnings status)
  dustcake_lammps_cli_test(export.json.${key}
    ARGS lammps export --two-grains --experiment collide -o ${DCL_OUT}/json --json REGEX "\"${key}\": ")
endforeach()
dustcake_lammps_cli_test(export.status_values
  ARGS lammps export --two-grains --experiment collide -o ${DCL_OUT}/json --json
  REGEX "\"status\": \"not mappable\"")
dustcake_lammps_cli_test(export.k_t_value
  ARGS lammps export --two-grains --experiment collide -o ${DCL_OUT}/json --json
  REGEX "\"value\": 664\\.70")
# Bad input: named parameter, non-zero exit.
dustcake_lammps_cli_test(export.no_aggregate ARGS lammps export -e collide -o ${DCL_OUT}/bad
  REGEX "AGGREGATE = none")
dustcake_lammps_cli_test(export.no_aggregate_rc ARGS lammps export -e collide -o ${DCL_OUT}/bad FAIL)
dustcake_lammps_cli_test(export.bad_experiment ARGS lammps export --two-grains -e shear -o ${DCL_OUT}/bad
  REGEX "--experiment = shear")
dustcake_lammps_cli_test(export.bad_velocity ARGS lammps export --two-grains -e collide --velocity -1m/s -o ${DCL_OUT}/bad
  REGEX "--velocity")
dustcake_lammps_cli_test(export.collide_needs_two ARGS lammps export --chain 5 -e collide -o ${DCL_OUT}/bad
  REGEX "exactly 2")
dustcake_lammps_cli_test(export.missing_file ARGS lammps export /nonexistent.h5 -e compress -o ${DCL_OUT}/bad FAIL)
dustcake_lammps_cli_test(run.missing_dir ARGS lammps run ${DCL_OUT}/does-not-exist FAIL)

find_program(DUSTCAKE_LMP_FOR_TESTS lmp)
if(DUSTCAKE_LMP_FOR_TESTS)
  add_test(NAME cli.lammps.setup.wave COMMAND ${DCL} lammps export --chain 12 -e wave -o ${DCL_OUT}/wave)
  set_tests_properties(cli.lammps.setup.wave PROPERTIES FIXTURES_SETUP lammps_wave LABELS unit)
  dustcake_lammps_cli_test(run.wave ARGS lammps run ${DCL_OUT}/wave --json DEPENDS lammps_wave
    REGEX "\"arrived\": 12")
  add_test(NAME cli.lammps.setup.collide COMMAND ${DCL} lammps export --two-grains -e collide --velocity 2m/s
           -o ${DCL_OUT}/collide)
  set_tests_properties(cli.lammps.setup.collide PROPERTIES FIXTURES_SETUP lammps_collide LABELS unit)
  dustcake_lammps_cli_test(run.collide ARGS lammps run ${DCL_OUT}/collide --json DEPENDS lammps_collide
    REGEX "\"verdict\": \"bounce\"")
  # LAMMPS's own error text reaches the user: a deck with a broken command.
  file(MAKE_DIRECTORY ${DCL_OUT}/broken)
  file(WRITE ${DCL_OUT}/broken/in.dustcake "units si\nbogus_command\n")
  file(WRITE ${DCL_OUT}/broken/dustcake.meta "experiment collide\n")
  dustcake_lammps_cli_test(run.lammps_error ARGS lammps run ${DCL_OUT}/broken REGEX "ERROR: Unknown command: bogus_command")
endif()

# The physics that differs from dustcake's default, as exported (PD08 silica; expected from physics.md: the
# dustcake undamped threshold 0.1326 m/s; LAMMPS's from the same criterion with rupture at delta_p).
dustcake_lammps_cli_test(export.v_stick_dustcake
  ARGS lammps export --two-grains --experiment collide -o ${DCL_OUT}/json --json
  REGEX "\"v_stick_undamped_dustcake_m_per_s\": 0\\.1325")
dustcake_lammps_cli_test(export.v_stick_lammps
  ARGS lammps export --two-grains --experiment collide -o ${DCL_OUT}/json --json
  REGEX "\"v_stick_undamped_lammps_m_per_s\": 0\\.0931")
if(DUSTCAKE_LMP_FOR_TESTS)
  # Parse a run made elsewhere (cluster workflow): reuses the wave fixture's outputs.
  dustcake_lammps_cli_test(run.parse_only ARGS lammps run ${DCL_OUT}/wave --parse-only --json DEPENDS lammps_wave
    REGEX "\"arrived\": 12")
  set_tests_properties(cli.lammps.run.parse_only PROPERTIES DEPENDS cli.lammps.run.wave)
endif()

# --engine lammps on the experiment commands: option checks (no lmp needed) ...
dustcake_lammps_cli_test(engine.bad_engine ARGS collide --engine gromacs --no-vcrit REGEX "--engine = gromacs")
dustcake_lammps_cli_test(engine.bad_engine_rc ARGS collide --engine gromacs --no-vcrit FAIL)
dustcake_lammps_cli_test(engine.ranks_needs_lammps ARGS collide --ranks 2 --no-vcrit REGEX "--ranks = 2.*only with --engine lammps")
# Flat walls and oblique impacts run on pair_style dustcake (tests/cli/seam.cmake); the stock pair_style granular
# mapping refuses them before any run (no LAMMPS binary needed).
dustcake_lammps_cli_test(engine.flat_refused ARGS collide --engine lammps --model lammps-2021 --target flat --no-vcrit
  REGEX "--target = flat.*stock pair_style granular.*trap 11")
dustcake_lammps_cli_test(engine.flat_refused_rc ARGS collide --engine lammps --model lammps-2021 --target flat --no-vcrit FAIL)
dustcake_lammps_cli_test(engine.oblique_refused ARGS collide --engine lammps --model lammps-2021 --impact-parameter 0.3um
  --no-vcrit REGEX "--impact-parameter = .*stock pair_style granular")
dustcake_lammps_cli_test(engine.no_event_resolution_refused ARGS collide --engine lammps --model lammps-2021
  --no-event-resolution --no-vcrit REGEX "--no-event-resolution = set")
# Models that are not LAMMPS's pair_style granular run on pair_style dustcake (the DUSTCAKE package); without
# the package's binary the command says how to build it (DUSTCAKE_PKG_LMP names a missing one here).
dustcake_lammps_cli_test(engine.asperity_needs_package ARGS collide --engine lammps --asperity pd08 --no-vcrit
  REGEX "DUSTCAKE package not found.*scripts/build-lammps.sh.*--model lammps-2021")
dustcake_lammps_cli_test(engine.asperity_needs_package_rc ARGS collide --engine lammps --asperity pd08 --no-vcrit FAIL)
dustcake_lammps_cli_test(engine.sliding_none_needs_package ARGS wave chain --engine lammps --sliding none --grains 5
  REGEX "DUSTCAKE package not found.*scripts/build-lammps.sh")
dustcake_lammps_cli_test(engine.default_needs_package ARGS wave chain --engine lammps --grains 5
  REGEX "DUSTCAKE package not found.*the model normal=jkr")
set_tests_properties(cli.lammps.engine.asperity_needs_package cli.lammps.engine.asperity_needs_package_rc
                     cli.lammps.engine.sliding_none_needs_package cli.lammps.engine.default_needs_package
                     PROPERTIES ENVIRONMENT DUSTCAKE_PKG_LMP=/nonexistent/lmp)
# ... and runs with the real lmp: same JSON keys as the embedded engine, plus engine/lammps_dir/not_mapped.
if(DUSTCAKE_LMP_FOR_TESTS)
  dustcake_lammps_cli_test(engine.collide_scan
    ARGS collide --engine lammps --model lammps-2021 --velocity 0.05:0.5 --samples 3 --no-vcrit --json
         --lammps-dir ${DCL_OUT}/collide_scan
    REGEX "\"engine\": \"lammps\".*\"verdict\": \"stick\".*\"verdict\": \"bounce\"")
  dustcake_lammps_cli_test(engine.collide_vcrit
    ARGS collide --engine lammps --model lammps-2021 --damping none --dt-fraction 0.002 --velocity 0.1 --samples 1
         --precision 0.05 --json --lammps-dir ${DCL_OUT}/collide_vcrit
    REGEX "\"v_crit_measured_m_per_s\": 0\\.09[0-9]")
  dustcake_lammps_cli_test(engine.wave_chain
    ARGS wave chain --engine lammps --grains 12 --model lammps-2021 --json --lammps-dir ${DCL_OUT}/chain12
    REGEX "\"sound_speed_measured_m_per_s\": [45][0-9][0-9]\\.")
  add_test(NAME cli.lammps.setup.sc_periodic COMMAND ${DCL} aggregate build sc --grains 125 --periodic -q
           -o ${DCL_OUT}/sc125.h5)
  set_tests_properties(cli.lammps.setup.sc_periodic PROPERTIES FIXTURES_SETUP lammps_sc125 LABELS unit)
  dustcake_lammps_cli_test(engine.compress_periodic
    ARGS compress ${DCL_OUT}/sc125.h5 --periodic --engine lammps --model lammps-2021 --speed 1m/s
         --max-filling-factor 0.55 --max-pressure 1e9Pa -o ${DCL_OUT}/sc125_iso.csv --json
         --lammps-dir ${DCL_OUT}/sc125_iso
    DEPENDS lammps_sc125 REGEX "\"stop_reason\": \"filling factor reached.*\"engine\": \"lammps\"")
  # wave of a periodic cake (opened into a slab, periodic across): refused on the stock mapping (its decks use
  # boundary m m m); with the paper's model the package runs it as a laterally periodic slab (boundary p p m) and
  # gives the embedded engine's numbers (here 133.2223494482 m/s far-end mean on both; skipped, exit 77, without
  # build/lammps/lmp). The uncontrolled front fit of this compressed lattice exceeds the chain speed on both
  # engines: the relaxation that `wave --control` subtracts (docs/experiments.md).
  dustcake_lammps_cli_test(engine.wave_block_refused_stock
    ARGS wave ${DCL_OUT}/sc125.h5 --engine lammps --model lammps-2021 --force 5e-8N DEPENDS lammps_sc125 REGEX "periodic")
  set(_lcli_pkg_lmp ${CMAKE_SOURCE_DIR}/build/lammps/lmp)
  if(DEFINED ENV{DUSTCAKE_PKG_LMP})
    set(_lcli_pkg_lmp $ENV{DUSTCAKE_PKG_LMP})
  endif()
  add_test(NAME cli.lammps.engine.wave_block_pkg
           COMMAND sh -c "[ -x \"$2\" ] || { echo \"$2 absent (the DUSTCAKE package, scripts/build-lammps.sh)\"; exit 77; }; DUSTCAKE_PKG_LMP=\"$2\" exec \"$1\" wave \"$3\" --engine lammps --force 5e-8N"
                   sh ${DCL} ${_lcli_pkg_lmp} ${DCL_OUT}/sc125.h5)
  set_tests_properties(cli.lammps.engine.wave_block_pkg PROPERTIES LABELS unit FIXTURES_REQUIRED lammps_sc125
                       SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "opened into a slab.*far-end mean speed 133\\.22234944[0-9]* m/s.*100/100 grains responded")
  # tensile --snapshot/--trajectory on LAMMPS: frames from its dump of every sample (start, every 5 samples, final).
  dustcake_lammps_cli_test(engine.tensile_frames
    ARGS tensile ${DCL_OUT}/sc125.h5 --engine lammps --model lammps-2021 --mode uniaxial --speed 0.01m/s
         --max-strain 1e-4 --sample-steps 20 --frame-every 5 --snapshot ${DCL_OUT}/sc125_final.h5
         --trajectory ${DCL_OUT}/sc125_frames.xyz --json --lammps-dir ${DCL_OUT}/sc125_tensile
    DEPENDS lammps_sc125 REGEX "\"samples\": ([0-9]+),.*\"snapshot\": \"[^\"]*sc125_final.h5\",.*\"trajectory_frames\": [1-9][0-9]*")
  add_test(NAME cli.lammps.engine.tensile_frames_snapshot COMMAND ${DCL} aggregate stats ${DCL_OUT}/sc125_final.h5 --json)
  set_tests_properties(cli.lammps.engine.tensile_frames_snapshot PROPERTIES LABELS unit FIXTURES_REQUIRED lammps_sc125
    DEPENDS cli.lammps.engine.tensile_frames PASS_REGULAR_EXPRESSION "\"grains\": 125,\n *\"contacts\": 375")
endif()
if(DUSTCAKE_LMP_FOR_TESTS)
  # Wall compression on LAMMPS: the embedded CSV columns, a curve, the LAMMPS engine keys.
  add_test(NAME cli.lammps.setup.sc_block COMMAND ${DCL} aggregate build sc --grains 64 -q -o ${DCL_OUT}/sc_block.h5)
  set_tests_properties(cli.lammps.setup.sc_block PROPERTIES FIXTURES_SETUP lammps_sc_block LABELS unit)
  dustcake_lammps_cli_test(engine.compress_walls
    ARGS compress ${DCL_OUT}/sc_block.h5 --engine lammps --model lammps-2021 --speed 1m/s --max-pressure 3e6Pa
         -o ${DCL_OUT}/sc_block.csv --json --lammps-dir ${DCL_OUT}/sc_block_walls
    DEPENDS lammps_sc_block REGEX "\"stop_reason\": \"pressure reached --max-pressure\".*\"engine\": \"lammps\".*\"filling_factor_final\": 0\\.[45]")
  dustcake_lammps_cli_test(engine.compress_walls_csv
    ARGS plot ${DCL_OUT}/sc_block.csv --x pressure_Pa --y filling_factor -o ${DCL_OUT}/sc_block.svg
    DEPENDS lammps_sc_block)
  set_tests_properties(cli.lammps.engine.compress_walls_csv PROPERTIES DEPENDS cli.lammps.engine.compress_walls)
endif()
dustcake_lammps_cli_test(engine.walls_flat_refused ARGS compress /nonexistent.h5 --engine lammps --model lammps-2021
  --walls flat -o x.csv REGEX "--walls = flat.*trap 11")
if(DUSTCAKE_LMP_FOR_TESTS)
  # wave AGGREGATE on LAMMPS: the embedded keys; every grain of the 4x4x4 block beyond the pushed layer responds,
  # at the engine's far-end speed 140.98 m/s (--model lammps-2021, same protocol; tests/lammps/test_experiments.cpp).
  dustcake_lammps_cli_test(engine.wave_block
    ARGS wave ${DCL_OUT}/sc_block.h5 --engine lammps --model lammps-2021 --force 5e-8N --json
         --lammps-dir ${DCL_OUT}/sc_block_wave
    DEPENDS lammps_sc_block REGEX "\"engine\": \"lammps\".*\"responded_grains\": 48.*\"far_mean_speed_m_per_s\": 140\\.98")
endif()

# `dustcake_bench --lammps`: pair_style dustcake against stock pair_style granular on the same deck, 1 and 2 ranks,
# with the build time of the package's lmp (JSON keys, on the tiny case; skipped without build/lammps/lmp).
if(DUSTCAKE_BUILD_BENCH)
  set(_bench_pkg_lmp ${CMAKE_SOURCE_DIR}/build/lammps/lmp)
  if(DEFINED ENV{DUSTCAKE_PKG_LMP})
    set(_bench_pkg_lmp $ENV{DUSTCAKE_PKG_LMP})
  endif()
  add_test(NAME cli.lammps.bench_package_json
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:dustcake_bench> -DPKG_LMP=${_bench_pkg_lmp}
                   -DOUT=${DCL_OUT}/bench_package.json -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/bench_lammps_json.cmake)
  set_tests_properties(cli.lammps.bench_package_json PROPERTIES LABELS unit SKIP_REGULAR_EXPRESSION "SKIPPED: " TIMEOUT 300)
  # `dustcake_bench --vcrit`: the time-to-v_crit keys on a coarse scan (dt = T_min/10, T_min/20), with stock lmp
  # when it is installed (16 LAMMPS runs).
  set(_bench_vcrit_lmp OFF)
  if(DUSTCAKE_LMP_FOR_TESTS)
    set(_bench_vcrit_lmp ON)
  endif()
  add_test(NAME cli.lammps.bench_vcrit_json
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:dustcake_bench> -DLMP=${_bench_vcrit_lmp}
                   -DOUT=${DCL_OUT}/bench_vcrit.json -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/bench_vcrit_json.cmake)
  set_tests_properties(cli.lammps.bench_vcrit_json PROPERTIES LABELS unit TIMEOUT 300)
endif()
