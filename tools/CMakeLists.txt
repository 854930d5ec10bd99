find_package(CLI11 REQUIRED)
file(GLOB DUSTCAKE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dustcake/*.cpp)
add_executable(dustcake_cli ${DUSTCAKE_CLI_SOURCES})
set_target_properties(dustcake_cli PROPERTIES OUTPUT_NAME dustcake RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(dustcake_cli PRIVATE dustcake::dustcake CLI11::CLI11 dustcake_warnings)
# Example consumer of the SPH table reader (C, links dustcake::dustcake_table only).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/example_consumer/CMakeLists.txt)
  add_subdirectory(example_consumer)
endif()
