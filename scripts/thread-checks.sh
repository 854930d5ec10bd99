#!/usr/bin/env bash
# The engine's tests (tests/nbody/*.cpp, with the work-sharing tests of test_threads.cpp) in a build variant of
# their own, without building the rest of the test suite:
#   scripts/thread-checks.sh noomp [-- DOCTEST_ARGS]   -DDUSTCAKE_WITH_OPENMP=OFF (build-noomp/): the library
#       without OpenMP (team_size() is 1, so the engine runs on the caller alone; share() with T > 1 still uses the
#       engine's own helper threads, which need no OpenMP), the CLI, the nbody tests, and a tiny table build
#   scripts/thread-checks.sh tsan [-- DOCTEST_ARGS]    ThreadSanitizer (build-tsan/: -O1 -g1 -fsanitize=thread) of the
#       libraries up to nbody and tests/nbody/test_threads.cpp (share() and the helper pool with 2 and 3 threads, the
#       engine's periodic compression on 1, 2 and 3 threads), run with halt_on_error
# The test binary is linked here from the objects CMake's dustcake_tests target compiles (ninja builds each object
# alone), so only the libraries the engine needs and the engine's test files are compiled.
# Timings (docs/ARCHITECTURE.md "Testing conventions"): cold, 2 cores shared with other jobs, see there.
set -euo pipefail
cd "$(dirname "$0")/.."
MODE="${1:-}"
shift || true
[ "${1:-}" = -- ] && shift
JOBS="$(nproc)"
LAUNCHER=()
if command -v ccache >/dev/null; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
case "$MODE" in
  noomp)
    B=build-noomp
    cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDUSTCAKE_WITH_OPENMP=OFF -DDUSTCAKE_BUILD_BENCH=OFF \
          "${LAUNCHER[@]}" >/dev/null
    LIBS=(dustcake_lammps dustcake_experiments dustcake_nbody dustcake_aggregate dustcake_contact dustcake_io dustcake_core)
    TESTS=(tests/nbody/*.cpp)
    ;;
  tsan)
    B=build-tsan
    cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Tsan -DCMAKE_CXX_FLAGS_TSAN="-O1 -g1 -fsanitize=thread" \
          -DCMAKE_C_FLAGS_TSAN="-O1 -g1 -fsanitize=thread" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
          -DDUSTCAKE_BUILD_BENCH=OFF "${LAUNCHER[@]}" >/dev/null
    LIBS=(dustcake_nbody dustcake_aggregate dustcake_contact dustcake_io dustcake_core)
    TESTS=(tests/nbody/test_threads.cpp)  # the work sharing, and the engine on 1, 2 and 3 threads
    ;;
  *)
    echo "usage: scripts/thread-checks.sh noomp|tsan [-- DOCTEST_ARGS]" >&2
    exit 2
    ;;
esac
OBJS=()
for f in "${TESTS[@]}" tests/support/doctest_main.cpp; do
  OBJS+=("tests/CMakeFiles/dustcake_tests.dir/${f#tests/}.o")
done
cmake --build "$B" -j "$JOBS" --target "${LIBS[@]}"
ninja -C "$B" -j "$JOBS" "${OBJS[@]}"
# The link: the objects, the engine's libraries (innermost last), and what they use.
LINK=()
for l in "${LIBS[@]}"; do LINK+=("$B/lib/lib$l.a"); done
FLAGS=(-pthread)
[ "$MODE" = tsan ] && FLAGS+=(-fsanitize=thread)
OMP=()
[ "$MODE" = noomp ] || OMP=(-fopenmp)
HDF5_LIB="$(pkg-config --libs hdf5 2>/dev/null || echo -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5)"
# shellcheck disable=SC2086
c++ "${FLAGS[@]}" "${OMP[@]}" -o "$B/nbody_tests" "${OBJS[@]/#/$B/}" -Wl,--start-group "${LINK[@]}" -Wl,--end-group -lgsl -lgslcblas -ltomlplusplus \
    $HDF5_LIB -lm
if [ "$MODE" = tsan ]; then
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
fi
"$B/nbody_tests" "$@"
if [ "$MODE" = noomp ]; then
  cmake --build "$B" -j "$JOBS" --target dustcake_cli
  W="$(mktemp -d)"
  trap 'rm -rf "$W"' EXIT
  "$B/bin/dustcake" table build --quality quick --seeds 2 --grains 60 --strain-rate 3e4/s --max-filling-factor 0.3 \
    --threads 2 --quiet --work-dir "$W/work" -o "$W/tiny.h5"
  "$B/bin/dustcake" table check "$W/tiny.h5"
fi
