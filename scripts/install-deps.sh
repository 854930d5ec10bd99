#!/usr/bin/env bash
# Installs the Debian 12 packages dustcake needs. Idempotent: packages already present are skipped,
# and apt is not touched at all when everything is installed. Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libgsl-dev libhdf5-dev hdf5-tools
  libcli11-dev doctest-dev libtomlplusplus-dev libomp-dev
  libconfig-dev gfortran
  lammps openmpi-bin
  libopenmpi-dev dpkg-dev
)
# libopenmpi-dev: mpi.h, for the DUSTCAKE LAMMPS package (scripts/build-lammps.sh); dpkg-dev: dpkg-source, which
# `apt-get source lammps` needs.
# Optional: clang + libFuzzer for scripts/fuzz.sh (the table reader's fuzz target). DUSTCAKE_FUZZ=1 adds them.
if [ "${DUSTCAKE_FUZZ:-0}" = "1" ]; then
  PACKAGES+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
