#!/usr/bin/env bash
# pair_style dustcake (the DUSTCAKE package) against the stock pair_style granular mapping on the same deck,
# with the same LAMMPS binary (build/lammps/lmp, which has both): throughput per rank, 1 -> 2 rank scaling,
# memory per grain. A benchmark for docs/lammps.md, never part of the test run; the machine is shared, so
# compare the ratios measured within one run of this script.
#
# The deck: `dustcake lammps export --block NXxNYxNZ --experiment wave` (a simple-cubic block of PD08 silica,
# r = 0.6 um, bonded at 2r - delta0, its bottom layer pushed; newton off, comm_style tiled, balance rcb),
# its dump removed, run for STEPS steps. For pair dustcake only the pair_style/pair_coeff lines change:
# `pair_style dustcake damping pd08` (the PD08 model with weak damping, the stock deck's `damping velocity`),
# `pair_coeff * * silica-pd08`.
#
# Memory: LAMMPS's per-rank estimate (dominated by its preallocated neighbour and history pages) and the peak
# RSS of the largest process (GNU time's %M); bytes per grain from the RSS difference between two sizes:
#   SIZES="22x22x21 40x40x40" RANKS=1 bench/lammps_package.sh build 20
#
# Usage: bench/lammps_package.sh [BUILD_DIR] [STEPS]      (default build, 2000)
#        SIZES="10x10x10 22x22x21" RANKS="1 2" LMP=build/lammps/lmp
set -euo pipefail
BUILD=${1:-build}
STEPS=${2:-2000}
SIZES=${SIZES:-"10x10x10 22x22x21"}
RANKS=${RANKS:-"1 2"}
LMP=$(readlink -f "${LMP:-$BUILD/lammps/lmp}")
DC="$BUILD/bin/dustcake"
[ -x "$LMP" ] || { echo "lammps_package: $LMP not found (scripts/build-lammps.sh)" >&2; exit 1; }
WORK=$(mktemp -d /tmp/dustcake-lammps-package.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
export OMP_NUM_THREADS=1
MPIFLAGS="--oversubscribe"
if [ "$(id -u)" = 0 ]; then
  MPIFLAGS="$MPIFLAGS --allow-run-as-root"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
printf "%-10s %7s %-9s %5s %7s %9s %12s %11s %12s %11s\n" block grains pair ranks steps loop_s us_grain_step \
  rank_speedup lmp_MB_rank rss_MB_max
for size in $SIZES; do
  base="$WORK/$size"
  "$DC" lammps export --block "$size" --experiment wave -o "$base" >/dev/null 2>&1
  sed -i -e "s/^run .*/run $STEPS/" -e '/^dump/d' "$base/in.dustcake"
  n=$(awk '/ atoms$/{print $1; exit}' "$base/grains.data")
  cp -r "$base" "$base-dustcake"
  sed -i -e '/^pair_coeff /d' -e 's/^pair_style granular$/pair_style dustcake damping pd08\npair_coeff * * silica-pd08/' \
    "$base-dustcake/in.dustcake"
  for pair in granular dustcake; do
    dir="$base"; [ "$pair" = dustcake ] && dir="$base-dustcake"
    t1=""
    for np in $RANKS; do
      if [ "$np" = 1 ]; then cmd=("$LMP" -nocite -in in.dustcake -log log.lammps)
      else cmd=(mpirun $MPIFLAGS -np "$np" "$LMP" -nocite -in in.dustcake -log log.lammps); fi
      ( cd "$dir" && nice -n 10 /usr/bin/time -f "%M" -o time.txt "${cmd[@]}" > screen.txt 2>&1 ) ||
        { tail -5 "$dir/screen.txt"; exit 1; }
      loop=$(awk '/^Loop time of/{print $4}' "$dir/screen.txt")
      mem=$(awk '/Per MPI rank memory allocation/{print $(NF-1)}' "$dir/screen.txt" | tail -1)
      us=$(awk -v t="$loop" -v n="$n" -v s="$STEPS" 'BEGIN{printf "%.3f", t*1e6/(n*s)}')
      [ -z "$t1" ] && t1="$loop"
      sp=$(awk -v a="$t1" -v b="$loop" 'BEGIN{printf "%.2f", a/b}')
      rss=$(awk '{printf "%.1f", $1/1024}' "$dir/time.txt")
      printf "%-10s %7s %-9s %5s %7s %9.3f %12s %11s %12s %11s\n" "$size" "$n" "$pair" "$np" "$STEPS" "$loop" "$us" \
        "$sp" "$mem" "$rss"
    done
  done
done
echo "(machine: $(nproc --all) cores, load $(cut -d' ' -f1-3 /proc/loadavg); lmp: $LMP, $(head -1 "$(dirname "$LMP")/BUILD-INFO" 2>/dev/null))"
