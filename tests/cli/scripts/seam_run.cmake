# Runs one experiment command (CMD, '|'-separated; @OUT@ is replaced by OUTDIR/VARIANT) and keeps its stdout in
# OUTDIR/VARIANT.json; fails when the command fails.
string(REPLACE "|" ";" cmd "${CMD}")
string(REPLACE "@OUT@" "${OUTDIR}/${VARIANT}" cmd "${cmd}")
file(MAKE_DIRECTORY ${OUTDIR})
if(PKG_LMP)  # a run of pair_style dustcake: needs the package's lmp, named to the CLI by $DUSTCAKE_PKG_LMP
  if(NOT EXISTS ${PKG_LMP})
    message(STATUS "SKIPPED: ${PKG_LMP} (LAMMPS with the DUSTCAKE package, scripts/build-lammps.sh) not found")
    return()
  endif()
  set(ENV{DUSTCAKE_PKG_LMP} ${PKG_LMP})
endif()
execute_process(COMMAND ${cmd} OUTPUT_FILE ${OUTDIR}/${VARIANT}.json ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${cmd} failed (${rc}): ${err}")
endif()
