# Stand-alone libFuzzer build of the table reader (needs clang with libFuzzer: Debian libclang-rt-14-dev).
# Not part of the main build or the default test run. Use scripts/fuzz.sh, or:
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
#   cmake --build build-fuzz && ./build-fuzz/fuzz_reader -max_total_time=60 CORPUS_DIR
cmake_minimum_required(VERSION 3.24)
project(dustcake_fuzz LANGUAGES C CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 17)
find_package(HDF5 REQUIRED COMPONENTS C)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_executable(fuzz_reader fuzz_reader.cpp ${ROOT}/lib/dustcake/reader/dustcake_table.cpp)
target_include_directories(fuzz_reader PRIVATE ${ROOT}/lib)
target_compile_definitions(fuzz_reader PRIVATE DUSTCAKE_READER_VERSION="fuzz")
target_compile_options(fuzz_reader PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_reader PRIVATE hdf5::hdf5)
