#!/usr/bin/env bash
# Size, seed and rate dependence of isotropic (periodic-box) compression, docs/validation.md "Size dependence".
# Builds laterally periodic RBD cakes of 300, 1000, 3000 and 10^4 grains of 0.6 um silica-pd08 (about cubes at
# phi ~ 0.15; W = (N (4/3) pi r0^3 / 0.15)^(1/3)), compresses each in a periodic box at a strain rate
#   1x: v = 7.0e3 /s x L0   (0.10, 0.143, 0.204, 0.30 m/s for L0 = 14.5, 20.4, 29.2, 43.2 um)
# and 2x that (and 0.5x for one 300-grain cake), and writes docs/figures/size_dependence.svg and
# docs/figures/rate_dependence.svg plus the CSV logs in the work directory.
# Usage: bash scripts/size-study.sh [build-dir] [work-dir]
# Cost: about 3 h of one core (the 10^4-grain run alone ~1 h at 2x rate); runs are independent, so start
# several at once on a multi-core machine (each is single-threaded: OMP_NUM_THREADS=1).
set -euo pipefail
cd "$(dirname "$0")/.."
DC="$(realpath "${1:-build}")/bin/dustcake"
W="${2:-size-study}"
mkdir -p "$W" docs/figures
export OMP_NUM_THREADS=1
build() { "$DC" aggregate build rbd --periodic -n "$1" --width "$2" -s "$3" -o "$W/rbd_$1_s$3.h5" -q > /dev/null; }
build 300 12.2um 1; build 300 12.2um 2; build 300 12.2um 3
build 1000 18.2um 1; build 1000 18.2um 2; build 3000 26.3um 1; build 10000 39.2um 1
run() { # grains seed speed tag max_phi
  "$DC" compress "$W/rbd_$1_s$2.h5" --periodic --speed "$3" --max-filling-factor "${5:-0.5}" -o "$W/iso_$1_s$2$4.csv" \
      --log "$W/iso_$1_s$2$4.log" -q
}
run 300 1 0.10m/s ""; run 300 2 0.10m/s ""; run 300 3 0.10m/s ""; run 1000 1 0.143m/s ""
run 300 1 0.05m/s "_0.5x"; run 300 1 0.20m/s "_2x"; run 300 2 0.20m/s "_2x"; run 300 3 0.20m/s "_2x"
run 1000 1 0.286m/s "_2x"; run 3000 1 0.41m/s "_2x"; run 10000 1 0.60m/s "_2x" 0.45
py=scripts/merge-curves.py
python3 $py "$W/size.csv" --every=5 "300 grains (3 seeds)=$W/iso_300_s1_2x.csv" "300 grains, seed 2=$W/iso_300_s2_2x.csv" \
    "300 grains, seed 3=$W/iso_300_s3_2x.csv" "1000 grains=$W/iso_1000_s1_2x.csv" "3000 grains=$W/iso_3000_s1_2x.csv" \
    "10^4 grains=$W/iso_10000_s1_2x.csv"
"$DC" plot "$W/size.csv" --x pressure_Pa --y filling_factor --group run --logx -o docs/figures/size_dependence.svg \
    --title "Periodic-box compression, strain rate 1.4e4 /s: size dependence" --xlabel "virial pressure [Pa]" --ylabel "filling factor"
python3 $py "$W/rate.csv" --every=5 "0.5x (3.5e3 /s)=$W/iso_300_s1_0.5x.csv" "1x (7e3 /s)=$W/iso_300_s1.csv" \
    "2x (1.4e4 /s)=$W/iso_300_s1_2x.csv" "1x, 1000 grains=$W/iso_1000_s1.csv"
"$DC" plot "$W/rate.csv" --x pressure_Pa --y filling_factor --group run --logx -o docs/figures/rate_dependence.svg \
    --title "Periodic-box compression of 300-grain cakes: strain-rate dependence" --xlabel "virial pressure [Pa]" --ylabel "filling factor"
python3 scripts/compress-table.py "$W"/iso_*.csv
