#!/usr/bin/env bash
# Fuzzes the SPH table reader with libFuzzer (clang + Debian libclang-rt-14-dev) for a bounded time.
#   scripts/fuzz.sh [SECONDS=60] [extra libFuzzer flags]
# Builds tests/fuzz in build-fuzz/ (separate from the GCC build), seeds the corpus with a valid HDF5 and CSV
# table (written by the main build's dustcake_reader_seeds, built here if missing) and runs fuzz_reader.
# Crashes are written to build-fuzz/crash-*; a clean run exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN="${1:-60}"
shift || true
if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
fi
cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build build-fuzz
if [ ! -x build/tests/reader/dustcake_reader_seeds ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build --target dustcake_reader_seeds -j2
fi
mkdir -p build-fuzz/corpus
build/tests/reader/dustcake_reader_seeds build-fuzz/corpus
cd build-fuzz
ASAN_OPTIONS=detect_leaks=1 ./fuzz_reader -max_total_time="$SECONDS_TO_RUN" -rss_limit_mb=2048 -timeout=10 "$@" corpus
