# Faults of the machine, not of the input: a full disk (a real tmpfs where the machine allows a private mount
# namespace; skipped otherwise). The library-level fault injection (RLIMIT_FSIZE, every writer) always runs:
# tests/io/test_write_faults.cpp.
set(_rel_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_reliability)
add_test(NAME cli.reliability.full_disk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/full_disk.sh $<TARGET_FILE:dustcake_cli> ${_rel_dir}/full_disk)
set_tests_properties(cli.reliability.full_disk PROPERTIES LABELS unit SKIP_RETURN_CODE 77
  SKIP_REGULAR_EXPRESSION "full_disk: [^\n]*: skipped"
  PASS_REGULAR_EXPRESSION "full_disk: all checks passed")
