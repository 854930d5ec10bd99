#!/usr/bin/env bash
# LAMMPS scaling measurement for docs/scaling.md (a benchmark, never part of the test run).
# Exports a simple-cubic block of PD08 silica grains (r = 0.6 um, bonded at 2r - delta0) as a `wave` deck,
# fixes the run length to STEPS timesteps, and runs it with the Debian lmp on 1 and 2 MPI ranks, printing
# LAMMPS's loop time, time per grain-step and memory: LAMMPS's own per-rank allocation estimate and the peak
# RSS of the largest single process (GNU time's %M of lmp, or of mpirun's largest descendant).
#
# Usage: bench/lammps_scaling.sh [BUILD_DIR] [STEPS]      (default build, 2000)
# Sizes: 10x10x10 = 1000 and 22x22x21 = 10164 grains (override with SIZES="10x10x10 22x22x21").
set -euo pipefail
BUILD=${1:-build}
STEPS=${2:-2000}
SIZES=${SIZES:-"10x10x10 22x22x21"}
RANKS=${RANKS:-"1 2"}
DC="$BUILD/bin/dustcake"
WORK=$(mktemp -d /tmp/dustcake-lammps-scaling.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
export OMP_NUM_THREADS=1
MPIFLAGS="--oversubscribe"
if [ "$(id -u)" = 0 ]; then
  MPIFLAGS="$MPIFLAGS --allow-run-as-root"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
printf "%-10s %7s %5s %7s %10s %14s %12s %12s\n" block grains ranks steps loop_s us_per_grain_step lmp_MB_rank rss_MB_max_proc
for size in $SIZES; do
  dir="$WORK/$size"
  "$DC" lammps export --block "$size" --experiment wave -o "$dir" >/dev/null 2>&1
  sed -i "s/^run .*/run $STEPS/" "$dir/in.dustcake"
  n=$(awk '/ atoms$/{print $1; exit}' "$dir/grains.data")
  for np in $RANKS; do
    if [ "$np" = 1 ]; then cmd=(lmp -nocite -in in.dustcake -log log.lammps); else cmd=(mpirun $MPIFLAGS -np "$np" lmp -nocite -in in.dustcake -log log.lammps); fi
    ( cd "$dir" && /usr/bin/time -f "%M" -o time.txt "${cmd[@]}" > screen.txt 2>&1 )
    loop=$(awk '/^Loop time of/{print $4}' "$dir/screen.txt")
    mem=$(awk '/Per MPI rank memory allocation/{print $(NF-1)}' "$dir/screen.txt" | tail -1)
    rss=$(awk '{printf "%.1f", $1/1024}' "$dir/time.txt")
    us=$(awk -v t="$loop" -v n="$n" -v s="$STEPS" -v p="$np" 'BEGIN{printf "%.3f", t*1e6/(n*s)}')
    printf "%-10s %7s %5s %7s %10.3f %14s %12s %12s\n" "$size" "$n" "$np" "$STEPS" "$loop" "$us" "$mem" "$rss"
  done
done
echo "(machine: $(nproc --all) cores, load $(cut -d' ' -f1-3 /proc/loadavg); lmp: $(lmp -h | grep -m1 "Large-scale" | sed "s/.*Simulator - //"))"
