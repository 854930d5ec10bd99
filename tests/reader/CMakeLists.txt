# Tests of the SPH table reader that link only dustcake_table (+ its HDF5) and doctest.
find_package(Threads REQUIRED)
add_executable(dustcake_reader_tests test_reader.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/doctest_main.cpp)
target_link_libraries(dustcake_reader_tests PRIVATE dustcake::dustcake_table doctest::doctest Threads::Threads dustcake_warnings)
doctest_discover_tests(dustcake_reader_tests PROPERTIES LABELS "unit")

# Writes the seed files (a good HDF5 table and a good CSV table) for the fuzzer and the replay.
add_executable(dustcake_reader_seeds write_seeds.cpp)
target_link_libraries(dustcake_reader_seeds PRIVATE hdf5::hdf5 dustcake_warnings)
target_include_directories(dustcake_reader_seeds PRIVATE ${PROJECT_SOURCE_DIR}/lib)

# The libFuzzer target's function replayed on deterministic mutations of the seeds (GCC build, bounded:
# a few seconds). The real fuzzer is tests/fuzz (clang), run by scripts/fuzz.sh.
add_executable(dustcake_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/fuzz_reader.cpp
                                    ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/replay_main.cpp)
target_link_libraries(dustcake_fuzz_replay PRIVATE dustcake::dustcake_table dustcake_warnings)
# The seeds of today's format (sealed and unsealed 1.8-format HDF5 with UTF-8 strings, CSV), and the sealed one's
# content mutated and sealed again (--reseal: HDF5 itself parses corrupt bytes behind a valid seal, as from a
# writer with a bug). Clean under AddressSanitizer + UBSan (scripts/sanitize.sh) thanks to the pre-check of the
# global heaps (reader/hdf5_precheck.hpp): without it libhdf5 1.10.8 crashes in H5HG_read on 4 in 400.
add_test(NAME reader.fuzz_replay_mutations
         COMMAND ${CMAKE_COMMAND} -DSEEDS=${CMAKE_CURRENT_BINARY_DIR}/seeds "-DFILES=modern.h5;sealed.h5;good.csv" -DRESEAL=ON
                 -DWRITE=$<TARGET_FILE:dustcake_reader_seeds> -DREPLAY=$<TARGET_FILE:dustcake_fuzz_replay>
                 -DREGRESSIONS=${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/regressions -P ${CMAKE_CURRENT_SOURCE_DIR}/run_replay.cmake)
set_tests_properties(reader.fuzz_replay_mutations PROPERTIES LABELS "unit" PASS_REGULAR_EXPRESSION "no crash"
                     FAIL_REGULAR_EXPRESSION "failed|CMake Error")
# The legacy seed (HDF5's earliest format: v1 object headers without metadata checksums, as dustcake wrote
# before sealing its tables). libhdf5 1.10.8 decodes v1 attribute messages without bounds checks: under
# AddressSanitizer mutation 47 (a dataspace-size field of a root attribute) makes libhdf5 itself read past its
# buffer, inside H5O_attr_decode. Unsealed legacy files are therefore parsed on libhdf5's robustness alone
# (docs/table-format.md "Content checksum"); this replay checks dustcake's own code on them and is left out of
# sanitizer builds.
if(NOT DUSTCAKE_SANITIZE)
  add_test(NAME reader.fuzz_replay_legacy
           COMMAND ${CMAKE_COMMAND} -DSEEDS=${CMAKE_CURRENT_BINARY_DIR}/seeds_legacy -DFILES=good.h5
                   -DWRITE=$<TARGET_FILE:dustcake_reader_seeds> -DREPLAY=$<TARGET_FILE:dustcake_fuzz_replay>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_replay.cmake)
  set_tests_properties(reader.fuzz_replay_legacy PROPERTIES LABELS "unit" PASS_REGULAR_EXPRESSION "no crash"
                       FAIL_REGULAR_EXPRESSION "failed|CMake Error")
endif()

# The Fortran module binds the whole C ABI (functions and constants).
add_test(NAME reader.fortran_module_complete
         COMMAND ${CMAKE_COMMAND} -DHEADER=${PROJECT_SOURCE_DIR}/lib/dustcake/reader/dustcake_table.h
                 -DMODULE=${PROJECT_SOURCE_DIR}/lib/dustcake/reader/dustcake_table.f90
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/fortran_complete.cmake)
set_tests_properties(reader.fortran_module_complete PROPERTIES LABELS "unit" PASS_REGULAR_EXPRESSION "covers the C ABI")

# The header evaluator in device code: compiled with nvcc wherever the CUDA toolkit is found (run only where a
# GPU is: the test exits 77, skipped, without one). Run by hand on a GPU machine:
#   build/tests/reader/dustcake_reader_cuda_test [TABLE]
include(CheckLanguage)
check_language(CUDA)
if(CMAKE_CUDA_COMPILER AND NOT DUSTCAKE_SANITIZE)
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
  add_executable(dustcake_reader_cuda_test cuda/device_eval.cu)
  # sm_80 (A100) and sm_90 (H100/H200) code, plus compute_90 PTX for later GPUs.
  set_target_properties(dustcake_reader_cuda_test PROPERTIES CUDA_ARCHITECTURES "80-real;90" CUDA_STANDARD 17)
  target_include_directories(dustcake_reader_cuda_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dustcake_reader_cuda_test PRIVATE dustcake::dustcake_table hdf5::hdf5 CUDA::cudart)
  add_test(NAME reader.cuda_device_eval COMMAND dustcake_reader_cuda_test)
  set_tests_properties(reader.cuda_device_eval PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77)
else()
  message(STATUS "CUDA toolkit not found: the device test of the header evaluator is not built")
endif()
