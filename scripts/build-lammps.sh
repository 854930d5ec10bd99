#!/usr/bin/env bash
# Builds build/lammps/lmp: LAMMPS 29 Sep 2021 - Update 2 with the DUSTCAKE package (lammps/DUSTCAKE/),
# MPI-enabled. docs/lammps.md ("The DUSTCAKE package") says which mode is the default and why.
#
#   scripts/build-lammps.sh [--mode debian|full] [--jobs N] [--install DIR]
#
#   debian (default)  the package compiled against the source tree of Debian's `lammps` source package and
#                     registered at start-up into Debian's shared liblammps.so.0 (lammps/launcher/): the
#                     same LAMMPS binary code as the Debian `lmp`, about 30 s of compiling.
#   full              the whole of LAMMPS from the same source with CMake, packages GRANULAR + DUSTCAKE, MPI,
#                     nothing else: the procedure for a cluster's own LAMMPS (about 25 min on 2 cores).
#
# Steps: (1) the dustcake library (build/, target dustcake; DUSTCAKE_BUILD_DIR overrides); (2) the LAMMPS
# source: `apt-get source lammps` into build/lammps-src (DUSTCAKE_LAMMPS_SRC overrides; a deb-src entry for
# bookworm is added to /etc/apt/sources.list.d/ when apt has none), checked to be the version of the
# installed liblammps0 (20220106.git7586adbb6a+ds1-2 = 29 Sep 2021 - Update 2); (3) configure and build;
# (4) DIR/lmp and DIR/BUILD-INFO (mode, versions, build seconds, whether ccache served the compiles; DIR =
# build/lammps, where the tests look for it; scripts/lammps-full-check.sh installs the full build elsewhere).
# `dustcake_bench --lammps` reports BUILD-INFO's seconds as the binary's build time (docs/performance.md). Heavy steps run under
# `nice -n 10`. The LAMMPS source (GPL) stays in build/, which git ignores.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
MODE=debian
JOBS="$(nproc)"
INSTALL="$ROOT/build/lammps"
while [ $# -gt 0 ]; do
  case "$1" in
    --mode) MODE="$2"; shift 2 ;;
    --jobs) JOBS="$2"; shift 2 ;;
    --install) INSTALL="$(mkdir -p "$2" && cd "$2" && pwd)"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "build-lammps: unknown option '$1' (allowed: --mode debian|full, --jobs N, --install DIR)" >&2; exit 2 ;;
  esac
done
case "$MODE" in debian|full) ;; *) echo "build-lammps: --mode '$MODE' (allowed: debian, full)" >&2; exit 2 ;; esac

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
WANT_VERSION="20220106.git7586adbb6a+ds1-2"
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
T0=$SECONDS

# (1) the dustcake library
DC_BUILD="${DUSTCAKE_BUILD_DIR:-$ROOT/build}"
if [ ! -f "$DC_BUILD/build.ninja" ] && [ ! -f "$DC_BUILD/Makefile" ]; then
  nice -n 10 cmake -S "$ROOT" -B "$DC_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}"
fi
nice -n 10 cmake --build "$DC_BUILD" --target dustcake -j "$JOBS"
T1=$SECONDS

# (2) the LAMMPS source
installed="$(dpkg-query -W -f '${source:Version}' liblammps0 2>/dev/null || true)"
if [ "$installed" != "$WANT_VERSION" ]; then
  echo "build-lammps: liblammps0 is '${installed:-not installed}', expected source version $WANT_VERSION" \
       "(LAMMPS 29 Sep 2021 - Update 2); scripts/install-deps.sh installs it" >&2
  exit 1
fi
SRC_CACHE="${DUSTCAKE_LAMMPS_SRC:-$ROOT/build/lammps-src}"
TREE="$SRC_CACHE/lammps-20220106.git7586adbb6a+ds1"
if [ ! -f "$TREE/src/version.h" ]; then
  if ! apt-cache showsrc lammps 2>/dev/null | grep -q "^Version: $WANT_VERSION\$"; then
    echo "build-lammps: adding a deb-src entry for bookworm (/etc/apt/sources.list.d/dustcake-deb-src.sources)"
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
      | $SUDO tee /etc/apt/sources.list.d/dustcake-deb-src.sources >/dev/null
    $SUDO apt-get update -qq
  fi
  src_version="$(apt-cache showsrc lammps | sed -n 's/^Version: //p' | head -1)"
  if [ "$src_version" != "$WANT_VERSION" ]; then
    echo "build-lammps: apt offers lammps source $src_version, not $WANT_VERSION (the installed liblammps0)" >&2
    exit 1
  fi
  command -v dpkg-source >/dev/null 2>&1 || $SUDO apt-get install -y -qq --no-install-recommends dpkg-dev
  mkdir -p "$SRC_CACHE"
  (cd "$SRC_CACHE" && apt-get source -qq "lammps=$WANT_VERSION")
fi
grep -q '"29 Sep 2021"' "$TREE/src/version.h" && grep -q '"Update 2"' "$TREE/src/version.h" || {
  echo "build-lammps: $TREE/src/version.h is not LAMMPS 29 Sep 2021 - Update 2" >&2; exit 1; }
T2=$SECONDS

# (3) build
mkdir -p "$INSTALL"
if [ "$MODE" = debian ]; then
  B="$ROOT/build/lammps-debian"
  nice -n 10 cmake -S "$ROOT/lammps" -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" \
    -DLAMMPS_SOURCE_DIR="$TREE/src" -DDUSTCAKE_SOURCE_DIR="$ROOT" -DDUSTCAKE_BUILD_DIR="$DC_BUILD"
  nice -n 10 cmake --build "$B" -j "$JOBS"
else
  # The package procedure of LAMMPS's CMake build (docs/lammps.md): the package folder into src/, its module
  # into cmake/Modules/Packages/, its name into STANDARD_PACKAGES and into the list of packages with a module.
  rm -rf "$TREE/src/DUSTCAKE"
  cp -r "$ROOT/lammps/DUSTCAKE" "$TREE/src/DUSTCAKE"
  cp "$ROOT/lammps/DUSTCAKE/DUSTCAKE.cmake" "$TREE/cmake/Modules/Packages/DUSTCAKE.cmake"
  CM="$TREE/cmake/CMakeLists.txt"
  grep -q '^  DUSTCAKE$' "$CM" || sed -i 's/^  DRUDE$/  DRUDE\n  DUSTCAKE/' "$CM"
  grep -q 'foreach(PKG_WITH_INCL DUSTCAKE ' "$CM" || sed -i 's/^foreach(PKG_WITH_INCL KSPACE /foreach(PKG_WITH_INCL DUSTCAKE KSPACE /' "$CM"
  grep -q '^  DUSTCAKE$' "$CM" && grep -q 'foreach(PKG_WITH_INCL DUSTCAKE ' "$CM" || {
    echo "build-lammps: could not register DUSTCAKE in $CM" >&2; exit 1; }
  B="$ROOT/build/lammps-full"
  nice -n 10 cmake -S "$TREE/cmake" -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" \
    -DBUILD_MPI=ON -DBUILD_OMP=OFF -DPKG_GRANULAR=ON -DPKG_DUSTCAKE=ON \
    -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_FFMPEG=OFF -DWITH_GZIP=ON \
    -DDUSTCAKE_SOURCE_DIR="$ROOT" -DDUSTCAKE_BUILD_DIR="$DC_BUILD"
  nice -n 10 cmake --build "$B" -j "$JOBS"
fi
T3=$SECONDS

# (4) install (temporary + rename: a test never sees a half-copied binary)
cp -f "$B/lmp" "$INSTALL/lmp.tmp"
mv -f "$INSTALL/lmp.tmp" "$INSTALL/lmp"
{
  echo "mode $MODE"
  echo "lammps_source $WANT_VERSION (LAMMPS 29 Sep 2021 - Update 2)"
  echo "lammps_tree $TREE"
  echo "dustcake_commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "seconds_dustcake_library $((T1 - T0))"
  echo "seconds_lammps_source $((T2 - T1))"
  echo "seconds_build $((T3 - T2))"
  echo "seconds_total $((T3 - T0))"
  echo "jobs $JOBS"
  echo "ccache $([ ${#LAUNCHER[@]} -gt 0 ] && echo yes || echo no)"
  echo "built_utc $(date -u +%Y-%m-%dT%H:%M:%SZ)"
} > "$INSTALL/BUILD-INFO.tmp"
mv -f "$INSTALL/BUILD-INFO.tmp" "$INSTALL/BUILD-INFO"
echo "build-lammps: $INSTALL/lmp ($MODE) in $((T3 - T0)) s (LAMMPS build $((T3 - T2)) s)"
