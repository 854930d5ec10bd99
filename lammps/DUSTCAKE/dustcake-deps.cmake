# The dustcake library as an imported target, for building the DUSTCAKE package into a LAMMPS binary.
# Needs DUSTCAKE_SOURCE_DIR (the dustcake repository) and DUSTCAKE_BUILD_DIR (a build tree of it, with
# lib/libdustcake.a: `cmake -S . -B build && cmake --build build --target dustcake`). The link dependencies
# are those of lib/CMakeLists.txt.
if(NOT TARGET dustcake::physics)
  if(NOT DUSTCAKE_SOURCE_DIR OR NOT EXISTS "${DUSTCAKE_SOURCE_DIR}/lib/dustcake/nbody/registry.hpp")
    message(FATAL_ERROR "DUSTCAKE package: set DUSTCAKE_SOURCE_DIR to the dustcake repository (got '${DUSTCAKE_SOURCE_DIR}')")
  endif()
  set(_dustcake_lib "${DUSTCAKE_BUILD_DIR}/lib/libdustcake.a")
  if(NOT EXISTS "${_dustcake_lib}")
    message(FATAL_ERROR "DUSTCAKE package: ${_dustcake_lib} not found; build dustcake first "
                        "(cmake -S ${DUSTCAKE_SOURCE_DIR} -B <dir> && cmake --build <dir> --target dustcake) and "
                        "set DUSTCAKE_BUILD_DIR=<dir>")
  endif()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(GSL REQUIRED)
  find_package(tomlplusplus REQUIRED)
  enable_language(C)  # FindHDF5 compiles a C test (LAMMPS itself enables only CXX)
  find_package(HDF5 REQUIRED COMPONENTS C)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  add_library(dustcake::physics STATIC IMPORTED)
  set_target_properties(dustcake::physics PROPERTIES
    IMPORTED_LOCATION "${_dustcake_lib}"
    INTERFACE_INCLUDE_DIRECTORIES "${DUSTCAKE_SOURCE_DIR}/lib;${DUSTCAKE_BUILD_DIR}/generated"
    INTERFACE_COMPILE_DEFINITIONS "DUSTCAKE_WITH_OPENMP=1"
    INTERFACE_LINK_LIBRARIES
      "Eigen3::Eigen;$<LINK_ONLY:GSL::gsl>;$<LINK_ONLY:tomlplusplus::tomlplusplus>;$<LINK_ONLY:hdf5::hdf5>;$<LINK_ONLY:OpenMP::OpenMP_CXX>")
  # LINK_ONLY: the libraries dustcake's own objects need, without their compile requirements (toml++ would
  # otherwise raise the C++ standard of every LAMMPS source to C++17, OpenMP add -fopenmp to them).
endif()
