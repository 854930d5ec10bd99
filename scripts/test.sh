#!/usr/bin/env bash
# Installs dependencies, builds, and runs the default test suite (everything except the 'validation' label).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
# LAMMPS with the DUSTCAKE package (build/lammps/lmp; Debian's liblammps + the package, ~1-2 min cold): the
# package's tests in the default suite run against it. The full CMake build of LAMMPS is `ctest -L lammps-full`.
bash scripts/build-lammps.sh
# Default suite: everything but the long validation runs (`ctest --test-dir build -L validation` runs those).
ctest --test-dir build --output-on-failure -j "$(nproc)" -LE validation "$@"
