#!/usr/bin/env bash
# Configures and builds dustcake in ./build (Release with assertions kept by the tests' own checks).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_TYPE="${BUILD_TYPE:-Release}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" "$@"
cmake --build build -j "$(nproc)"
