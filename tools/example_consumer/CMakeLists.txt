# Example SPH-side consumer of the table reader, in C. Builds inside dustcake, or stand-alone against an
# installed dustcake, as a C-only project (the target dustcake::dustcake_table brings the C++ runtime and
# libm the reader needs):
#   cmake -S tools/example_consumer -B build-consumer -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.24)
if(NOT TARGET dustcake::dustcake_table)
  project(dustcake_example_consumer LANGUAGES C)
  find_package(dustcake 0.1 REQUIRED)
endif()
add_executable(dustcake_example_consumer compaction.c)
# m: compaction.c itself calls pow and fabs.
target_link_libraries(dustcake_example_consumer PRIVATE dustcake::dustcake_table m)
if(TARGET dustcake_warnings)
  target_link_libraries(dustcake_example_consumer PRIVATE dustcake_warnings)
  set_target_properties(dustcake_example_consumer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# Fortran example (optional: only where a Fortran compiler is found) using the bind(C) module.
include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  if(TARGET dustcake_table)
    set(_dustcake_f90 ${PROJECT_SOURCE_DIR}/lib/dustcake/reader/dustcake_table.f90)
  else()
    find_file(_dustcake_f90 dustcake_table.f90 PATHS ${dustcake_DIR}/../../../include/dustcake/reader NO_DEFAULT_PATH)
  endif()
  if(_dustcake_f90)
    add_executable(dustcake_fortran_example ${_dustcake_f90} fortran_example.f90)
    target_link_libraries(dustcake_fortran_example PRIVATE dustcake::dustcake_table)
    if(TARGET dustcake_warnings)
      set_target_properties(dustcake_fortran_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    endif()
  endif()
endif()
