# Benchmarks are never part of the test run. `cmake --build build --target bench` builds and runs them.
file(GLOB DUSTCAKE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(DUSTCAKE_BENCH_SOURCES)
  add_executable(dustcake_bench ${DUSTCAKE_BENCH_SOURCES})
  set_target_properties(dustcake_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(dustcake_bench PRIVATE dustcake::dustcake dustcake_warnings)
  target_compile_definitions(dustcake_bench PRIVATE DUSTCAKE_BENCH_BUILD="${DUSTCAKE_BUILD_FLAVOUR}")
  add_custom_target(bench COMMAND $<TARGET_FILE:dustcake_bench> DEPENDS dustcake_bench USES_TERMINAL
                    COMMENT "Running dustcake benchmarks")
endif()

# pair_style dustcake (the DUSTCAKE package) against stock pair_style granular on the same deck: per case,
# throughput on 1 and 2 ranks and per rank, 1 -> 2 rank scaling, memory per grain, in one run of dustcake_bench
# --lammps (needs build/lammps/lmp of scripts/build-lammps.sh; the default model only: the engine's own rows of
# the plain table come with it). `cmake --build build --target bench_lammps`. bench/lammps_package.sh is the
# older shell form on `dustcake lammps export` decks (memory per grain from two sizes), kept for that.
if(DUSTCAKE_BENCH_SOURCES)
  add_custom_target(bench_lammps COMMAND $<TARGET_FILE:dustcake_bench> --lammps --models default --no-vcrit
                    DEPENDS dustcake_bench USES_TERMINAL WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    COMMENT "pair dustcake vs pair granular (dustcake_bench --lammps)")
endif()
