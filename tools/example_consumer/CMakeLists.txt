# Example SPH-side consumer of the table reader, in C. Builds inside dustcake, or stand-alone against an
# installed dustcake:
#   cmake -S tools/example_consumer -B build-consumer -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.24)
if(NOT TARGET dustcake::dustcake_table)
  project(dustcake_example_consumer LANGUAGES C CXX)
  find_package(dustcake 0.1 REQUIRED)
endif()
add_executable(dustcake_example_consumer compaction.c)
target_link_libraries(dustcake_example_consumer PRIVATE dustcake::dustcake_table m)
# The reader is C++: link with the C++ runtime.
set_target_properties(dustcake_example_consumer PROPERTIES LINKER_LANGUAGE CXX)
if(TARGET dustcake_warnings)
  target_link_libraries(dustcake_example_consumer PRIVATE dustcake_warnings)
  set_target_properties(dustcake_example_consumer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
