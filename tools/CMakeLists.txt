find_package(CLI11 REQUIRED)
file(GLOB DUSTCAKE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dustcake/*.cpp)
add_executable(dustcake_cli ${DUSTCAKE_CLI_SOURCES})
set_target_properties(dustcake_cli PROPERTIES OUTPUT_NAME dustcake RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(dustcake_cli PRIVATE dustcake::dustcake CLI11::CLI11 dustcake_warnings)
# `table check` also opens the file with the SPH reader, so a checked file is one SPH codes can load.
target_link_libraries(dustcake_cli PRIVATE dustcake::dustcake_table)
# Example consumer of the SPH table reader (C, links dustcake::dustcake_table only).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/example_consumer/CMakeLists.txt)
  add_subdirectory(example_consumer)
endif()

# `cmake --install`: the CLI, the shipped tables (with their recipes, snippets and plots) and the material
# files, beside the reader (lib/dustcake/reader/CMakeLists.txt).
include(GNUInstallDirs)
install(TARGETS dustcake_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tables/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dustcake/tables
        PATTERN materials EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tables/materials/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dustcake/materials)
