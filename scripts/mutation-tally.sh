#!/usr/bin/env bash
# How many random mutations of a table file `dustcake table check` accepts (docs/table-format.md "Content
# checksum"): 400 mutations of the fuzz replay's kinds (bit flips, byte overwrites, truncation, insertion).
#   scripts/mutation-tally.sh [DUSTCAKE=build/bin/dustcake] [TABLE=a fresh `table demo`] [N=400] [SEED=7] [reseal]
# Prints the counts: accepted, accepted with content identical to the original (harmless), refused, crashed
# (killed by a signal or an internal error). With "reseal", a sealed table's content is mutated and sealed
# again: what a writer that seals garbage would produce (HDF5 itself then parses the corrupt bytes).
set -euo pipefail
DC="${1:-build/bin/dustcake}"
TABLE="${2:-}"
N="${3:-400}"
SEED="${4:-7}"
RESEAL="${5:-}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ -z "$TABLE" ]; then
  "$DC" table demo -o "$work/table.h5" > /dev/null
  TABLE="$work/table.h5"
fi
python3 - "$DC" "$TABLE" "$N" "$SEED" "$work" "$RESEAL" <<'PY'
import hashlib, random, subprocess, sys
dc, table, n, seed, work, reseal = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6]
original = open(table, "rb").read()
sealed = original.startswith(b"dustcake-seal 1\n")
resealing = reseal == "reseal" and sealed
base = original[512:] if resealing else original
rng = random.Random(seed)
accepted = identical = refused = crashed = 0
for m in range(n):
    s = bytearray(base)
    kind = rng.randrange(4)
    pos = rng.randrange(len(s))
    if kind == 0:
        for _ in range(1 + rng.randrange(8)):
            i = rng.randrange(len(s)); s[i] ^= 1 << rng.randrange(8)
    elif kind == 1:
        for _ in range(1 + rng.randrange(16)):
            s[rng.randrange(len(s))] = rng.randrange(256)
    elif kind == 2:
        s = s[:pos]
    else:
        s[pos:pos] = bytes([rng.randrange(256)]) * (1 + rng.randrange(32))
    if resealing:
        head = f"dustcake-seal 1\nsha256 {hashlib.sha256(bytes(s)).hexdigest()}\nbytes {len(s)}\n".encode()
        s = bytearray(head.ljust(512, b"\0")) + s
    path = f"{work}/m.h5"
    open(path, "wb").write(bytes(s))
    r = subprocess.run([dc, "table", "check", path], capture_output=True)
    if r.returncode == 0:
        accepted += 1
        identical += bytes(s) == original
    elif r.returncode in (1, 2):
        refused += 1
    else:
        crashed += 1
print(f"{table}{' (resealed)' if resealing else ''}: {n} mutations: accepted {accepted} (identical to the original: {identical}), "
      f"refused {refused}, crashed {crashed}")
PY
