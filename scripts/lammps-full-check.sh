#!/usr/bin/env bash
# The DUSTCAKE package built the way a cluster builds it (the whole of LAMMPS 29 Sep 2021 with CMake,
# GRANULAR + DUSTCAKE, MPI; scripts/build-lammps.sh --mode full, ~10-20 min on 2 cores), then the package's
# tests (tests/lammps_pkg/, "pair dustcake*") against that binary. CTest: `ctest -L lammps-full`.
#   scripts/lammps-full-check.sh [DUSTCAKE_TESTS_BINARY]      (default build/tests/dustcake_tests)
set -euo pipefail
cd "$(dirname "$0")/.."
TESTS="${1:-build/tests/dustcake_tests}"
bash scripts/build-lammps.sh --mode full --install build/lammps-full-bin
DUSTCAKE_PKG_LMP="$PWD/build/lammps-full-bin/lmp" "$TESTS" -tc="pair dustcake*"
