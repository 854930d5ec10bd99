#!/bin/sh
# Campaign revision 8 on the tiny build (tests/cli/table_build.cmake: 2 seeds x 60 grains at 3e4/s to phi 0.45):
# usage: DUSTCAKE DIR. The runs are keyed ";campaign_revision=8" (so revision-7 run files are not reused), the
# --json summary records the revision, and the strength forks ran at 2.5 x the compression's rate (7.5e4 /s: the
# probe lines' strength_rate_per_s, and the tension curves' strain against time) with their half-rate checks at
# 1.25 x (3.75e4 /s: the tension-half curves); a revision-7 run file is recomputed, not reused.
set -eu
D=$1
B=$2
w=$B/tiny.h5.work
for f in "$w"/silica-pd08_600nm_quick_g60_s1.csv "$w"/silica-pd08_600nm_quick_g60_s2.csv; do
  grep -q '^# key: .*;campaign_revision=8\(;\|$\)' "$f" || { echo "FAIL: $f is not keyed revision 8"; exit 1; }
done
grep -q '"campaign_revision": 8' "$B/tiny.json" || { echo "FAIL: tiny.json does not record revision 8"; exit 1; }
a=$w/silica-pd08_600nm_quick_g60_s1.csv
n=$(awk '/^# probe:/ && $16 != -1' "$a" | wc -l)
[ "$n" -ge 2 ] || { echo "FAIL: $n strength probes in the run"; exit 1; }
awk '/^# probe:/ && $16 != -1 {r = $25 / 7.5e4; if (r < 0.999999999 || r > 1.000000001) bad = 1} END {exit bad}' "$a" ||
  { echo "FAIL: the strength forks are not at 2.5 x 3e4 /s"; exit 1; }
# The curves: per (phi, test) the slope of strain over time from the second sample to the last.
c=$w/silica-pd08_600nm_quick_g60_s1.strength.csv
[ -s "$c" ] || { echo "FAIL: no strength curves $c"; exit 1; }
awk -F, 'NR > 1 && ($2 == "tension" || $2 == "tension-half") {
           k = $1 "," $2; cnt[k]++
           if (cnt[k] == 2) { t1[k] = $3; e1[k] = $4 }
           t2[k] = $3; e2[k] = $4 }
         END {
           for (k in cnt) {
             split(k, p, ","); want = p[2] == "tension" ? 7.5e4 : 3.75e4
             r = (e2[k] - e1[k]) / (t2[k] - t1[k]) / want
             printf "%s rate %.6g of %.6g\n", k, r * want, want
             if (r < 0.9999 || r > 1.0001) bad = 1; n++ }
           if (n < 4) bad = 1
           exit bad }' "$c" || { echo "FAIL: the tension / tension-half curves are not at 7.5e4 / 3.75e4 /s"; exit 1; }
# A revision-7 run file in the work dir (the same run, its key's revision 7) is recomputed, not reused, and
# replaced by the revision-8 run (bit for bit the tiny build's seed 1).
w7=$B/rev7.work
rm -rf "$w7" "$B/rev7.h5"
mkdir -p "$w7"
sed '/^# key: /s/;campaign_revision=8/;campaign_revision=7/' "$a" > "$w7/silica-pd08_600nm_quick_g60_s1.csv"
grep -q '^# key: .*;campaign_revision=7' "$w7/silica-pd08_600nm_quick_g60_s1.csv" || { echo "FAIL: no revision-7 file made"; exit 1; }
"$D" table build --quality quick --seeds 1 --grains 60 --strain-rate 3e4/s --max-filling-factor 0.45 --threads 1 \
  --work-dir "$w7" -o "$B/rev7.h5" > "$B/rev7.out" 2>&1 || { echo "FAIL: the build over a revision-7 work dir"; cat "$B/rev7.out"; exit 1; }
grep -q ' 0 run(s) reused' "$B/rev7.out" || { echo "FAIL: the revision-7 run was reused"; cat "$B/rev7.out"; exit 1; }
grep -v '^# \(git\|wall\)' "$a" > "$B/rev7.a"
grep -v '^# \(git\|wall\)' "$w7/silica-pd08_600nm_quick_g60_s1.csv" > "$B/rev7.b"
cmp -s "$B/rev7.a" "$B/rev7.b" || { echo "FAIL: the recomputed run differs from the tiny build's"; diff "$B/rev7.a" "$B/rev7.b" | head; exit 1; }
echo "revision 8 OK: runs keyed, json recorded, $n strength probes at 2.5 x, the half-rate checks at 1.25 x, a revision-7 run recomputed"
