# (helper script, run with cmake -P by tests/cli/table_build.cmake; label validation)
# `table build --compression-only` on the embedded engine, CONTROLS more times on it with `--perturb 1..CONTROLS`
# (every initial coordinate moved by one ulp: the null distribution of round-off alone) and with --engine lammps
# (pair_style dustcake, the package's lmp) with the same campaign, then the node-by-node comparison of the LAMMPS
# table against the embedded one: the Welch band at each phi and the controls' null (table_engines_compare.py).
# DC: dustcake; PKG_LMP: the package's lmp (SKIPPED when absent); PY: python3; COMPARE: the script; OUT: a work
# directory; ARGS: the table build options ('|'-separated); CONTROLS: the number of controls (default 3).
if(NOT EXISTS "${PKG_LMP}")
  message(STATUS "SKIPPED: ${PKG_LMP} (LAMMPS with the DUSTCAKE package, scripts/build-lammps.sh) not found")
  return()
endif()
if(NOT CONTROLS)
  set(CONTROLS 3)
endif()
set(ENV{DUSTCAKE_PKG_LMP} "${PKG_LMP}")
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
set(tables embedded lammps)
set(control_csv "")
foreach(j RANGE 1 ${CONTROLS})
  list(APPEND tables control${j})
  list(APPEND control_csv ${OUT}/control${j}.csv)
endforeach()
foreach(name IN LISTS tables)
  set(extra "")
  if(name STREQUAL "lammps")
    set(extra --engine lammps --lammps-dir ${OUT}/decks)
  elseif(name MATCHES "^control([0-9]+)$")
    set(extra --perturb ${CMAKE_MATCH_1})
  endif()
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND "${DC}" table build ${args} --compression-only ${extra} -o ${OUT}/${name}.h5
                          --csv ${OUT}/${name}.csv --quiet
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s")
  math(EXPR dt "${t1} - ${t0}")
  message("table build ${name}: ${dt} s")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "table build (${name}) failed (${rc}): ${err}")
  endif()
endforeach()
execute_process(COMMAND "${PY}" "${COMPARE}" ${OUT}/embedded.csv ${OUT}/lammps.csv --control ${control_csv}
                        --csv ${OUT}/nodes.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the LAMMPS table parts from the embedded one beyond the Welch band or the controls' null")
endif()
