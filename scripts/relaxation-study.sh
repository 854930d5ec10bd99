#!/usr/bin/env bash
# Stress relaxation of compressed silica-pd08 cakes (docs/validation.md "Stress relaxation: why the relaxed moduli are
# softer than the pulse"): a 250-grain periodic RBD cake compressed at the campaign's rate (the snapshots of the pulse
# validation: 0.045 m/s on an 11.47 um edge, ~3.9e3 /s) and caught at phi 0.2, 0.3, 0.4; on each snapshot
#   step    `tensile --mode relaxation`: steps of 2e-5, 1e-4 and 5e-4 (bulk and shear, +/- pairs, one held control),
#           1 ns rise, held 10 us: K(t), G(t), the dissipation per channel and the contacts that slipped;
#   osc     oscillatory strain of 1e-4 at periods 10 ns .. 3 us (3 periods each, the last 2 analysed): storage and
#           loss moduli against the period;
#   nodamp  the 1e-4 step held 3 us with --damping none (does the modulus relax without the damping?);
#   noroll  the same with --rolling none (what carries the relaxed modulus?);
#   table   campaign revision 7's table probe on the same snapshot (`tensile --mode moduli`, 5e-4 at 175 /s: 2.9 us, and its halved set)
#           and the long small probe (2e-4 at 17.5 /s: 11.4 us);
#   ramp    that probe as a relaxation run (revision 8's table probe: 1e-4 held 1 us) (`--rise-time 2.86us`: the same strain rate, 175 /s at 5e-4) at
#           5e-4, 2.5e-4 (its halved set), 1e-4 and 5e-5, held 1 us: how many contacts slip in a slow probe;
#   pulse   the pulse speed of the same snapshot (`wave --control --force 5e-8N`, the table's pulse);
#   small   the proposed probe: steps of 2e-5 and its half 1e-5 (the halving check), 1 ns rise, held 3 us (the moduli
#           the mean over 1-3 us).
# Then scripts/relaxation-figures.py writes docs/figures/relaxation_*.svg and the summary CSV.
# Usage: bash scripts/relaxation-study.sh [--dustcake BIN] [--work DIR] [--seed N] [--figures-only] [PART ...]
#        (PART: step osc nodamp noroll table ramp pulse small; default all)
# Cost: ~10 min wall per phi on the shared machine at load 9-10 (the step set 63 s CPU), about 30 min for everything;
# one run at a time under nice -n 10.
set -euo pipefail
cd "$(dirname "$0")/.."
DC=build/bin/dustcake
W=build/relaxation
FIG=0
SEED=1
PARTS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dustcake) DC="$2"; shift 2 ;;
    --work) W="$2"; shift 2 ;;
    --seed) SEED="$2"; shift 2 ;;
    --figures-only) FIG=1; shift ;;
    step|osc|nodamp|noroll|table|ramp|pulse|small) PARTS+=("$1"); shift ;;
    *) echo "relaxation-study.sh: unknown argument '$1' (expected --dustcake BIN, --work DIR, --seed N, --figures-only, PART: step osc nodamp noroll table ramp pulse small)" >&2; exit 2 ;;
  esac
done
[ ${#PARTS[@]} -eq 0 ] && PARTS=(step osc nodamp noroll table ramp pulse small)
want() { [[ " ${PARTS[*]} " == *" $1 "* ]]; }
mkdir -p "$W"
DC="$(realpath "$DC")"
export OMP_NUM_THREADS=1
run() { # name, then the command's arguments
  local name="$1"; shift
  echo "relaxation-study: $name (start $(date -u +%H:%M:%S), load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  nice -n 10 /usr/bin/time -f "%U %S %e" -o "$W/$name.time" "$DC" "$@" --json > "$W/$name.json"
}

if [ $FIG -eq 0 ]; then
  if [ ! -f "$W/si.phi0.400.h5" ]; then
    "$DC" aggregate build rbd --periodic -n 250 --width 11.47um -s "$SEED" -o "$W/si250.h5" > /dev/null
    nice -n 10 "$DC" compress "$W/si250.h5" --periodic --speed 0.045m/s --max-filling-factor 0.41 --max-pressure 1e8Pa \
      --snapshot 0.2,0.3,0.4 --snapshot-prefix "$W/si.phi" -o "$W/si.csv" > "$W/compress.log"
  fi
  for phi in 0.200 0.300 0.400; do
    S="$W/si.phi$phi.h5"
    want step && run "step.$phi" tensile "$S" --mode relaxation --amplitudes 2e-5,1e-4,5e-4 --rise-time 1ns --hold-time 10us \
      -o "$W/step.$phi.csv"
    if want osc; then
      for T in 10ns 30ns 100ns 300ns 1us 3us; do
        hold=$(python3 -c "import re; v,u=re.match(r'([0-9.]+)(ns|us)','$T').groups(); print(f'{3*float(v)}{u}')")
        run "osc.$phi.$T" tensile "$S" --mode relaxation --amplitudes 1e-4 --period "$T" --hold-time "$hold" --no-slips \
          -o "$W/osc.$phi.$T.csv"
      done
    fi
    want nodamp && run "nodamp.$phi" tensile "$S" --mode relaxation --amplitudes 1e-4 --rise-time 1ns --hold-time 3us \
      --damping none -o "$W/nodamp.$phi.csv"
    want noroll && run "noroll.$phi" tensile "$S" --mode relaxation --amplitudes 1e-4 --rise-time 1ns --hold-time 3us \
      --rolling none -o "$W/noroll.$phi.csv"
    if want table; then
      run "table.$phi" tensile "$S" --mode moduli --amplitude 5e-4 --strain-rate 175
      run "long.$phi" tensile "$S" --mode moduli --amplitude 2e-4 --strain-rate 17.5
    fi
    want ramp && run "ramp.$phi" tensile "$S" --mode relaxation --amplitudes 5e-4,2.5e-4,1e-4,5e-5 --rise-time 2.86us \
      --hold-time 1us -o "$W/ramp.$phi.csv"
    want pulse && run "pulse.$phi" wave "$S" --control --force 5e-8N
    want small && run "small.$phi" tensile "$S" --mode relaxation --amplitudes 2e-5,1e-5 --rise-time 1ns --hold-time 3us \
      -o "$W/small.$phi.csv"
  done
fi
python3 scripts/relaxation-figures.py --work "$W" --figures docs/figures
