# Tests of the SPH table reader that link only dustcake_table (+ its HDF5) and doctest.
find_package(Threads REQUIRED)
add_executable(dustcake_reader_tests test_reader.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/doctest_main.cpp)
target_link_libraries(dustcake_reader_tests PRIVATE dustcake::dustcake_table doctest::doctest Threads::Threads dustcake_warnings)
doctest_discover_tests(dustcake_reader_tests PROPERTIES LABELS "unit")

# Writes the seed files (a good HDF5 table and a good CSV table) for the fuzzer and the replay.
add_executable(dustcake_reader_seeds write_seeds.cpp)
target_link_libraries(dustcake_reader_seeds PRIVATE hdf5::hdf5 dustcake_warnings)

# The libFuzzer target's function replayed on deterministic mutations of the seeds (GCC build, bounded:
# 2 x 400 inputs, a few seconds). The real fuzzer is tests/fuzz (clang), run by scripts/fuzz.sh.
add_executable(dustcake_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/fuzz_reader.cpp
                                    ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/replay_main.cpp)
target_link_libraries(dustcake_fuzz_replay PRIVATE dustcake::dustcake_table dustcake_warnings)
set(SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_test(NAME reader.fuzz_replay_mutations
         COMMAND ${CMAKE_COMMAND} -DSEEDS=${SEEDS} -DWRITE=$<TARGET_FILE:dustcake_reader_seeds>
                 -DREPLAY=$<TARGET_FILE:dustcake_fuzz_replay> -P ${CMAKE_CURRENT_SOURCE_DIR}/run_replay.cmake)
set_tests_properties(reader.fuzz_replay_mutations PROPERTIES LABELS "unit" PASS_REGULAR_EXPRESSION "no crash")
