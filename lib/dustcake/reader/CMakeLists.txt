# dustcake_table: the SPH-facing table reader. C ABI (dustcake_table.h) + header-only C++ evaluator
# (evaluator.hpp). Depends on HDF5 only -- never on Eigen, GSL or the rest of dustcake -- so SPH codes
# can link it (find_package(dustcake) -> dustcake::dustcake_table) or vendor the two headers and one source.
include(GNUInstallDirs)  # before the INSTALL_INTERFACE include path below uses CMAKE_INSTALL_INCLUDEDIR
add_library(dustcake_table dustcake_table.cpp)
add_library(dustcake::dustcake_table ALIAS dustcake_table)
target_compile_features(dustcake_table PUBLIC cxx_std_17)
set_target_properties(dustcake_table PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME dustcake_table)
target_include_directories(dustcake_table PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dustcake_table PUBLIC hdf5::hdf5)
target_link_libraries(dustcake_table PRIVATE $<BUILD_INTERFACE:dustcake_warnings>)
# The library is C++ and (by default) static: a consumer linked by a C or Fortran compiler needs the C++
# runtime, libm and the thread library it uses. They are part of the target's (exported) interface, so a
# C-only project gets them through find_package, and the pkg-config file names them too.
find_package(Threads REQUIRED)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND CMAKE_CXX_FLAGS MATCHES "-stdlib=libc\\+\\+")
  set(DUSTCAKE_CXX_RUNTIME c++)
elseif(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(DUSTCAKE_CXX_RUNTIME stdc++)
else()
  set(DUSTCAKE_CXX_RUNTIME "")
endif()
target_link_libraries(dustcake_table INTERFACE ${DUSTCAKE_CXX_RUNTIME} m Threads::Threads)
target_compile_definitions(dustcake_table PRIVATE DUSTCAKE_READER_VERSION="${PROJECT_VERSION}")

# Install tree + CMake package config: find_package(dustcake) in an SPH code gives dustcake::dustcake_table.
include(CMakePackageConfigHelpers)
install(TARGETS dustcake_table EXPORT dustcakeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES dustcake_table.h evaluator.hpp seal.hpp text.hpp hdf5_precheck.hpp dustcake_table.f90
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dustcake/reader)
install(EXPORT dustcakeTargets NAMESPACE dustcake:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustcake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dustcakeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dustcakeConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustcake)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dustcakeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dustcakeConfig.cmake ${PROJECT_BINARY_DIR}/dustcakeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustcake)

# pkg-config file (relocatable: the prefix is derived from the .pc file's own directory).
file(RELATIVE_PATH DUSTCAKE_PC_UP /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
find_package(PkgConfig QUIET)
set(DUSTCAKE_PC_REQUIRES "")
set(DUSTCAKE_PC_LIBS "")
if(PKG_CONFIG_FOUND)
  pkg_check_modules(DUSTCAKE_PC_HDF5 QUIET hdf5)
endif()
if(DUSTCAKE_PC_HDF5_FOUND)
  set(DUSTCAKE_PC_REQUIRES hdf5)
else()
  foreach(lib ${HDF5_C_LIBRARIES})
    string(APPEND DUSTCAKE_PC_LIBS " ${lib}")
  endforeach()
endif()
if(DUSTCAKE_CXX_RUNTIME)
  string(APPEND DUSTCAKE_PC_LIBS " -l${DUSTCAKE_CXX_RUNTIME}")
endif()
string(APPEND DUSTCAKE_PC_LIBS " -lm ${CMAKE_THREAD_LIBS_INIT}")
string(STRIP "${DUSTCAKE_PC_LIBS}" DUSTCAKE_PC_LIBS)
configure_file(${PROJECT_SOURCE_DIR}/cmake/dustcake_table.pc.in ${PROJECT_BINARY_DIR}/dustcake_table.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/dustcake_table.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
