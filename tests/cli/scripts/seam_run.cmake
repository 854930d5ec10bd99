# Runs one experiment command (CMD, '|'-separated; @OUT@ is replaced by OUTDIR/VARIANT) and keeps its stdout in
# OUTDIR/VARIANT.json; fails when the command fails.
string(REPLACE "|" ";" cmd "${CMD}")
string(REPLACE "@OUT@" "${OUTDIR}/${VARIANT}" cmd "${cmd}")
file(MAKE_DIRECTORY ${OUTDIR})
execute_process(COMMAND ${cmd} OUTPUT_FILE ${OUTDIR}/${VARIANT}.json ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${cmd} failed (${rc}): ${err}")
endif()
