# Every experiment command on both engines through the same code path (docs/ARCHITECTURE.md "Engines"): each
# runs on the embedded engine, on LAMMPS (--engine lammps --lammps-dir DIR) and once more parsing DIR back
# (--parse-only DIR); the JSON keys and the file columns are the same on both engines, and the parsed-back run
# gives the same JSON and files as the run. Needs the real lmp (CI installs it); skipped (not added) without.
find_program(DUSTCAKE_LMP_FOR_SEAM lmp)
set(_seam_dir ${CMAKE_CURRENT_BINARY_DIR}/seam)
file(MAKE_DIRECTORY ${_seam_dir})
set(_seam_dc $<TARGET_FILE:dustcake_cli>)

# The DUSTCAKE package's lmp (scripts/build-lammps.sh); the PKG tests skip at run time when it is absent (it is
# built after dustcake, so it may not exist when CMake configures).
set(_seam_pkg_lmp ${CMAKE_SOURCE_DIR}/build/lammps/lmp)
if(DEFINED ENV{DUSTCAKE_PKG_LMP})
  set(_seam_pkg_lmp $ENV{DUSTCAKE_PKG_LMP})
endif()
find_package(Python3 COMPONENTS Interpreter QUIET)

# dustcake_seam_test(NAME ARGS command... [FILES name...] [DEPENDS fixture] [PKG] [AGREE tol] [FLOOR f]
#                    [SKIP key...]): @OUT@ in ARGS is the variant's prefix. PKG: the model runs on LAMMPS through
# pair_style dustcake (the package's lmp, found as the CLI finds it: $DUSTCAKE_PKG_LMP); AGREE: a test
# cli.seam.NAME.agree that every number of the JSON is the embedded engine's to `tol` (seam_agree.py; SKIP: keys
# left out, e.g. those sampled at other steps).
function(dustcake_seam_test name)
  cmake_parse_arguments(T "PKG" "DEPENDS;AGREE;FLOOR" "ARGS;FILES;SKIP" ${ARGN})
  set(out ${_seam_dir}/${name})
  set(variants embedded lammps parsed)
  set(extra_embedded "")
  set(extra_lammps --engine|lammps|--lammps-dir|${out}/decks)
  set(extra_parsed --parse-only|${out}/decks)
  string(REPLACE ";" "|" args "${T_ARGS}")
  set(prev "")
  foreach(v ${variants})
    set(cmd "${_seam_dc}|${args}")
    if(extra_${v})
      set(cmd "${cmd}|${extra_${v}}")
    endif()
    set(pkg_args "")
    if(T_PKG)
      set(pkg_args -DPKG_LMP=${_seam_pkg_lmp})
    endif()
    add_test(NAME cli.seam.${name}.${v}
             COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DOUTDIR=${out} -DVARIANT=${v} ${pkg_args}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/seam_run.cmake)
    set_tests_properties(cli.seam.${name}.${v} PROPERTIES LABELS unit FIXTURES_SETUP seam_${name}
                         SKIP_REGULAR_EXPRESSION "SKIPPED: ")
    if(T_DEPENDS)
      set_tests_properties(cli.seam.${name}.${v} PROPERTIES FIXTURES_REQUIRED ${T_DEPENDS})
    endif()
    if(prev)
      set_tests_properties(cli.seam.${name}.${v} PROPERTIES DEPENDS ${prev})
    endif()
    set(prev cli.seam.${name}.${v})
  endforeach()
  string(REPLACE ";" "|" files "${T_FILES}")
  add_test(NAME cli.seam.${name}.compare
           COMMAND ${CMAKE_COMMAND} -DOUTDIR=${out} -DFILES=${files} ${pkg_args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/seam_compare.cmake)
  set_tests_properties(cli.seam.${name}.compare PROPERTIES LABELS unit FIXTURES_REQUIRED seam_${name} DEPENDS ${prev}
                       SKIP_REGULAR_EXPRESSION "SKIPPED: ")
  if(T_AGREE AND Python3_Interpreter_FOUND)
    string(REPLACE ";" "," skip "${T_SKIP}")
    set(agree_args ${out} ${T_AGREE})
    if(T_FLOOR)
      list(APPEND agree_args --floor ${T_FLOOR})
    endif()
    if(skip)
      list(APPEND agree_args --skip ${skip})
    endif()
    add_test(NAME cli.seam.${name}.agree
             COMMAND ${CMAKE_COMMAND} -DPKG_LMP=${_seam_pkg_lmp} -DOUTDIR=${out}
                     "-DAGREE=${Python3_EXECUTABLE}|${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/seam_agree.py|${agree_args}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/seam_compare.cmake)
    set_tests_properties(cli.seam.${name}.agree PROPERTIES LABELS unit FIXTURES_REQUIRED seam_${name}
                         DEPENDS cli.seam.${name}.compare SKIP_REGULAR_EXPRESSION "SKIPPED: ")
  endif()
endfunction()

if(DUSTCAKE_LMP_FOR_SEAM)
  add_test(NAME cli.seam.setup.block COMMAND ${_seam_dc} aggregate build sc --grains 64 -q -o ${_seam_dir}/block.h5)
  add_test(NAME cli.seam.setup.lattice COMMAND ${_seam_dc} aggregate build sc --grains 125 --periodic -q -o ${_seam_dir}/lattice.h5)
  set_tests_properties(cli.seam.setup.block PROPERTIES FIXTURES_SETUP seam_block LABELS unit)
  set_tests_properties(cli.seam.setup.lattice PROPERTIES FIXTURES_SETUP seam_lattice LABELS unit)
  # The lammps-2021 sub-models (what LAMMPS runs) on both engines.
  set(_l2021 --model lammps-2021)
  dustcake_seam_test(collide ARGS collide ${_l2021} --damping none --dt-fraction 0.002 --velocity 0.05:0.2 --samples 2
                     --precision 0.05 --json)
  dustcake_seam_test(chain ARGS wave chain --grains 12 ${_l2021} --amplitude 0.1 0.2 --json)
  dustcake_seam_test(vibrate ARGS vibrate --periods 20 ${_l2021} -o @OUT@.csv --json FILES .csv)
  dustcake_seam_test(wave ARGS wave ${_seam_dir}/block.h5 ${_l2021} --force 5e-8N --csv @OUT@.csv --json FILES .csv
                     DEPENDS seam_block)
  dustcake_seam_test(compress ARGS compress ${_seam_dir}/block.h5 ${_l2021} --speed 1m/s --max-pressure 3e6Pa
                     -o @OUT@.csv --h5 @OUT@.h5 --json FILES .csv DEPENDS seam_block)
  dustcake_seam_test(compress_periodic ARGS compress ${_seam_dir}/lattice.h5 --periodic ${_l2021} --speed 1m/s
                     --max-filling-factor 0.55 --max-pressure 1e9Pa -o @OUT@.csv --json FILES .csv DEPENDS seam_lattice)
  set(_slow --damping none --speed 3e-3m/s --sample-steps 20)
  dustcake_seam_test(tensile ARGS tensile ${_seam_dir}/lattice.h5 ${_l2021} ${_slow} --max-strain 2e-4
                     --modulus-strain 1e-4 --smoothing-strain 0 -o @OUT@.csv --json FILES .csv DEPENDS seam_lattice)
  dustcake_seam_test(uniaxial ARGS tensile ${_seam_dir}/lattice.h5 --mode uniaxial ${_l2021} ${_slow} --max-strain 1e-4
                     -o @OUT@.csv --json FILES .csv DEPENDS seam_lattice)
  dustcake_seam_test(shear ARGS tensile ${_seam_dir}/lattice.h5 --mode shear --axis x ${_l2021} ${_slow}
                     --max-strain 1e-4 -o @OUT@.csv --json FILES .csv DEPENDS seam_lattice)
endif()

# The paper's model (the `default` preset) on LAMMPS through pair_style dustcake, the DUSTCAKE package: the same
# protocol, the same time step, the engine's own contact model, so the numbers are the embedded engine's to
# round-off (AGREE) but where LAMMPS samples otherwise (SKIP, with the reason). Skipped without build/lammps/lmp.
add_test(NAME cli.seam.setup.pkg_block COMMAND ${_seam_dc} aggregate build sc --grains 27 -q -o ${_seam_dir}/pkg_block.h5)
add_test(NAME cli.seam.setup.pkg_lattice COMMAND ${_seam_dc} aggregate build sc --grains 64 --periodic -q
         -o ${_seam_dir}/pkg_lattice.h5)
set_tests_properties(cli.seam.setup.pkg_block PROPERTIES FIXTURES_SETUP seam_pkg_block LABELS unit)
set_tests_properties(cli.seam.setup.pkg_lattice PROPERTIES FIXTURES_SETUP seam_pkg_lattice LABELS unit)
# collide: the embedded protocol step for step (lammps::run_collision's impact deck: the same placement, time step
# and verdict rules, read from every step's row): verdicts, restitution, contact times and the v_crit bisection.
dustcake_seam_test(collide_pkg PKG ARGS collide --velocity 0.5:2 --samples 2 --precision 0.05 --json AGREE 1e-9)
# Oblique impacts: a sphere at an impact parameter of r0/2 ...
dustcake_seam_test(collide_oblique_pkg PKG ARGS collide --impact-parameter 0.3um --velocity 0.05:2 --samples 3
                   --precision 0.01 --json AGREE 1e-9)
# ... the flat wall (fix wall/dustcake): v_crit onto a flat with silica-pd08's asperities (its calibration,
# 1.2 m/s), and an impact at 0.7 rad from the normal (sliding on the wall)
dustcake_seam_test(collide_flat_pkg PKG ARGS collide --target flat --velocity 1:2 --samples 2 --precision 1e-3 --json
                   AGREE 1e-9)
dustcake_seam_test(collide_angle_pkg PKG ARGS collide --target flat --angle 0.7 --velocity 0.5:3 --samples 3
                   --precision 0.01 --json AGREE 1e-9)
dustcake_seam_test(collide_wall_grain_pkg PKG ARGS collide --target wall-grain --velocity 0.5:2 --samples 2
                   --precision 0.05 --json AGREE 1e-9)
dustcake_seam_test(chain_pkg PKG ARGS wave chain --grains 12 --amplitude 0.1 0.2 --json AGREE 1e-9)
dustcake_seam_test(vibrate_pkg PKG ARGS vibrate --periods 20 -o @OUT@.csv --json FILES .csv AGREE 1e-9)
dustcake_seam_test(wave_pkg PKG ARGS wave ${_seam_dir}/pkg_block.h5 --force 5e-8N --csv @OUT@.csv --json FILES .csv
                   DEPENDS seam_pkg_block AGREE 1e-9)
# The pulse with its paired zero-push control (--control) on the periodic lattice opened along z: on LAMMPS the
# pushed grains and their unpushed twins in one deck, the engine's stop rule, the same analysis (finish_pulse).
dustcake_seam_test(wave_control_pkg PKG ARGS wave ${_seam_dir}/pkg_lattice.h5 --control --force 1e-8N --threshold 2e-12m
                   --csv @OUT@.csv --json FILES .csv DEPENDS seam_pkg_lattice AGREE 1e-9)
# compress between wall grains: the deck writes a frame at each step the embedded sampling rule picks and
# lammps::run_compress applies the embedded stop rule (the deck's halt only bounds the run), so the samples are
# the engine's (a 60-grain BPCA cake against a one-ulp control: tests/lammps_pkg/test_walls_compression.cpp).
dustcake_seam_test(compress_pkg PKG ARGS compress ${_seam_dir}/pkg_block.h5 --speed 1m/s --max-pressure 3e6Pa
                   -o @OUT@.csv --json FILES .csv DEPENDS seam_pkg_block AGREE 1e-9)
# compress between flat walls (fix wall/dustcake, the engine's nbody::Wall): the same deck and reader
dustcake_seam_test(compress_flat_pkg PKG ARGS compress ${_seam_dir}/pkg_block.h5 --walls flat --speed 1m/s
                   --max-pressure 3e6Pa -o @OUT@.csv --json FILES .csv DEPENDS seam_pkg_block AGREE 1e-9)
dustcake_seam_test(compress_periodic_pkg PKG ARGS compress ${_seam_dir}/pkg_lattice.h5 --periodic --speed 1m/s
                   --max-filling-factor 0.55 --max-pressure 1e9Pa -o @OUT@.csv --json FILES .csv
                   DEPENDS seam_pkg_lattice AGREE 1e-9)
# The expansion probe of the live state: on LAMMPS a run from the restart the compression wrote at the probe's
# sample (fix dustcake/resume), analysed by the same finish_probe (125 grains: a 64-grain box stops at 8 r0).
add_test(NAME cli.seam.setup.pkg_lattice125 COMMAND ${_seam_dc} aggregate build sc --grains 125 --periodic -q
         -o ${_seam_dir}/pkg_lattice125.h5)
set_tests_properties(cli.seam.setup.pkg_lattice125 PROPERTIES FIXTURES_SETUP seam_pkg_lattice125 LABELS unit)
dustcake_seam_test(compress_periodic_probe_pkg PKG ARGS compress ${_seam_dir}/pkg_lattice125.h5 --periodic --speed 1m/s
                   --max-filling-factor 0.55 --max-pressure 1e9Pa --probe-phi 0.53 -o @OUT@.csv --json FILES .csv
                   DEPENDS seam_pkg_lattice125 AGREE 1e-9)
set(_pslow --damping none --speed 3e-3m/s --sample-steps 20)
dustcake_seam_test(tensile_pkg PKG ARGS tensile ${_seam_dir}/pkg_lattice.h5 ${_pslow} --max-strain 2e-4
                   --modulus-strain 1e-4 --smoothing-strain 0 -o @OUT@.csv --json FILES .csv DEPENDS seam_pkg_lattice
                   AGREE 1e-9)
dustcake_seam_test(uniaxial_pkg PKG ARGS tensile ${_seam_dir}/pkg_lattice.h5 --mode uniaxial ${_pslow} --max-strain 1e-4
                   -o @OUT@.csv --json FILES .csv DEPENDS seam_pkg_lattice AGREE 1e-9)
dustcake_seam_test(shear_pkg PKG ARGS tensile ${_seam_dir}/pkg_lattice.h5 --mode shear --axis x ${_pslow}
                   --max-strain 1e-4 -o @OUT@.csv --json FILES .csv DEPENDS seam_pkg_lattice AGREE 1e-9)

# The package on 2 MPI ranks (mpirun -np 2 lmp; the domain split along z, ghosts and reverse communication) gives
# the 1-rank numbers (to 1e-9) and the same sample rows, for the decks added since the 2-rank runs of the bench:
# the impact deck (flat, oblique, wall-grain), flat walls, the pulse's paired control, the periodic box.
function(dustcake_ranks_test name)
  cmake_parse_arguments(T "" "DEPENDS" "ARGS" ${ARGN})
  add_test(NAME cli.lammps.ranks2.${name}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/ranks_agree.sh ${_seam_dc} ${_seam_pkg_lmp}
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/seam_agree.py ${_seam_dir}/ranks2_${name} 1e-9 -- ${T_ARGS})
  set_tests_properties(cli.lammps.ranks2.${name} PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  if(T_DEPENDS)
    set_tests_properties(cli.lammps.ranks2.${name} PROPERTIES FIXTURES_REQUIRED ${T_DEPENDS})
  endif()
endfunction()
if(Python3_Interpreter_FOUND)
  # (impacts at two speeds each, no v_crit bisection: a bisection is a dozen mpirun starts)
  dustcake_ranks_test(collide_flat ARGS collide --target flat --velocity 1:2 --samples 2 --no-vcrit --json)
  dustcake_ranks_test(collide_oblique ARGS collide --impact-parameter 0.3um --velocity 0.05:2 --samples 2 --no-vcrit
                      --json)
  dustcake_ranks_test(collide_wall_grain ARGS collide --target wall-grain --velocity 0.5:2 --samples 2 --no-vcrit
                      --json)
  dustcake_ranks_test(wave_control ARGS wave ${_seam_dir}/pkg_lattice.h5 --control --force 1e-8N --threshold 2e-12m
                      --csv @OUT@.csv --json DEPENDS seam_pkg_lattice)
  dustcake_ranks_test(compress_flat ARGS compress ${_seam_dir}/pkg_block.h5 --walls flat --speed 1m/s
                      --max-pressure 3e6Pa -o @OUT@.csv --json DEPENDS seam_pkg_block)
  dustcake_ranks_test(compress_periodic ARGS compress ${_seam_dir}/pkg_lattice.h5 --periodic --speed 1m/s
                      --max-filling-factor 0.55 --max-pressure 1e9Pa -o @OUT@.csv --json DEPENDS seam_pkg_lattice)
endif()
