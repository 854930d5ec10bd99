# LAMMPS CMake module of the DUSTCAKE package: goes to cmake/Modules/Packages/DUSTCAKE.cmake of a LAMMPS
# 29 Sep 2021 source tree (scripts/build-lammps.sh --mode full does it; docs/lammps.md, "Building the
# package into your own LAMMPS"). Links the dustcake library and compiles the package's sources as C++20
# (the rest of LAMMPS 2021 stays C++11; the package headers that LAMMPS includes name no dustcake type).
include(${LAMMPS_SOURCE_DIR}/DUSTCAKE/dustcake-deps.cmake)
target_link_libraries(lammps PRIVATE dustcake::physics)
file(GLOB _dustcake_package_sources ${LAMMPS_SOURCE_DIR}/DUSTCAKE/[^.]*.cpp)
# -ffp-contract=off as in dustcake's own build: the engine's formulas the package inlines (nbody/formulas.hpp) must
# round as the engine does, also where the cluster's LAMMPS is built with -march=native (FMA contraction would
# otherwise change the last digits and break the bitwise equality with the engine).
set_source_files_properties(${_dustcake_package_sources} PROPERTIES COMPILE_OPTIONS "-std=c++20;-ffp-contract=off")
