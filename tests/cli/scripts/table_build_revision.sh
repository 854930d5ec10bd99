#!/bin/sh
# Campaign revision 9 on the tiny build (tests/cli/table_build.cmake: 2 seeds x 60 grains at 3e4/s to phi 0.45, the
# quick preset): usage: DUSTCAKE DIR. The runs are keyed ";campaign_revision=9" (so revision-8 run files are not
# reused), the --json summary records the revision, the tension's strain limit and that the quick preset's strengths
# are unchecked; the strength forks ran at phi 0.3 and 0.4 only, at 1.25 x the compression's rate (3.75e4 /s: the
# probe lines' strength_rate_per_s, and the tension and shear curves' strain against time), without half-rate twins
# or controls (the quick preset), the shear to a strain of 0.15 and the tension to 0.45 (or until the cake has no
# contact left); a revision-8 run file is recomputed, not reused.
set -eu
D=$1
B=$2
w=$B/tiny.h5.work
for f in "$w"/silica-pd08_600nm_quick_g60_s1.csv "$w"/silica-pd08_600nm_quick_g60_s2.csv; do
  grep -q '^# key: .*;campaign_revision=9\(;\|$\)' "$f" || { echo "FAIL: $f is not keyed revision 9"; exit 1; }
done
grep -q '"campaign_revision": 9' "$B/tiny.json" || { echo "FAIL: tiny.json does not record revision 9"; exit 1; }
grep -q '"strength_max_strain": 0.45' "$B/tiny.json" || { echo "FAIL: tiny.json does not record the strain limit"; exit 1; }
grep -q '"strength_checks": false' "$B/tiny.json" || { echo "FAIL: tiny.json does not record the unchecked strengths"; exit 1; }
a=$w/silica-pd08_600nm_quick_g60_s1.csv
n=$(awk '/^# probe:/ && $16 != -1' "$a" | wc -l)
[ "$n" -eq 2 ] || { echo "FAIL: $n strength probes in the run (the quick preset forks at phi 0.3 and 0.4)"; exit 1; }
awk '/^# probe:/ && $16 != -1 && ($3 < 0.29 || $3 > 0.42) {bad = 1} END {exit bad}' "$a" ||
  { echo "FAIL: a strength probe outside phi 0.3, 0.4"; exit 1; }
awk '/^# probe:/ && $16 != -1 {r = $25 / 3.75e4; if (r < 0.999999999 || r > 1.000000001) bad = 1} END {exit bad}' "$a" ||
  { echo "FAIL: the strength forks are not at 1.25 x 3e4 /s"; exit 1; }
# The quick preset's forks: no half-rate twins (tensile_half_passed -1), the strength_checks field 0.
awk '/^# probe:/ && $16 != -1 && ($21 != -1 || $NF != 0) {bad = 1} END {exit bad}' "$a" ||
  { echo "FAIL: the quick preset ran its half-rate twins or is not marked unchecked"; exit 1; }
# The curves: per (phi, test) the slope of strain over time from the second sample to the last, and the shear's end.
c=$w/silica-pd08_600nm_quick_g60_s1.strength.csv
[ -s "$c" ] || { echo "FAIL: no strength curves $c"; exit 1; }
if grep -q ',tension-half,\|,control,' "$c"; then echo "FAIL: half-rate twins or controls in the quick build's curves"; exit 1; fi
awk -F, 'NR > 1 && ($2 == "tension" || $2 == "shear") {
           k = $1 "," $2; cnt[k]++
           if (cnt[k] == 2) { t1[k] = $3; e1[k] = $4 }
           t2[k] = $3; e2[k] = $4 }
         END {
           for (k in cnt) {
             split(k, p, ","); want = 3.75e4
             r = (e2[k] - e1[k]) / (t2[k] - t1[k]) / want
             printf "%s rate %.6g of %.6g, to a strain of %.4g\n", k, r * want, want, e2[k]
             if (r < 0.9999 || r > 1.0001) bad = 1
             if (p[2] == "shear" && (e2[k] < 0.148 || e2[k] > 0.153)) bad = 1
             if (p[2] == "tension" && e2[k] > 0.453) bad = 1
             n++ }
           if (n < 4) bad = 1
           exit bad }' "$c" || { echo "FAIL: the tension / shear curves are not at 3.75e4 /s, or the shear not to 0.15"; exit 1; }
# A revision-8 run file in the work dir (the same run, its key's revision 8) is recomputed, not reused, and
# replaced by the revision-9 run (bit for bit the tiny build's seed 1).
w8=$B/rev8.work
rm -rf "$w8" "$B/rev8.h5"
mkdir -p "$w8"
sed '/^# key: /s/;campaign_revision=9/;campaign_revision=8/' "$a" > "$w8/silica-pd08_600nm_quick_g60_s1.csv"
grep -q '^# key: .*;campaign_revision=8' "$w8/silica-pd08_600nm_quick_g60_s1.csv" || { echo "FAIL: no revision-8 file made"; exit 1; }
"$D" table build --quality quick --seeds 1 --grains 60 --strain-rate 3e4/s --max-filling-factor 0.45 --threads 1 \
  --work-dir "$w8" -o "$B/rev8.h5" > "$B/rev8.out" 2>&1 || { echo "FAIL: the build over a revision-8 work dir"; cat "$B/rev8.out"; exit 1; }
grep -q ' 0 run(s) reused' "$B/rev8.out" || { echo "FAIL: the revision-8 run was reused"; cat "$B/rev8.out"; exit 1; }
grep -v '^# \(git\|wall\)' "$a" > "$B/rev8.a"
grep -v '^# \(git\|wall\)' "$w8/silica-pd08_600nm_quick_g60_s1.csv" > "$B/rev8.b"
cmp -s "$B/rev8.a" "$B/rev8.b" || { echo "FAIL: the recomputed run differs from the tiny build's"; diff "$B/rev8.a" "$B/rev8.b" | head; exit 1; }
echo "revision 9 OK: runs keyed, json recorded, $n strength probes at 1.25 x (quick: unchecked, no twins), the shear to 0.15, a revision-8 run recomputed"
