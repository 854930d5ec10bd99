#!/usr/bin/env python3
"""Sigma of the miluphcuda snippet against the table's, per phi (docs/validation.md "The miluphcuda snippet on the
shipped tables"). For each TABLE:LO:HI (LO:HI a --miluphcuda-phi-range, or "full"), runs
`dustcake table miluphcuda TABLE [--miluphcuda-phi-range LO:HI] --json`, evaluates the written model's Sigma(phi) as
miluphcuda does (P-alpha: the crush curve's pressure at alpha = 1/phi, elastic -- no value -- below alpha_0;
Sirono: plateau, branch, DBL_MAX from 0.58) and divides by `table eval` of the table's compressive_strength.
Prints one CSV row per phi (case, model, phi, table, snippet, ratio, inside) and writes an SVG of the ratios.

usage: scripts/miluphcuda-figure.py [--dustcake build/bin/dustcake] [--svg docs/figures/miluphcuda_snippet_ratio.svg]
       tables/silica-pd08/table.h5:0.3:0.4 tables/ice-wada/table.h5:0.4:0.5 ...
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from svgfig import write_svg  # noqa: E402


def crush_alpha(c, p):
    # src/pressure.cu's crush curves integrated from alpha_0 at p_e (docs/table-format.md 5a)
    if p <= c["p_elastic"]:
        return c["alpha_0"]
    if p >= c["p_compacted"]:
        return 1.0
    y = (c["p_compacted"] - p) / (c["p_compacted"] - c["p_elastic"])
    if c["style"] == 0:
        return 1 + (c["alpha_0"] - 1) * y * y
    f = (c["alpha_0"] - 1) / (c["alpha_e"] - 1)
    first = (c["alpha_e"] - c["alpha_t"]) * ((c["p_transition"] - p) / (c["p_transition"] - c["p_elastic"])) ** c["n1"] \
        if p < c["p_transition"] else 0.0
    return 1 + f * (first + (c["alpha_t"] - 1) * y ** c["n2"])


def crush_pressure(c, a):
    lo, hi = math.log(c["p_elastic"]), math.log(c["p_compacted"])
    for _ in range(200):
        m = 0.5 * (lo + hi)
        if crush_alpha(c, math.exp(m)) > a:
            lo = m
        else:
            hi = m
    return math.exp(0.5 * (lo + hi))


def snippet_sigma(model, v, phi):
    if model == "palpha":
        return float("nan") if 1 / phi > v["alpha_0"] * (1 + 1e-12) else crush_pressure(v, 1 / phi)
    if phi <= 0.125:
        return v["alpha"] * 31.45166
    if phi >= 0.58:
        return float("inf")
    return v["alpha"] * v["pm"] * ((v["phimax"] - v["phi0"]) / (v["phimax"] - phi) - 1) ** (v["delta"] * 2.302585)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dustcake", default="build/bin/dustcake")
    ap.add_argument("--svg", default="")
    ap.add_argument("cases", nargs="+")
    a = ap.parse_args()
    phis = [round(0.10 + 0.01 * i, 2) for i in range(53)]
    series = []
    print("case,model,phi,table_Pa,snippet_Pa,ratio,inside")
    for case in a.cases:
        parts = case.split(":")
        table, rng = parts[0], ":".join(parts[1:])
        args = [a.dustcake, "table", "miluphcuda", table]
        if rng and rng != "full":
            args += ["--miluphcuda-phi-range", rng]
        with tempfile.TemporaryDirectory() as d:
            r = subprocess.run(args + ["-o", os.path.join(d, "s.cfg"), "--json"], capture_output=True, text=True)
        if r.returncode != 0:
            print(f"# {case}: refused: {r.stderr.strip()[:300]}", file=sys.stderr)
            continue
        j = json.loads(r.stdout)
        model = j["model"]
        cand = j[model]
        v = {k: p["value"] for k, p in cand["parameters"].items()}
        v["style"] = cand["crushcurve_style"]
        lo, hi = cand["phi_range"]
        pts = []
        for phi in phis:
            e = subprocess.run([a.dustcake, "table", "eval", table, "-q", "compressive_strength", "--phi", repr(phi), "--json"],
                               capture_output=True, text=True)
            tv = json.loads(e.stdout)["value"]
            if not isinstance(tv, (int, float)):
                continue
            s = snippet_sigma(model, v, phi)
            ratio = s / tv if math.isfinite(s) else float("nan")
            inside = lo - 1e-9 <= phi <= hi + 1e-9
            print(f"{case},{model},{phi},{tv:.6g},{s:.6g},{ratio:.4g},{int(inside)}")
            if math.isfinite(ratio) and ratio > 0:
                pts.append((phi, ratio, inside))
        series.append((f"{os.path.basename(os.path.dirname(table))} {rng} ({model}{'' if model == 'sirono' else ', style ' + str(v['style'])})", pts, lo, hi))
    if not a.svg:
        return
    W, H, L, R, T, B = 720, 440, 60, 200, 20, 45
    x0, x1, y0, y1 = 0.1, 0.62, -2.0, 2.0  # log10 ratio
    X = lambda x: L + (x - x0) / (x1 - x0) * (W - L - R)
    Y = lambda y: T + (y1 - max(y0, min(y1, y))) / (y1 - y0) * (H - T - B)
    body = [f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="black"/>']
    for k in range(-2, 3):
        body.append(f'<line x1="{L}" x2="{W - R}" y1="{Y(k)}" y2="{Y(k)}" stroke="#ddd"/>')
        body.append(f'<text x="{L - 6}" y="{Y(k) + 4}" text-anchor="end">{10.0 ** k:g}</text>')
    for ln2 in (math.log10(2), -math.log10(2)):
        body.append(f'<line x1="{L}" x2="{W - R}" y1="{Y(ln2)}" y2="{Y(ln2)}" stroke="#999" stroke-dasharray="4 3"/>')
    for i in range(6):
        x = 0.1 + 0.1 * i
        body.append(f'<text x="{X(x)}" y="{H - B + 16}" text-anchor="middle">{x:.1f}</text>')
    body.append(f'<text x="{(L + W - R) / 2}" y="{H - 8}" text-anchor="middle">filling factor phi</text>')
    body.append(f'<text x="14" y="{(T + H - B) / 2}" transform="rotate(-90 14 {(T + H - B) / 2})" text-anchor="middle">'
                'Sigma of the snippet / Sigma of the table</text>')
    colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
    for n, (label, pts, lo, hi) in enumerate(series):
        col = colors[n % len(colors)]
        body.append(f'<rect x="{X(lo)}" y="{T + 3 * n}" width="{X(hi) - X(lo)}" height="3" fill="{col}"/>')
        path = " ".join(f"{'M' if i == 0 else 'L'}{X(p):.1f},{Y(math.log10(r)):.1f}" for i, (p, r, _) in enumerate(pts))
        if path:
            body.append(f'<path d="{path}" fill="none" stroke="{col}" stroke-width="1.5"/>')
        for p, r, ins in pts:
            if ins:
                body.append(f'<circle cx="{X(p):.1f}" cy="{Y(math.log10(r)):.1f}" r="2.5" fill="{col}"/>')
        body.append(f'<text x="{W - R + 8}" y="{T + 14 + 16 * n}" fill="{col}">{label}</text>')
    body.append(f'<text x="{W - R + 8}" y="{T + 30 + 16 * len(series)}">dots: inside the fitted range</text>')
    body.append(f'<text x="{W - R + 8}" y="{T + 46 + 16 * len(series)}">bars on top: fitted ranges</text>')
    body.append(f'<text x="{W - R + 8}" y="{T + 62 + 16 * len(series)}">dashed: factor 2</text>')
    write_svg(a.svg, W, H, body)


if __name__ == "__main__":
    main()
