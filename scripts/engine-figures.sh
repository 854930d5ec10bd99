#!/usr/bin/env bash
# Regenerates the engine figures of docs/validation.md from the CLI:
#   docs/figures/vcrit_convergence.svg  (measured v_crit vs time step, events resolved or not, several step phases)
#   docs/figures/vibrate_damped.svg     (PD08 Fig. 4.2: vibration energy with and without the weak damping)
# Usage: bash scripts/engine-figures.sh [build-dir]   (about 2 minutes on one core)
set -euo pipefail
cd "$(dirname "$0")/.."
DC="${1:-build}/bin/dustcake"
out=docs/figures
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Closed form for equal silica-pd08 spheres, 1/2 mu v^2 = dE_cycle (contact::v_crit_energy).
ref=$("$DC" analytic --material silica-pd08 --radius 0.6um --json | sed -n 's/.*"hysteresis_cycle": \([0-9.e+-]*\).*/\1/p')
csv="$tmp/vcrit.csv"
echo "steps_per_period,phase,scheme,v_crit_m_per_s,relative_error" > "$csv"
for n in 20 50 100 200 1000; do
  frac=$(awk -v n="$n" 'BEGIN { printf "%.10g", 1.0 / n }')
  for phase in 0.05 0.5 0.95; do
    for scheme in resolved unresolved; do
      flag=""
      [ "$scheme" = unresolved ] && flag="--no-event-resolution"
      v=$("$DC" collide --target sphere --damping none --asperity none --rolling none --sliding none --twisting none --velocity 0.13 --samples 1 --precision 1e-4 \
            --dt-fraction "$frac" --phase "$phase" $flag --json | sed -n 's/.*"v_crit_measured_m_per_s": \([0-9.e+-]*\).*/\1/p')
      err=$(awk -v v="$v" -v r="$ref" 'BEGIN { d = (v - r) / r; if (d < 0) d = -d; printf "%.6g", d }')
      echo "$n,$phase,$scheme,$v,$err" >> "$csv"
    done
  done
done
# one series per scheme and phase
awk -F, 'NR > 1 { print $1 "," $4 "," $5 "," $3 " (contact at step phase " $2 ")" }' "$csv" | { echo "steps_per_period,v_crit_m_per_s,relative_error,series"; cat; } > "$tmp/vcrit_series.csv"
"$DC" plot "$tmp/vcrit_series.csv" --x steps_per_period --y relative_error --group series --logx --logy --markers \
  --title "v_crit vs time step: silica-pd08 spheres, 0.6 um (closed form $(printf "%.5g" "$ref") m/s)" \
  --xlabel "time steps per normal vibration period, T/dt" --ylabel "|v_crit / closed form - 1|" -o "$out/vcrit_convergence.svg"
cp "$csv" "$out/vcrit_convergence.csv"
"$DC" vibrate --material silica-pd08 --radius 0.6um --periods 150 -o "$tmp/vibrate.csv" --svg "$out/vibrate_damped.svg" > /dev/null
echo "wrote $out/vcrit_convergence.svg, $out/vcrit_convergence.csv, $out/vibrate_damped.svg"
