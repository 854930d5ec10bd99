# (helper script, run with cmake -P; tests/cli/*.cmake are include()d, scripts/ are not)
# Installs dustcake into a scratch prefix and checks the installed tree: the CLI, the shipped tables and
# materials, the reader with its CMake package config and pkg-config file. Then, against that tree only:
#  * the example consumer (tools/example_consumer, a C-only project) through find_package(dustcake);
#  * the minimal consumer (tests/reader/consumer: C, no libm or C++ of its own, so it links only if the
#    reader's target carries its dependencies) through find_package and through pkg-config + the C compiler;
#  * the Fortran example with the installed module source, where a Fortran compiler was found.
# Arguments: BUILD SOURCE WORK TABLE CC PKG_CONFIG
set(prefix ${WORK}/install)
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed")
endif()
file(GLOB _libdirs LIST_DIRECTORIES true ${prefix}/lib*)
foreach(f include/dustcake/reader/dustcake_table.h include/dustcake/reader/evaluator.hpp
          include/dustcake/reader/seal.hpp include/dustcake/reader/dustcake_table.f90
          bin/dustcake share/dustcake/tables/silica-pd08/table.h5 share/dustcake/tables/ice-wada/table.h5
          share/dustcake/tables/README.md share/dustcake/materials/silica-pd08.toml)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "missing ${prefix}/${f}")
  endif()
endforeach()
file(GLOB_RECURSE _config ${prefix}/*/dustcakeConfig.cmake)
file(GLOB_RECURSE _pc ${prefix}/*/dustcake_table.pc)
if(NOT _config OR NOT _pc)
  message(FATAL_ERROR "missing dustcakeConfig.cmake or dustcake_table.pc under ${prefix}")
endif()
get_filename_component(_pcdir ${_pc} DIRECTORY)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${what}: ${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

# The installed CLI works and reads the installed tables.
run("installed CLI" ${prefix}/bin/dustcake table check ${prefix}/share/dustcake/tables/silica-pd08/table.h5)
if(NOT run_out MATCHES "OK, readable by dustcake_table")
  message(FATAL_ERROR "installed CLI did not check the installed table")
endif()

# find_package consumers (C-only projects).
foreach(project example:${SOURCE}/tools/example_consumer minimal:${SOURCE}/tests/reader/consumer)
  string(REPLACE ":" ";" pair ${project})
  list(GET pair 0 name)
  list(GET pair 1 dir)
  run("configure ${name}" ${CMAKE_COMMAND} -S ${dir} -B ${WORK}/build-${name} -G Ninja
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=${CC})
  run("build ${name}" ${CMAKE_COMMAND} --build ${WORK}/build-${name})
endforeach()
run("example consumer (find_package)" ${WORK}/build-example/dustcake_example_consumer ${TABLE})
if(NOT run_out MATCHES "ok")
  message(FATAL_ERROR "example consumer failed")
endif()
run("minimal consumer (find_package)" ${WORK}/build-minimal/minimal ${TABLE})
if(NOT run_out MATCHES "checksum 1, .* ok")
  message(FATAL_ERROR "minimal consumer (find_package) failed")
endif()

# pkg-config consumer: the way a Makefile-based SPH code builds.
set(ENV{PKG_CONFIG_PATH} ${_pcdir})
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs dustcake_table RESULT_VARIABLE rc OUTPUT_VARIABLE flags
                ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config dustcake_table failed: ${err}")
endif()
message("pkg-config --cflags --libs dustcake_table: ${flags}")
separate_arguments(flags UNIX_COMMAND "${flags}")
run("compile minimal (pkg-config)" ${CC} -o ${WORK}/minimal_pc ${SOURCE}/tests/reader/consumer/minimal.c ${flags})
run("minimal consumer (pkg-config)" ${WORK}/minimal_pc ${TABLE})
if(NOT run_out MATCHES "checksum 1, .* ok")
  message(FATAL_ERROR "minimal consumer (pkg-config) failed")
endif()

if(EXISTS ${WORK}/build-example/dustcake_fortran_example)
  run("Fortran consumer (installed dustcake_table.f90)" ${WORK}/build-example/dustcake_fortran_example ${TABLE})
  if(NOT run_out MATCHES "ok")
    message(FATAL_ERROR "Fortran consumer failed")
  endif()
endif()
file(REMOVE_RECURSE ${WORK})
