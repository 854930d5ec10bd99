#!/usr/bin/env python3
"""SVG figure of table_engines_compare.py's node CSV (tests/cli/scripts/): one quantity of the table built on
the embedded engine (line and 1-sigma band) and with --engine lammps (line and band), against the filling
factor, log y. No plotting library: plain SVG.

usage: table-engines-figure.py NODES.csv QUANTITY LABEL OUT.svg [--linear]
"""
import csv
import math
import sys

nodes, q, label, out = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
log = "--linear" not in sys.argv
rows = [r for r in csv.DictReader(open(nodes)) if r["quantity"] == q and r.get("table", "B") == "B"]
phi = [float(r["phi"]) for r in rows]
series = {k: [float(r[k]) for r in rows] for k in ("a", "a_sigma", "b", "b_sigma")}
W, H, L, R, T, B = 840, 440, 80, 260, 20, 50
f = (lambda v: math.log10(max(v, 1e-300))) if log else (lambda v: v)
lo_all = [v - s for v, s in zip(series["a"] + series["b"], series["a_sigma"] + series["b_sigma"])]
hi_all = [v + s for v, s in zip(series["a"] + series["b"], series["a_sigma"] + series["b_sigma"])]
pos = [v for v in series["a"] + series["b"] if v > 0]
ymin = f(min(pos) / 2) if log else min(lo_all)
ymax = f(max(hi_all))
xmin, xmax = min(phi), max(phi)
X = lambda x: L + (x - xmin) / (xmax - xmin) * (W - L - R)
Y = lambda y: T + (ymax - f(max(y, 10 ** ymin if log else y))) / (ymax - ymin) * (H - T - B)
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="black"/>']
for name, colour, key in (("embedded engine", "#1f77b4", "a"), ("LAMMPS, pair_style dustcake", "#d62728", "b")):
    v, s = series[key], series[key + "_sigma"]
    band = [(X(x), Y(y + e)) for x, y, e in zip(phi, v, s)] + [(X(x), Y(max(y - e, 1e-300)))
                                                             for x, y, e in reversed(list(zip(phi, v, s)))]
    svg.append('<polygon fill="%s" fill-opacity="0.18" stroke="none" points="%s"/>'
               % (colour, " ".join(f"{a:.1f},{b:.1f}" for a, b in band)))
    svg.append('<polyline fill="none" stroke="%s" stroke-width="1.6" points="%s"/>'
               % (colour, " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in zip(phi, v))))
ly = T + 20
for name, colour in (("embedded engine ± σ (2 seeds)", "#1f77b4"), ("LAMMPS, pair_style dustcake ± σ", "#d62728")):
    svg.append(f'<line x1="{W - R + 10}" y1="{ly}" x2="{W - R + 30}" y2="{ly}" stroke="{colour}" stroke-width="3"/>')
    svg.append(f'<text x="{W - R + 35}" y="{ly + 4}">{name}</text>')
    ly += 20
for k in range(6):
    x = xmin + k * (xmax - xmin) / 5
    svg.append(f'<text x="{X(x):.1f}" y="{H - B + 18}" text-anchor="middle">{x:.2f}</text>')
lo, hi = math.floor(ymin), math.ceil(ymax)
for e in range(lo, hi + 1) if log else []:
    if ymin <= e <= ymax:
        svg.append(f'<text x="{L - 6}" y="{Y(10 ** e) + 4:.1f}" text-anchor="end">1e{e}</text>')
if not log:
    for k in range(6):
        y = ymin + k * (ymax - ymin) / 5
        svg.append(f'<text x="{L - 6}" y="{Y(y) + 4:.1f}" text-anchor="end">{y:.3g}</text>')
svg.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">filling factor φ</text>')
svg.append(f'<text x="16" y="{(T + H - B) / 2}" text-anchor="middle" transform="rotate(-90 16 {(T + H - B) / 2})">{label}</text>')
svg.append("</svg>")
open(out, "w").write("\n".join(svg) + "\n")
