#!/usr/bin/env python3
"""Merge compress CSV/log files into one CSV with a 'run' column (for `dustcake plot --group run`).
usage: merge.py OUT.csv LABEL=FILE [LABEL=FILE ...]; samples with P <= 0 are dropped (log axis); every k-th row
(--every k) kept."""
import sys, csv
out = sys.argv[1]; every = 1; args = sys.argv[2:]
if args and args[0].startswith('--every='): every = int(args[0].split('=')[1]); args = args[1:]
rows = []
for a in args:
    label, f = a.split('=', 1)
    lines = [l for l in open(f) if not l.startswith('#')]
    r = list(csv.DictReader(lines))
    for k, d in enumerate(r):
        if k % every: continue
        try:
            p = float(d['pressure_Pa']); phi = float(d['filling_factor'])
        except (KeyError, ValueError): continue
        if p > 0: rows.append((label, p, phi, d.get('coordination', '')))
with open(out, 'w') as fo:
    fo.write('run,pressure_Pa,filling_factor,coordination\n')
    for r in rows: fo.write(','.join(str(x) for x in r) + '\n')
