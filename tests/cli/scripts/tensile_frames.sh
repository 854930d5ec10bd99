#!/usr/bin/env bash
# `dustcake tensile --snapshot/--trajectory` (docs/cli.md "tensile"): for every mode the final state as a
# snapshot that `aggregate stats` and `wave` read, with the grains and box of the last trajectory frame; the
# trajectory with the start, every --frame-every samples and the final state, each frame with per-grain
# coordination; a ParaView collection; bad paths refused before any work (exit 2, nothing written).
# Usage: tensile_frames.sh DUSTCAKE DIR   (DIR/sc.h5: the periodic 5^3 sc lattice)
set -euo pipefail
D=$1
W=$2
cd "$W"
fail() { echo "FAIL: $*" >&2; exit 1; }
n=125
rm -rf frames && mkdir frames

for mode in isotropic uniaxial shear; do
  p=frames/$mode
  "$D" tensile sc.h5 --mode $mode --speed 0.01m/s --max-strain 1e-4 --modulus-strain 1e-5 --smoothing-strain 0 \
    --sample-steps 2 --frame-every 5 -o $p.csv --snapshot $p.h5 --trajectory $p.xyz --json > $p.json
  # Samples: the CSV rows (after the comment and the header).
  samples=$(grep -vc '^#' $p.csv); samples=$((samples - 1))
  [ "$samples" -ge 6 ] || fail "$mode: $samples samples"
  # Frames wanted: sample 0, 5, 10, ... and the last sample once.
  want=$((samples / 5 + 1)); [ $((samples % 5)) -eq 0 ] || want=$((want + 1))
  frames=$(grep -c 'Properties=species:S:1:pos:R:3:radius:R:1:material:I:1:coordination:I:1' $p.xyz)
  [ "$frames" -eq "$want" ] || fail "$mode: $frames frames in $p.xyz, want $want ($samples samples)"
  grep -q "\"trajectory_frames\": $want" $p.json || fail "$mode: JSON trajectory_frames is not $want"
  grep -q "\"snapshot\": \"$p.h5\"" $p.json || fail "$mode: JSON snapshot key"
  [ "$(grep -c "^$n\$" $p.xyz)" -eq "$want" ] || fail "$mode: a frame without $n grains"
  [ ! -e $p.xyz.partial ] || fail "$mode: $p.xyz.partial left"
  # Every grain line has its coordination: the sc lattice keeps its 6 bonds per grain at strain 1e-4 (< delta0/d0).
  bad=$(awk -v n=$n 'NF==8 && $8 != 6 {c++} END {print c+0}' $p.xyz)
  [ "$bad" -eq 0 ] || fail "$mode: $bad grain lines without coordination 6"
  # The last frame alone, as an aggregate file: the same statistics as the snapshot (same grains, box, contacts).
  lines=$((n + 2))
  tail -n $lines $p.xyz > $p.last.xyz
  "$D" aggregate stats $p.h5 --json > $p.stats.json
  "$D" aggregate stats $p.last.xyz --json > $p.last.stats.json
  grep -q "\"grains\": $n" $p.stats.json || fail "$mode: snapshot grain count"
  for key in grains mean_radius_m filling_factor radius_of_gyration_m; do
    a=$(grep "\"$key\"" $p.stats.json || true); b=$(grep "\"$key\"" $p.last.stats.json || true)
    [ "$a" = "$b" ] || fail "$mode: $key differs between the snapshot ($a) and the last frame ($b)"
  done
  # A snapshot-reading command takes it.
  "$D" wave $p.h5 --force 5e-8N --duration 1e-9s --json > $p.wave.json || fail "$mode: wave refused the snapshot"
  "$D" tensile $p.h5 --mode uniaxial --max-strain 1e-4 --sample-steps 5 --json > /dev/null || fail "$mode: tensile refused it"
done

# ParaView collection: one .vtp per frame beside the .pvd, each with the coordination array.
"$D" tensile sc.h5 --mode uniaxial --speed 0.01m/s --max-strain 1e-4 --sample-steps 2 --frame-every 50 \
  --trajectory frames/u.pvd > /dev/null
[ -f frames/u.pvd ] || fail "no frames/u.pvd"
vtp=$(ls frames/u_*.vtp | wc -l)
[ "$vtp" -eq "$(grep -c '<DataSet' frames/u.pvd)" ] || fail "pvd lists $(grep -c '<DataSet' frames/u.pvd) frames, $vtp .vtp files"
grep -q 'Name="coordination"' frames/u_000000.vtp || fail "no coordination in the .vtp"

# Bad paths: refused before any work (exit 2), nothing written, the input unchanged.
h0=$(sha256sum sc.h5)
expect2() {  # expect2 REGEX ARGS...: exit 2 and the message
  local re=$1; shift
  set +e; out=$("$D" tensile "$@" 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] || fail "tensile $*: exit $rc, want 2 ($out)"
  grep -Eq -- "$re" <<< "$out" || fail "tensile $*: message '$out' does not match '$re'"
}
expect2 "--snapshot = sc.h5.*never replaces an input" sc.h5 --snapshot sc.h5
expect2 "--trajectory = sc.h5.*never replaces an input" sc.h5 --trajectory sc.h5
expect2 "--snapshot = frames/none/s.h5.*existing directory" sc.h5 --snapshot frames/none/s.h5
expect2 "--trajectory = frames/t.txt; allowed: a .xyz" sc.h5 --trajectory frames/t.txt
expect2 "--snapshot = frames/s.xyz; allowed: a .h5" sc.h5 --snapshot frames/s.xyz
expect2 "--snapshot = .*frames/same.h5.*different from --output" sc.h5 -o frames/same.h5 --snapshot frames/same.h5
expect2 "--frame-every = 0" sc.h5 --trajectory frames/f.xyz --frame-every 0
expect2 "--snapshot = frames/m.h5; allowed: not with --mode moduli" sc.h5 --mode moduli --snapshot frames/m.h5
expect2 "--trajectory = frames/m.xyz; allowed: not with --mode moduli" sc.h5 --mode moduli --trajectory frames/m.xyz
for f in frames/none frames/t.txt frames/s.xyz frames/same.h5 frames/f.xyz frames/m.h5 frames/m.xyz; do
  [ ! -e $f ] || fail "$f written by a refused command"
done
[ "$(sha256sum sc.h5)" = "$h0" ] || fail "sc.h5 changed"
echo "tensile frames: all checks passed"
