# (helper script, run with cmake -P by tests/cli/table_build.cmake; label validation)
# `table build` on the embedded engine and with --engine lammps (pair_style dustcake, the package's lmp) with the
# same small campaign, then the node-by-node comparison against the embedded table's band
# (table_engines_compare.py). DC: dustcake; PKG_LMP: the package's lmp (SKIPPED when absent); PY: python3;
# COMPARE: the script; OUT: a work directory; ARGS: the table build options ('|'-separated).
if(NOT EXISTS "${PKG_LMP}")
  message(STATUS "SKIPPED: ${PKG_LMP} (LAMMPS with the DUSTCAKE package, scripts/build-lammps.sh) not found")
  return()
endif()
set(ENV{DUSTCAKE_PKG_LMP} "${PKG_LMP}")
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
foreach(engine embedded lammps)
  set(extra "")
  if(engine STREQUAL "lammps")
    set(extra --engine lammps --lammps-dir ${OUT}/decks)
  endif()
  execute_process(COMMAND "${DC}" table build ${args} ${extra} -o ${OUT}/${engine}.h5 --csv ${OUT}/${engine}.csv --quiet
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "table build (${engine}) failed (${rc}): ${err}")
  endif()
endforeach()
execute_process(COMMAND "${PY}" "${COMPARE}" ${OUT}/embedded.csv ${OUT}/lammps.csv --csv ${OUT}/nodes.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the LAMMPS table parts from the embedded one's band")
endif()
