#!/usr/bin/env bash
# Configures and builds dustcake in ./build (Release with assertions kept by the tests' own checks).
# BUILD_TARGET=dustcake_cli builds only the command-line tool and the libraries it links (the main job);
# default: everything (tests, benchmarks, the reader's consumers).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_TYPE="${BUILD_TYPE:-Release}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" "$@"
if [ -n "${BUILD_TARGET:-}" ]; then
  cmake --build build -j "$(nproc)" --target "$BUILD_TARGET"
else
  cmake --build build -j "$(nproc)"
fi
