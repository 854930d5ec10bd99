#!/usr/bin/env bash
# Convergence of the silica-pd08 table's measured quantities in rate, size and probe amplitude at the current
# campaign (docs/validation.md "Convergence of the table's quantities"). Every variation is a `dustcake table
# build` of the standard protocol (RBD cakes, to phi 0.62 or 1e8 Pa, campaign revision of the binary) into its own
# work directory; only one thing changes against the reference:
#   ref    2 seeds x 100 grains, the campaign's strain rate (3.5e3 /s)
#   rate   the same cakes at half the strain rate (--strain-rate 1750/s: the compression and every fork at half rate)
#   probe  the same cakes with the moduli probes' amplitude and the pulse force halved (--probe-scale 0.5: the
#          moduli probes keep their duration, so their rate is halved with the amplitude); to phi 0.42 only (the last
#          probe is at 0.4; the forks do not change the compression, bitwise)
#   n400   5 seeds x 400 grains (N -> 4N): the shipped table's own build; its runs are reused when the work
#          directory holds them (copy build/table-work/silica-pd08-standard-rbd/ of scripts/build-tables.sh there),
#          else computed (about 2200 s CPU)
# Then scripts/convergence-figures.py writes the ratio tables (variation / reference per phi and quantity, with
# the seed scatter) and docs/figures/convergence_*.svg.
# Usage: bash scripts/convergence-study.sh [--dustcake BIN] [--work DIR] [--figures-only] [VARIATION ...]
#        (default: all four, then the figures)
# Cost (CPU, user + sys, logged to DIR/<variation>.time): ref ~250 s, rate ~2x that, probe ~ref, n400 ~2200 s.
# Runs one build at a time under nice -n 10, each with --threads 2.
set -euo pipefail
cd "$(dirname "$0")/.."
DC=build/bin/dustcake
W=build/convergence
FIG=0
VARS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dustcake) DC="$2"; shift 2 ;;
    --work) W="$2"; shift 2 ;;
    --figures-only) FIG=1; shift ;;
    ref|rate|probe|n400) VARS+=("$1"); shift ;;
    *) echo "convergence-study.sh: unknown argument '$1' (expected --dustcake BIN, --work DIR, --figures-only, ref|rate|probe|n400)" >&2; exit 2 ;;
  esac
done
[ ${#VARS[@]} -eq 0 ] && [ $FIG -eq 0 ] && VARS=(ref rate probe n400)
mkdir -p "$W"
DC="$(realpath "$DC")"
export OMP_NUM_THREADS=1

run() { # name, then the build's own options
  local name="$1"; shift
  echo "convergence-study: $name: $DC table build $* (start $(date -u +%H:%M:%S), load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  nice -n 10 /usr/bin/time -f "%U %S %e" -o "$W/$name.time" \
    "$DC" table build --material silica-pd08 --quality standard --initial rbd --threads 2 --quiet --json \
      --work-dir "$W/$name.work" -o "$W/$name.h5" --csv "$W/$name.csv" "$@" > "$W/$name.json"
  echo "convergence-study: $name done: user sys wall = $(cat "$W/$name.time") s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
}

for v in "${VARS[@]}"; do
  case "$v" in
    ref) run ref --seeds 2 --grains 100 ;;
    rate) run rate --seeds 2 --grains 100 --strain-rate 1750/s ;;
    probe) run probe --seeds 2 --grains 100 --probe-scale 0.5 --max-filling-factor 0.42 ;;  # the probes end at 0.4
    n400) run n400 --seeds 5 --grains 400 ;;
  esac
done

python3 scripts/convergence-figures.py --work "$W" --figures docs/figures
