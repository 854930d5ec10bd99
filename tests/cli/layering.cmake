# The layering of lib/ (docs/ARCHITECTURE.md "Layers"): each module compiles against the include roots of itself
# and its dependencies only, so an include against the arrows fails to build. Checked directly: a file with
# nbody's include roots can include nbody's headers (the control) but not lammps's; and the include graph of
# the code has no edge the build does not declare (scripts/include-graph.py --check).
set(_lay_dir ${CMAKE_CURRENT_BINARY_DIR}/layering)
file(MAKE_DIRECTORY ${_lay_dir})
set(_lay_flags -std=c++20 -fsyntax-only -I${CMAKE_BINARY_DIR}/generated)
foreach(m nbody aggregate contact io core)
  list(APPEND _lay_flags -I${CMAKE_BINARY_DIR}/module-include/${m})
endforeach()
get_target_property(_lay_eigen Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(d ${_lay_eigen})
  list(APPEND _lay_flags -I${d})
endforeach()
file(WRITE ${_lay_dir}/within.cpp "#include \"dustcake/nbody/system.hpp\"\n")
file(WRITE ${_lay_dir}/upward.cpp "#include \"dustcake/nbody/system.hpp\"\n#include \"dustcake/lammps/deck.hpp\"\n")
add_test(NAME build.layering.within COMMAND ${CMAKE_CXX_COMPILER} ${_lay_flags} ${_lay_dir}/within.cpp)
add_test(NAME build.layering.upward_include_fails COMMAND ${CMAKE_CXX_COMPILER} ${_lay_flags} ${_lay_dir}/upward.cpp)
set_tests_properties(build.layering.within PROPERTIES LABELS unit)
set_tests_properties(build.layering.upward_include_fails PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "dustcake/lammps/deck.hpp: No such file")
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME build.layering.include_graph COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/include-graph.py --check)
  set_tests_properties(build.layering.include_graph PROPERTIES LABELS unit)
endif()
