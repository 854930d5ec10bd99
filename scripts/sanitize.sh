#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of everything (build-sanitize/: -O1 -g1, assertions on,
# e.g. Eigen's bounds checks) and a run of its tests:
#   scripts/sanitize.sh            the whole default suite (ctest -LE validation)
#   scripts/sanitize.sh --ci       the part CI runs (scripts/test.sh): the unit tests of tests/core, io, tables,
#                                  support and the aggregate file tests, the reader's tests and the fuzz replay
#                                  (docs/ARCHITECTURE.md "Testing conventions" gives the timings)
#   scripts/sanitize.sh [--ci] -- EXTRA_CTEST_ARGS
# Any sanitizer report fails the test that triggered it (halt_on_error, -fno-sanitize-recover=undefined).
# Runtime options: HDF5 1.10.8 tries huge allocations on corrupt metadata and handles a NULL return, so
# allocator_may_return_null=1; its leaks on the error paths of corrupt files are suppressed
# (tests/fuzz/lsan.supp); leaks and faults in dustcake's own code stay fatal.
set -euo pipefail
cd "$(dirname "$0")/.."
SUBSET=all
if [ "${1:-}" = --ci ]; then
  SUBSET=ci
  shift
fi
[ "${1:-}" = -- ] && shift
JOBS="$(nproc)"
LAUNCHER=()
if command -v ccache >/dev/null; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# -O1 -g1: compiling with both sanitizers costs ~2x the Release build's CPU time at -O1 (4.5x at -O2 -g).
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -g1" \
      -DCMAKE_C_FLAGS_SANITIZE="-O1 -g1" -DDUSTCAKE_SANITIZE=ON -DDUSTCAKE_BUILD_BENCH=OFF "${LAUNCHER[@]}" >/dev/null
if [ "$SUBSET" = ci ]; then
  cmake --build build-sanitize -j "$JOBS" --target dustcake_tests dustcake_reader_tests dustcake_fuzz_replay \
        dustcake_reader_seeds
else
  cmake --build build-sanitize -j "$JOBS"
fi
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1:halt_on_error=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
if [ "$SUBSET" = ci ]; then
  # By source file (doctest -sf), in one process each; then the reader's CTest entries (fuzz replay, Fortran check).
  build-sanitize/tests/dustcake_tests \
    -sf='*tests/core/*,*tests/io/*,*tests/tables/*,*tests/support/*,*tests/aggregate/test_io*,*tests/aggregate/test_view*'
  build-sanitize/tests/reader/dustcake_reader_tests
  ctest --test-dir build-sanitize --output-on-failure -j "$JOBS" -R '^reader\.' "$@"
else
  ctest --test-dir build-sanitize --output-on-failure -j "$JOBS" -LE validation "$@"
fi
