# Every experiment command on both engines through the same code path (docs/ARCHITECTURE.md "Engines"): each
# runs on the embedded engine, on LAMMPS (--engine lammps --lammps-dir DIR) and once more parsing DIR back
# (--parse-only DIR); the JSON keys and the file columns are the same on both engines, and the parsed-back run
# gives the same JSON and files as the run. Needs the real lmp (CI installs it); skipped (not added) without.
find_program(DUSTCAKE_LMP_FOR_SEAM lmp)
set(_seam_dir ${CMAKE_CURRENT_BINARY_DIR}/seam)
file(MAKE_DIRECTORY ${_seam_dir})
set(_seam_dc $<TARGET_FILE:dustcake_cli>)

# dustcake_seam_test(NAME ARGS command... [FILES name...] [DEPENDS fixture]): @OUT@ in ARGS is the variant's prefix.
function(dustcake_seam_test name)
  cmake_parse_arguments(T "" "DEPENDS" "ARGS;FILES" ${ARGN})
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
    add_test(NAME cli.seam.${name}.${v}
             COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DOUTDIR=${out} -DVARIANT=${v} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/seam_run.cmake)
    set_tests_properties(cli.seam.${name}.${v} PROPERTIES LABELS unit FIXTURES_SETUP seam_${name})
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
           COMMAND ${CMAKE_COMMAND} -DOUTDIR=${out} -DFILES=${files} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/seam_compare.cmake)
  set_tests_properties(cli.seam.${name}.compare PROPERTIES LABELS unit FIXTURES_REQUIRED seam_${name} DEPENDS ${prev})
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
