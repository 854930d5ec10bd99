#!/bin/sh
# `table build --strength-rate-scale F` (a rate study of the strength forks): usage: DUSTCAKE DIR
# DIR holds the tiny build (tests/cli/table_build.cmake: 2 seeds x 60 grains at 3e4/s to phi 0.45) in tiny.h5.work.
# Seed 1 built again with F = 2: its run is keyed ";strength_rate_scale=2" (the default build's key has no such
# field), its strength forks ran at 2x the default's rate (the probe lines' strength_rate_per_s, field 23), and its
# compression samples are bit for bit the default build's (the forks work on copies of the live state).
set -eu
D=$1
B=$2
w=$B/srs.work
rm -rf "$w" "$B/srs.h5"
"$D" table build --quality quick --seeds 1 --grains 60 --strain-rate 3e4/s --max-filling-factor 0.45 \
  --strength-rate-scale 2 --threads 1 --quiet --work-dir "$w" -o "$B/srs.h5" > /dev/null
a=$B/tiny.h5.work/silica-pd08_600nm_quick_g60_s1.csv
b=$w/silica-pd08_600nm_quick_g60_s1.csv
grep -q '^# key: .*;strength_rate_scale=2$' "$b" || { echo "FAIL: the scaled run is not keyed"; exit 1; }
if grep -q 'strength_rate_scale' "$a"; then echo "FAIL: the default run is keyed with a scale"; exit 1; fi
grep -v '^#' "$a" > "$B/srs.a"
grep -v '^#' "$b" > "$B/srs.b"
cmp "$B/srs.a" "$B/srs.b" || { echo "FAIL: the compression samples differ"; exit 1; }
# Every strength probe (tension run: field 14 of the probe's values, awk $16, not -1) at twice the rate.
n=$(awk '/^# probe:/ && $16 != -1 {print $25}' "$a" | wc -l)
[ "$n" -ge 2 ] || { echo "FAIL: $n strength probes in the default run"; exit 1; }
awk '/^# probe:/ && $16 != -1 {print $25}' "$a" > "$B/srs.ra"
awk '/^# probe:/ && $16 != -1 {print $25}' "$b" > "$B/srs.rb"
paste "$B/srs.ra" "$B/srs.rb" | awk 'NF != 2 || $2 / $1 < 1.999999 || $2 / $1 > 2.000001 {bad = 1} END {exit bad}' ||
  { echo "FAIL: the strength rates are not doubled"; paste "$B/srs.ra" "$B/srs.rb"; exit 1; }
echo "strength-rate-scale OK: $n strength probes at 2x the rate, compression bitwise"
