#!/usr/bin/env python3
"""Mean virial pressure of periodic-box compression runs in filling-factor bins (phi +- 0.01), as a markdown
table (docs/validation.md "Size, seeds and rate"). usage: compress-table.py [LABEL=]FILE.csv ..."""
import csv, os, sys
bins = [0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45]
def load(f):
    rows = list(csv.DictReader(l for l in open(f) if not l.startswith('#')))
    return [(float(r['filling_factor']), float(r['pressure_Pa']), float(r['coordination'])) for r in rows
            if r.get('pressure_Pa') not in (None, '')]
def binned(d, c, w=0.01):
    sel = [x for x in d if abs(x[0] - c) <= w]
    return (sum(x[1] for x in sel) / len(sel), sum(x[2] for x in sel) / len(sel)) if len(sel) >= 3 else None
print("| run | " + " | ".join(f"φ = {b:.2f}" for b in bins) + " | coordination at φ = 0.30 |")
print("|---" * (len(bins) + 2) + "|")
for a in sys.argv[1:]:
    label, f = a.split('=', 1) if '=' in a else (os.path.basename(a), a)
    d = load(f)
    cells = []
    for b in bins:
        r = binned(d, b)
        cells.append(f"{r[0]:.3g}" if r else "—")
    c = binned(d, 0.30)
    print(f"| {label} | " + " | ".join(cells) + f" | {c[1]:.2f} |" if c else f"| {label} | " + " | ".join(cells) + " | — |")
