#!/usr/bin/env python3
"""P(phi) of periodic compression runs: mean virial pressure in phi bins (width 0.02) per run."""
import csv, sys, math, glob, os
bins = [0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45]
def load(f):
    rows = [r for r in csv.reader(l for l in open(f) if not l.startswith('#'))]
    h = rows[0]; rows = rows[1:]
    ip, iphi, ic = h.index('pressure_Pa'), h.index('filling_factor'), h.index('coordination')
    return [(float(r[iphi]), float(r[ip]), float(r[ic])) for r in rows if len(r) == len(h)]
def binned(data, c, w=0.01):
    sel = [d for d in data if abs(d[0] - c) <= w]
    if len(sel) < 3: return None
    p = [d[1] for d in sel]; m = sum(p) / len(p)
    return m, sum(d[2] for d in sel) / len(sel)
files = sys.argv[1:]
print("run," + ",".join(f"P({b})" for b in bins) + ",phi_end")
for f in files:
    d = load(f)
    out = []
    for b in bins:
        r = binned(d, b)
        out.append(f"{r[0]:.3g}" if r else "")
    print(os.path.basename(f) + "," + ",".join(out) + f",{d[-1][0]:.3f}")
