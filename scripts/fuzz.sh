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
# HDF5 1.10.8 itself tries huge allocations (e.g. 30 GB in H5C_protect) and leaks on corrupt metadata: let
# malloc return NULL there (HDF5 then reports an error, as it would without ASan) and suppress leaks inside
# libhdf5 (tests/fuzz/lsan.supp). Leaks and faults in dustcake code are still fatal.
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
LSAN_OPTIONS=suppressions="$PWD/../tests/fuzz/lsan.supp" \
  ./fuzz_reader -max_total_time="$SECONDS_TO_RUN" -rss_limit_mb=4096 -malloc_limit_mb=65536 -timeout=10 "$@" corpus
