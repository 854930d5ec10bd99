# Writes the seeds, then replays 400 deterministic mutations of each through the fuzz target.
file(MAKE_DIRECTORY ${SEEDS})
execute_process(COMMAND ${WRITE} ${SEEDS} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "writing seeds failed: ${rc}")
endif()
execute_process(COMMAND ${REPLAY} --mutate 400 7 ${SEEDS}/good.h5 ${SEEDS}/good.csv RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "replay failed (${rc})")
endif()
