#!/usr/bin/env bash
# Full disk, for real: a 100 kB tmpfs mounted in a private mount namespace (unshare; root or an
# unprivileged user namespace). Exits 77 (CTest: skipped) where the machine allows neither.
#   full_disk.sh DUSTCAKE WORKDIR
# Checks, for `aggregate build -o` and for a `compress` checkpoint on the full disk: exit status 1 (no
# signal), one line on stderr naming the file and "No space left on device", no HDF5 error stack, no file
# at the final name, no temporary left, and the previous file of that name byte-identical.
set -u
dc=$1
work=$2
if [ "${3:-}" != --inside ]; then
  rm -rf "$work"
  mkdir -p "$work/mnt"
  for try in "unshare -m" "unshare -rm"; do
    if $try true 2>/dev/null; then
      exec $try bash "$0" "$dc" "$work" --inside
    fi
  done
  echo "full_disk: no private mount namespace here (unshare -m / -rm refused): skipped"
  exit 77
fi

mnt=$work/mnt
if ! mount -t tmpfs -o size=100k tmpfs "$mnt" 2>/dev/null; then
  echo "full_disk: cannot mount a tmpfs: skipped"
  exit 77
fi
fails=0
check() {  # check NAME RC STDERR_FILE FINAL_PATH
  local name=$1 rc=$2 err=$3 final=$4
  local lines
  lines=$(wc -l < "$err")
  if [ "$rc" -ne 1 ]; then echo "FAIL $name: exit status $rc, expected 1"; fails=$((fails + 1)); fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $name: $lines lines on stderr, expected 1:"; cat "$err"; fails=$((fails + 1)); fi
  if grep -q "HDF5-DIAG" "$err"; then echo "FAIL $name: HDF5 error stack printed"; fails=$((fails + 1)); fi
  if ! grep -q "No space left on device" "$err"; then echo "FAIL $name: no 'No space left on device':"; cat "$err"; fails=$((fails + 1)); fi
  if ! grep -qF "$(basename "$final")" "$err"; then echo "FAIL $name: message does not name $(basename "$final")"; fails=$((fails + 1)); fi
  if ls "$final".tmp.* >/dev/null 2>&1; then echo "FAIL $name: temporary left: $(ls "$final".tmp.*)"; fails=$((fails + 1)); fi
  echo "$name: exit $rc: $(cat "$err")"
}

# 1. A new aggregate file that does not fit: nothing at the final name.
"$dc" aggregate build bpca --grains 4000 --seed 1 -o "$mnt/big.h5" > /dev/null 2> "$work/err1"
rc=$?
check "aggregate build, new file" $rc "$work/err1" "$mnt/big.h5"
if [ -e "$mnt/big.h5" ]; then echo "FAIL: a file was left at the final name"; fails=$((fails + 1)); fi

# 2. Replacing a file that fits by one that does not: the previous file is kept, byte-identical.
"$dc" aggregate build bpca --grains 20 --seed 2 -o "$mnt/agg.h5" > /dev/null 2>&1 || { echo "FAIL: small aggregate"; fails=$((fails + 1)); }
cp "$mnt/agg.h5" "$work/agg.before"
"$dc" aggregate build bpca --grains 4000 --seed 1 -o "$mnt/agg.h5" > /dev/null 2> "$work/err2"
rc=$?
check "aggregate build, replacing" $rc "$work/err2" "$mnt/agg.h5"
cmp -s "$mnt/agg.h5" "$work/agg.before" || { echo "FAIL: the previous aggregate file changed"; fails=$((fails + 1)); }
rm -f "$mnt/agg.h5"

# 3. A checkpoint of a running compression on a full disk: the run stops with exit 1, the previous
#    checkpoint is kept.
"$dc" aggregate build bpca --grains 40 --seed 3 -o "$work/cake.h5" > /dev/null 2>&1
"$dc" compress "$work/cake.h5" --speed 2m/s --start-contacts 1 --stop-after 200 --checkpoint "$mnt/ck.h5" \
  -o "$work/part.csv" > /dev/null 2>&1 || { echo "FAIL: first checkpoint run"; fails=$((fails + 1)); }
if [ ! -s "$mnt/ck.h5" ]; then echo "FAIL: no first checkpoint"; fails=$((fails + 1)); fi
cp "$mnt/ck.h5" "$work/ck.before"
dd if=/dev/zero of="$mnt/filler" bs=1k count=200 > /dev/null 2>&1  # fills the rest
"$dc" compress "$work/cake.h5" --speed 2m/s --start-contacts 1 --stop-after 400 --checkpoint "$mnt/ck.h5" \
  -o "$work/part2.csv" > /dev/null 2> "$work/err3"
rc=$?
check "compress checkpoint" $rc "$work/err3" "$mnt/ck.h5"
cmp -s "$mnt/ck.h5" "$work/ck.before" || { echo "FAIL: the previous checkpoint changed"; fails=$((fails + 1)); }

umount "$mnt"
if [ $fails -ne 0 ]; then
  echo "full_disk: $fails failure(s)"
  exit 1
fi
echo "full_disk: all checks passed"
