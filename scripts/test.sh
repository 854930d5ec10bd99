#!/usr/bin/env bash
# Installs dependencies, builds, and runs the default test suite (everything except the 'validation' label).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" -LE validation "$@"
