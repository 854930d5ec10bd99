# A C-only project using the installed reader through find_package (tests/cli/scripts/table_install_consumer.cmake).
cmake_minimum_required(VERSION 3.24)
project(dustcake_minimal_consumer LANGUAGES C)
find_package(dustcake 0.1 REQUIRED)
add_executable(minimal minimal.c)
target_link_libraries(minimal PRIVATE dustcake::dustcake_table)
