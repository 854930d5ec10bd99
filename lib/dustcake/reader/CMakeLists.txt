# dustcake_table: the SPH-facing table reader. C ABI (dustcake_table.h) + header-only C++ evaluator
# (evaluator.hpp). Depends on HDF5 only -- never on Eigen, GSL or the rest of dustcake -- so SPH codes
# can link it (find_package(dustcake) -> dustcake::dustcake_table) or vendor the two headers and one source.
add_library(dustcake_table dustcake_table.cpp)
add_library(dustcake::dustcake_table ALIAS dustcake_table)
target_compile_features(dustcake_table PUBLIC cxx_std_17)
set_target_properties(dustcake_table PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME dustcake_table)
target_include_directories(dustcake_table PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dustcake_table PUBLIC hdf5::hdf5)
target_link_libraries(dustcake_table PRIVATE $<BUILD_INTERFACE:dustcake_warnings>)
target_compile_definitions(dustcake_table PRIVATE DUSTCAKE_READER_VERSION="${PROJECT_VERSION}")

# Install tree + CMake package config: find_package(dustcake) in an SPH code gives dustcake::dustcake_table.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dustcake_table EXPORT dustcakeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES dustcake_table.h evaluator.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dustcake/reader)
install(EXPORT dustcakeTargets NAMESPACE dustcake:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustcake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dustcakeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dustcakeConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustcake)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dustcakeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dustcakeConfig.cmake ${PROJECT_BINARY_DIR}/dustcakeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustcake)
