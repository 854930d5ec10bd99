# `lmp` = Debian's LAMMPS library (liblammps.so.0, 29 Sep 2021 - Update 2) + the DUSTCAKE package, the
# package's styles compiled against the source tree of that version and registered at start-up
# (launcher/lmp_dustcake.cpp). scripts/build-lammps.sh drives this; docs/lammps.md explains the choice.
cmake_minimum_required(VERSION 3.24)
project(dustcake_lammps LANGUAGES C CXX)

set(LAMMPS_SOURCE_DIR "" CACHE PATH "src/ of the LAMMPS source tree the library was built from")
set(LAMMPS_LIBRARY "/usr/lib/x86_64-linux-gnu/liblammps.so.0" CACHE FILEPATH "the LAMMPS shared library")
set(DUSTCAKE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.." CACHE PATH "the dustcake repository")
set(DUSTCAKE_BUILD_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../build" CACHE PATH "a dustcake build tree")
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/pair.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/fix_neigh_history.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR must be the src/ folder of the LAMMPS source tree (got '${LAMMPS_SOURCE_DIR}')")
endif()
if(NOT EXISTS "${LAMMPS_LIBRARY}")
  message(FATAL_ERROR "LAMMPS library ${LAMMPS_LIBRARY} not found (Debian package liblammps0)")
endif()

find_package(MPI REQUIRED COMPONENTS CXX)
include(${CMAKE_CURRENT_SOURCE_DIR}/DUSTCAKE/dustcake-deps.cmake)

file(GLOB DUSTCAKE_PACKAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/DUSTCAKE/*.cpp)
add_executable(lmp launcher/lmp_dustcake.cpp ${DUSTCAKE_PACKAGE_SOURCES})
set_target_properties(lmp PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# LAMMPS_SMALLBIG: Debian's build (`lmp -h`: "Active compile time flags"); the layouts of the classes the
# package uses must be the library's.
target_compile_definitions(lmp PRIVATE LAMMPS_SMALLBIG)
# No floating-point contraction, as in dustcake's build (DUSTCAKE/DUSTCAKE.cmake says why).
target_compile_options(lmp PRIVATE -ffp-contract=off)
# The engine's four-lane vectors (nbody/simd.hpp) that the pair style inlines never cross an ABI boundary (as in
# dustcake's build).
target_compile_options(lmp PRIVATE -Wno-psabi)
target_include_directories(lmp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/DUSTCAKE ${LAMMPS_SOURCE_DIR})
target_link_libraries(lmp PRIVATE ${LAMMPS_LIBRARY} MPI::MPI_CXX dustcake::physics)
