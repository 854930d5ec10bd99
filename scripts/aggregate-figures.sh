#!/usr/bin/env bash
# Regenerates the figures of docs/aggregates.md (docs/figures/aggregate_*.svg) and prints the numbers quoted
# there. Usage: scripts/aggregate-figures.sh [path/to/dustcake]   (about 15 s on one core)
set -euo pipefail
DC=${1:-build/bin/dustcake}
OUT=docs/figures
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$OUT"

# Fractal dimension: R_g(N) fits of PCA, BPCA (1e5 grains) and BCCA (2^16 grains), seed 1.
"$DC" aggregate build pca  -n 100000 -s 1 -q -o "$WORK/pca.h5" > /dev/null
"$DC" aggregate build bpca -n 100000 -s 1 -q -o "$WORK/bpca.h5" > /dev/null
"$DC" aggregate build bcca -n 65536  -s 1 -q -o "$WORK/bcca.h5" > /dev/null
"$DC" aggregate plot fractal "$WORK/pca.h5" "$WORK/bpca.h5" "$WORK/bcca.h5" -o "$OUT/aggregate_fractal.svg"
for k in pca bpca bcca; do
  for m in 16 1024; do
    printf '%-5s fit from N=%-5s ' "$k" "$m"
    "$DC" aggregate stats "$WORK/$k.h5" --fit-min "$m" | grep -E "fractal dimension"
  done
  "$DC" aggregate stats "$WORK/$k.h5" | grep -E "^filling factor"
done

# Radial density of PCA and BPCA: why a cut from the centre is denser than 0.146.
"$DC" aggregate plot radial "$WORK/pca.h5" "$WORK/bpca.h5" --dz 3um -o "$OUT/aggregate_radial.svg"

# RBD: filling factor vs height, 5e4 grains on a 60 r0 (36 um) periodic substrate, seeds 1 and 2.
"$DC" aggregate build rbd -n 50000 --width 36um --periodic -s 1 -q -o "$WORK/rbd1.h5" > /dev/null
"$DC" aggregate build rbd -n 50000 --width 36um --periodic -s 2 -q -o "$WORK/rbd2.h5" > /dev/null
"$DC" aggregate plot profile "$WORK/rbd1.h5" "$WORK/rbd2.h5" --dz 1.2um -o "$OUT/aggregate_rbd_profile.svg"
"$DC" aggregate stats "$WORK/rbd1.h5" | grep -E "^filling factor" | sed "s/^/rbd 36 um seed 1: /"
"$DC" aggregate stats "$WORK/rbd2.h5" | grep -E "^filling factor" | sed "s/^/rbd 36 um seed 2: /"
for s in 1 2 3 4 5 6 7 8; do
  "$DC" aggregate build rbd -n 20000 --periodic -s $s -q -o "$WORK/r.h5" | grep -E "^filling factor" | sed "s/^/rbd seed $s: /"
done

# The PD08 cake: d = h = 13.2 um cylinders cut from RBD, BPCA and PCA (centre cut), four seeds each.
for k in rbd bpca pca; do
  for s in 1 2 3 4; do
    printf '%-4s seed %s: ' $k $s
    "$DC" aggregate build $k --periodic --cut cylinder:13.2um:13.2um -s $s -q -o "$WORK/c.h5" | grep -E "^grains" | tr -s ' '
  done
done
"$DC" aggregate build rbd --periodic --cut cylinder:13.2um:13.2um --filling-factor 0.1458 -s 1 -q -o "$WORK/cake.h5" > /dev/null
"$DC" aggregate stats "$WORK/cake.h5" --inner-cylinder 6um | grep -E "^grains|^filling|inner"
