find_package(doctest REQUIRED)
include(${doctest_DIR}/doctest.cmake)

# Unit/physics tests: every .cpp under tests/<module>/ except tests/validation/ and tests/cli/.
file(GLOB_RECURSE DUSTCAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER DUSTCAKE_TEST_SOURCES EXCLUDE REGEX "/tests/(validation|cli|reader|fuzz)/")
add_executable(dustcake_tests ${DUSTCAKE_TEST_SOURCES})
target_include_directories(dustcake_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dustcake_tests PRIVATE dustcake::dustcake doctest::doctest dustcake_warnings)
# The source tree's path, for the few tests that read shipped files (DUSTCAKE_SOURCE_DIR), comes from one generated
# header that only they include: as a -D on every test's compile line it made each checkout recompile all tests
# (ccache keys on the line), and its value is only needed where it is used.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/support/source_dir.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/dustcake_test_source_dir.hpp @ONLY)
target_include_directories(dustcake_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The HDF5 C API, for tests that write deliberately malformed files (tests/aggregate/test_io_hdf5_faults.cpp).
target_link_libraries(dustcake_tests PRIVATE hdf5::hdf5)
# A test case whose filter matches nothing would pass without running (doctest exits 0 on "test cases: 0"): a name
# with a ';' is cut there by CMake's lists, so its --test-case matches no case. Every discovered test therefore fails
# when doctest ran no test case (the regex avoids spaces, which the property list cannot carry).
set(DUSTCAKE_DOCTEST_NONE_RAN "test.cases:.0.[|]")
doctest_discover_tests(dustcake_tests PROPERTIES LABELS "unit" FAIL_REGULAR_EXPRESSION "${DUSTCAKE_DOCTEST_NONE_RAN}")

# Long validation runs: `ctest -L validation`.
file(GLOB DUSTCAKE_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*.cpp)
if(DUSTCAKE_VALIDATION_SOURCES)
  add_executable(dustcake_validation ${DUSTCAKE_VALIDATION_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/support/doctest_main.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/lammps_pkg/pkg_lmp.cpp)
  target_include_directories(dustcake_validation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dustcake_validation PRIVATE dustcake::dustcake doctest::doctest dustcake_warnings)
  target_include_directories(dustcake_validation PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  doctest_discover_tests(dustcake_validation PROPERTIES LABELS "validation" FAIL_REGULAR_EXPRESSION "${DUSTCAKE_DOCTEST_NONE_RAN}")
endif()

# The DUSTCAKE LAMMPS package built the cluster way (the whole of LAMMPS with CMake, 10-20 min on 2 cores) and
# the package's tests against that binary; the default suite runs them against build/lammps/lmp.
add_test(NAME lammps_package_full_build
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/lammps-full-check.sh $<TARGET_FILE:dustcake_tests>)
set_tests_properties(lammps_package_full_build PROPERTIES LABELS "validation;lammps-full" TIMEOUT 5400)

# Command-line tests (exit codes, messages, JSON keys).
if(DUSTCAKE_BUILD_TOOLS)
  file(GLOB DUSTCAKE_CLI_TEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
  foreach(f ${DUSTCAKE_CLI_TEST_FILES})
    include(${f})
  endforeach()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reader/CMakeLists.txt)
  add_subdirectory(reader)
endif()

# Table tests (tests/tables/) make bad HDF5 files with the C API, compare the library with the reader
# (dustcake_table) and parse the miluphcuda snippet back with libconfig.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBCONFIG REQUIRED IMPORTED_TARGET libconfig)
target_link_libraries(dustcake_tests PRIVATE hdf5::hdf5 dustcake::dustcake_table PkgConfig::LIBCONFIG)
