# The dustcake library. Every module under lib/dustcake/ except reader/ (the SPH-facing table reader,
# which depends on HDF5 only and is built as its own target) is part of dustcake::dustcake.
file(GLOB_RECURSE DUSTCAKE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dustcake/*.cpp)
list(FILTER DUSTCAKE_SOURCES EXCLUDE REGEX "/dustcake/reader/")

add_library(dustcake STATIC ${DUSTCAKE_SOURCES})
add_library(dustcake::dustcake ALIAS dustcake)
target_include_directories(dustcake PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(dustcake
  PUBLIC Eigen3::Eigen
  PRIVATE GSL::gsl tomlplusplus::tomlplusplus hdf5::hdf5 dustcake_warnings)
if(DUSTCAKE_WITH_OPENMP)
  target_link_libraries(dustcake PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(dustcake PUBLIC DUSTCAKE_WITH_OPENMP=1)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dustcake/reader/CMakeLists.txt)
  add_subdirectory(dustcake/reader)
endif()
