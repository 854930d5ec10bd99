#!/usr/bin/env python3
"""The strength forks' rate dependence: uniaxial tension T and pure shear Y of the live compression state at several
fork strain rates, from the run files of `dustcake table build --strength-rate-scale F` (docs/validation.md,
"The strength forks' strain rate"). No plotting library.

usage: strength-rate-figures.py --run DIR:F [--run DIR:F ...] [--figures docs/figures] [--csv OUT.csv]
                                [--curves-seed 1] [--curves-phi 0.3] [--t0 25000]

Each DIR holds the run files of one build (DIR/*_s<seed>.csv with one '# probe:' line per probe, fields in
tables::run_to_text's order, and DIR/*_s<seed>.strength.csv, the forks' curves) made with --strength-rate-scale F.
The builds must fork the same live states (the same material, radius, seeds, grains and compression rate: the
forks do not change the compression, so the states are the same whatever F and the stop limits are). A build with
scale F gives, per seed and strength probe:
  * the fork rate F (as a factor of the campaign's, 10x the compression's): T, Y and whether their peak was passed;
  * the fork rate F/2 (the run's own half-rate check): T_half, Y_half, passed;
  * the zero-strain control of the rate-F fork: |change| / rise over the tension's and the shear's window.
Printed (markdown, stdout): per seed and phi the ladder T(r), Y(r) over the rate factors r found, the changes on
halving |S(r/2)/S(r) - 1|, the local exponents a = ln(S(r)/S(r/2)) / ln 2 (S ~ r^a), the controls, and T at the
slowest rate against Tatsuuma et al. 2019 (T = t0 phi^1.8, --t0: 6e5 Pa (0.1 um/r0)(gamma/0.1 J m^-2), 2.5e4 Pa for
silica-pd08 at 0.6 um, tables::laws). Writes FIGURES/strength_rate.svg (T, Y and the controls against r, per phi)
and FIGURES/strength_rate_curves.svg (the curves of one seed and phi at every rate) and the numbers as CSV.
"""
import argparse
import csv
import glob
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from svgfig import write_svg  # noqa: E402

FIELDS = ["phi", "pressure", "bulk_modulus", "bulk_modulus_sigma", "tensile_strength", "tensile_strain",
          "coordination", "sound_speed", "sound_responded", "sound_speed_sigma", "sound_far_mean",
          "tensile_uniaxial", "tensile_uniaxial_strain", "tensile_peak_passed", "shear_peak", "shear_peak_strain",
          "shear_peak_passed", "tensile_half", "tensile_half_passed", "control_change", "control_peak",
          "control_signal", "strength_rate", "shear_half", "shear_half_passed", "shear_control_change",
          "shear_control_signal"]
TOL = 0.1  # tables::strength_rate_tolerance = strength_control_tolerance
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def read_probes(path):
    """The strength probes of one run file: {phi_rounded: record}; None when the file is truncated."""
    out, ok = {}, False
    with open(path) as fh:
        for line in fh:
            line = line.rstrip("\n")
            if line == "# end":
                ok = True
                break
            if line.startswith("# probe: "):
                v = line[9:].split()
                q = {k: float(x) for k, x in zip(FIELDS, v)}
                if q["tensile_peak_passed"] != -1:
                    out[round(q["phi"], 2)] = q
    return out if ok else None


def read_curves(path):
    """{(phi_rounded, test): [(time, strain, stress)]} of a strength.csv."""
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as fh:
        for row in csv.reader(l for l in fh if not l.startswith("#")):
            if row[0] == "phi":
                continue
            out.setdefault((round(float(row[0]), 2), row[1]), []).append(
                (float(row[2]), float(row[3]), float(row[4])))
    return out


def collect(runs):
    """points[(seed, phi)][r] = dict(T, Tp, Y, Yp) and controls[(seed, phi)][r] = dict(t, s) for the rate-r forks."""
    points, controls, curves = {}, {}, {}
    for d, F in runs:
        for f in sorted(glob.glob(os.path.join(d, "*_s[0-9]*.csv"))):
            if f.endswith(".strength.csv"):
                continue
            seed = int(re.search(r"_s(\d+)\.csv$", f).group(1))
            probes = read_probes(f)
            if probes is None:
                print(f"skipped (truncated): {f}", file=sys.stderr)
                continue
            cv = read_curves(f[:-4] + ".strength.csv")
            for phi, q in probes.items():
                key = (seed, phi)
                P = points.setdefault(key, {})
                P[F] = dict(T=q["tensile_uniaxial"], Tp=q["tensile_peak_passed"] == 1, Te=q["tensile_uniaxial_strain"],
                            Y=q["shear_peak"], Yp=q["shear_peak_passed"] == 1, Ye=q["shear_peak_strain"],
                            rate=q["strength_rate"], pressure=q["pressure"])
                P[F / 2] = dict(T=q["tensile_half"], Tp=q["tensile_half_passed"] == 1, Te=float("nan"),
                                Y=q["shear_half"], Yp=q["shear_half_passed"] == 1, Ye=float("nan"),
                                rate=q["strength_rate"] / 2, pressure=q["pressure"])
                rise, srise = q["control_signal"], q["shear_control_signal"]
                controls.setdefault(key, {})[F] = dict(
                    t=abs(q["control_change"]) / rise if rise > 0 else float("inf"),
                    s=abs(q["shear_control_change"]) / srise if srise > 0 else float("inf"),
                    tc=q["control_change"], trise=rise, sc=q["shear_control_change"], srise=srise)
                for (cphi, test), pts in cv.items():
                    if cphi != phi:
                        continue
                    r = {"tension": F, "shear": F, "control": F, "tension-half": F / 2, "shear-half": F / 2}[test]
                    curves[(seed, phi, test.replace("-half", ""), r)] = pts
    return points, controls, curves


def control_subtracted(curves, seed, phi, F, min_strain=0.02):
    """The largest S(tension) - S(control) from min_strain on, sample by sample (the control is stepped as long as
    the rate-F tension, its samples at the same times): the tension with the held sample's own drift taken out."""
    t = curves.get((seed, phi, "tension", F))
    c = curves.get((seed, phi, "control", F))
    if not t or not c:
        return float("nan")
    best = float("nan")
    for (tt, e, y), (tc, _, yc) in zip(t, c):
        if abs(tt - tc) > 1e-6 * max(abs(tt), 1e-30):
            return float("nan")
        if e >= min_strain and not (y - yc <= best):
            best = y - yc
    return best


def fnum(v, star=False):
    if v != v:
        return "–"
    s = "%.0f" % v if abs(v) >= 10 else "%.3g" % v
    return s + ("*" if star else "")


def rate_label(r):
    if r >= 1:
        return "%g" % r
    return "1/%g" % (1 / r)


# ---------------------------------------------------------------------------------------------------------------
# SVG

def loglog_panel(svg, x0, y0, w, h, title, xr, yr, series, hlines=(), xlabel="", ylabel="", legend=None, logy=True,
                 xticks=None, yticks=None, logx=True, legend_outside=False):
    """series = [(label, colour, [(x, y, filled)], dash)]; log x unless logx is False, log y unless logy is False."""
    fx = (lambda v: math.log10(v)) if logx else (lambda v: v)
    lx0, lx1 = fx(xr[0]), fx(xr[1])
    fy = (lambda v: math.log10(v)) if logy else (lambda v: v)
    ly0, ly1 = fy(yr[0]), fy(yr[1])
    X = lambda x: x0 + (fx(x) - lx0) / (lx1 - lx0) * w
    Y = lambda y: y0 + (ly1 - fy(min(max(y, yr[0]), yr[1]))) / (ly1 - ly0) * h
    svg.append(f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="black"/>')
    svg.append(f'<text x="{x0 + w / 2}" y="{y0 - 6}" text-anchor="middle" font-weight="bold">{title}</text>')
    for t in (xticks or []):
        svg.append(f'<line x1="{X(t):.1f}" y1="{y0 + h}" x2="{X(t):.1f}" y2="{y0 + h + 4}" stroke="black"/>')
        svg.append(f'<text x="{X(t):.1f}" y="{y0 + h + 16}" text-anchor="middle">{rate_label(t) if xlabel.startswith("fork") else ("%g" % t)}</text>')
    for t in (yticks or []):
        svg.append(f'<line x1="{x0 - 4}" y1="{Y(t):.1f}" x2="{x0}" y2="{Y(t):.1f}" stroke="black"/>')
        svg.append(f'<text x="{x0 - 6}" y="{Y(t) + 4:.1f}" text-anchor="end">{"%g" % t}</text>')
    svg.append(f'<text x="{x0 + w / 2}" y="{y0 + h + 32}" text-anchor="middle">{xlabel}</text>')
    svg.append(f'<text transform="translate({x0 - 44},{y0 + h / 2}) rotate(-90)" text-anchor="middle">{ylabel}</text>')
    for y, colour, dash in hlines:
        svg.append(f'<line x1="{x0}" y1="{Y(y):.1f}" x2="{x0 + w}" y2="{Y(y):.1f}" stroke="{colour}" '
                   f'stroke-dasharray="{dash}"/>')
    for label, colour, pts, dash in series:
        pts = [(x, y, f) for x, y, f in pts if y == y and (y > 0 or not logy) and (x > 0 or not logx)]
        if len(pts) > 1:
            svg.append('<polyline fill="none" stroke="%s" stroke-width="1.2" %s points="%s"/>'
                       % (colour, f'stroke-dasharray="{dash}"' if dash else "",
                          " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y, _ in pts)))
        if len(pts) < 40 and not label.startswith("Tatsuuma"):
            for x, y, filled in pts:
                fill = colour if filled else "white"
                svg.append(f'<circle cx="{X(x):.1f}" cy="{Y(y):.1f}" r="3" fill="{fill}" stroke="{colour}"/>')
    if legend:
        for k, (label, colour, dash) in enumerate(legend):
            ly = y0 + 14 + 14 * k
            lx = x0 + w + 8 if legend_outside else x0 + 8
            svg.append(f'<line x1="{lx}" y1="{ly - 4}" x2="{lx + 16}" y2="{ly - 4}" stroke="{colour}" '
                       f'stroke-width="1.5" {f"stroke-dasharray={chr(34)}{dash}{chr(34)}" if dash else ""}/>')
            svg.append(f'<text x="{lx + 20}" y="{ly}">{label}</text>')




def nice_range(vals, pad=1.3):
    vals = [v for v in vals if v == v and v > 0]
    if not vals:
        return (1, 10)
    return (min(vals) / pad, max(vals) * pad)


def decade_ticks(lo, hi):
    out = []
    for e in range(int(math.floor(math.log10(lo))), int(math.ceil(math.log10(hi))) + 1):
        for m in ((1, 2, 5) if hi / lo < 300 else (1,)):
            t = m * 10 ** e
            if lo <= t <= hi:
                out.append(t)
    return out


# ---------------------------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", action="append", required=True, help="DIR:F, a work directory and its --strength-rate-scale")
    ap.add_argument("--figures", default="docs/figures")
    ap.add_argument("--csv")
    ap.add_argument("--curves-seed", type=int, default=1)
    ap.add_argument("--curves-phi", type=float, default=0.3)
    ap.add_argument("--t0", type=float, default=2.5e4, help="Tatsuuma et al. 2019's prefactor [Pa] (tables::laws)")
    a = ap.parse_args()
    runs = []
    for r in a.run:
        d, _, F = r.rpartition(":")
        runs.append((d, float(F)))
    points, controls, curves = collect(runs)
    if not points:
        sys.exit("no strength probes found in " + ", ".join(d for d, _ in runs))
    rates = sorted({r for P in points.values() for r in P}, reverse=True)
    seeds = sorted({s for s, _ in points})
    phis = sorted({p for _, p in points})
    rows = []

    print("Per seed and phi: T and Y [Pa] at each fork rate factor r (of campaign revision 7's 10x the compression rate, i.e. r = 1/4 is revision 8's; "
          "* = a lower bound, the peak not passed by a strain of 0.3), the change on halving |S(r/2)/S(r) - 1| and the "
          "local exponent a (S ~ r^a) between r and r/2, the zero-strain control |change|/rise of the rate-r forks.\n")
    hdr = "| seed, φ | " + " | ".join(f"T({rate_label(r)})" for r in rates) + " | T halving: change (a) | " + \
          " | ".join(f"Y({rate_label(r)})" for r in rates) + " | Y halving: change (a) | control T / Y at " + \
          ", ".join(rate_label(r) for r in sorted({F for _, F in runs}, reverse=True)) + " | T − control (max of S − S_control from 0.02 on) at the same rates" + \
          f" | T({rate_label(rates[-1])}) / Tatsuuma |"
    print(hdr)
    print("|" + "---|" * (hdr.count("|") - 1))
    for phi in phis:
        for s in seeds:
            P = points.get((s, phi))
            if not P:
                continue
            C = controls.get((s, phi), {})
            cells = [f"{s}, {phi:g}"]
            for q in ("T", "Y"):
                cells += [fnum(P[r][q], not P[r][q + "p"]) if r in P else "–" for r in rates]
                ch = []
                for r in rates:
                    if r in P and r / 2 in P and P[r][q] > 0 and P[r / 2][q] > 0:
                        x = P[r / 2][q] / P[r][q]
                        ch.append("%.0f %% (%+.2f)" % (abs(x - 1) * 100, -math.log(x) / math.log(2)))
                        rows.append(dict(seed=s, phi=phi, quantity=q, rate=r, value=P[r][q], passed=int(P[r][q + "p"]),
                                         half=P[r / 2][q], half_passed=int(P[r / 2][q + "p"]), change=abs(x - 1),
                                         exponent=-math.log(x) / math.log(2)))
                cells.append("; ".join(ch) if ch else "–")
            cells.append(", ".join("%.0f / %.0f %%" % (C[F]["t"] * 100, C[F]["s"] * 100)
                                   for F in sorted(C, reverse=True)))
            sub = []
            for F in sorted(C, reverse=True):
                v = control_subtracted(curves, s, phi, F)
                if v == v:
                    sub.append("%s: %s" % (rate_label(F), fnum(v)))
                    rows.append(dict(seed=s, phi=phi, quantity="T_minus_control", rate=F, value=v, passed=0,
                                     half=float("nan"), half_passed=0, change=float("nan"), exponent=float("nan")))
            cells.append(", ".join(sub) if sub else "–")
            slow = rates[-1]
            cells.append("%.2f" % (P[slow]["T"] / (a.t0 * phi ** 1.8)) if slow in P else "–")
            print("| " + " | ".join(cells) + " |")
    # Summary: how many halvings pass, per quantity and rate.
    print("\nHalvings within %.0f %% (n passing / n), per rate r -> r/2:\n" % (TOL * 100))
    for q in ("T", "Y"):
        parts = []
        for r in rates:
            sel = [x for x in rows if x["quantity"] == q and x["rate"] == r]
            if sel:
                ok = sum(1 for x in sel if x["change"] < TOL)
                med = sorted(x["exponent"] for x in sel)[len(sel) // 2]
                parts.append(f"{rate_label(r)} -> {rate_label(r / 2)}: {ok}/{len(sel)} (median a {med:+.2f})")
        print(f"* {q}: " + "; ".join(parts))
    for F in sorted({F for _, F in runs}, reverse=True):
        ct = [controls[k][F] for k in controls if F in controls[k]]
        if ct:
            print(f"* control at r = {rate_label(F)}: tension {sum(1 for c in ct if c['t'] < TOL)}/{len(ct)}, "
                  f"shear {sum(1 for c in ct if c['s'] < TOL)}/{len(ct)} within {TOL * 100:.0f} %")

    if a.csv:
        os.makedirs(os.path.dirname(os.path.abspath(a.csv)), exist_ok=True)
        with open(a.csv + ".tmp", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["seed", "phi", "quantity", "rate_factor", "value_Pa", "passed", "half_rate_Pa", "half_passed",
                        "change", "exponent"])
            for x in rows:
                w.writerow([x["seed"], x["phi"], x["quantity"], x["rate"], "%.6g" % x["value"], x["passed"],
                            "%.6g" % x["half"], x["half_passed"], "%.4f" % x["change"], "%.3f" % x["exponent"]])
            for (s, phi), C in sorted(controls.items()):
                for F, c in sorted(C.items()):
                    w.writerow([s, phi, "control_tension", F, "%.6g" % c["tc"], "", "%.6g" % c["trise"], "",
                                "%.4f" % c["t"], ""])
                    w.writerow([s, phi, "control_shear", F, "%.6g" % c["sc"], "", "%.6g" % c["srise"], "",
                                "%.4f" % c["s"], ""])
        os.replace(a.csv + ".tmp", a.csv)

    # Figure 1: T, Y and the controls against the rate factor, a column per phi.
    os.makedirs(a.figures, exist_ok=True)
    xr = (min(rates) / 1.5, max(rates) * 1.5)
    W, H, pw, ph = 250, 190, 190, 125
    body = []
    for j, phi in enumerate(phis):
        for i, (q, name) in enumerate((("T", "tension T [Pa]"), ("Y", "shear Y [Pa]"))):
            series, vals = [], []
            for k, s in enumerate(seeds):
                P = points.get((s, phi), {})
                pts = [(r, P[r][q], P[r][q + "p"]) for r in sorted(P)]
                vals += [y for _, y, _ in pts]
                series.append((f"seed {s}", COLOURS[k % len(COLOURS)], pts, ""))
            if q == "T":
                series.append(("Tatsuuma 2019", "black", [(xr[0], a.t0 * phi ** 1.8, True), (xr[1], a.t0 * phi ** 1.8, True)], "6,3"))
                vals.append(a.t0 * phi ** 1.8)
            yr = nice_range(vals)
            loglog_panel(body, 70 + j * W, 30 + i * H, pw, ph, f"{name}, φ {phi:g}", xr, yr, series,
                         xlabel="fork rate factor r", ylabel=name if j == 0 else "", xticks=rates,
                         yticks=decade_ticks(*yr),
                         legend=([(f"seed {s}", COLOURS[k % len(COLOURS)], "") for k, s in enumerate(seeds)] +
                                 [("Tatsuuma 2019", "black", "6,3")]) if (j == len(phis) - 1 and q == "T") else None,
                         legend_outside=True)
        series, vals = [], []
        for k, s in enumerate(seeds):
            C = controls.get((s, phi), {})
            for q, dash in (("t", ""), ("s", "4,2")):
                pts = [(F, min(max(C[F][q], 1e-3), 1e3), True) for F in sorted(C)]
                vals += [y for _, y, _ in pts]
                series.append(("", COLOURS[k % len(COLOURS)], pts, dash))
        yr = (min(min(vals) / 1.5, 0.02), max(max(vals) * 1.5, 0.5))
        loglog_panel(body, 70 + j * W, 30 + 2 * H, pw, ph, f"control |change|/rise, φ {phi:g}", xr, yr, series,
                     hlines=[(TOL, "gray", "3,3")], xlabel="fork rate factor r", ylabel="control / rise" if j == 0 else "",
                     xticks=sorted({F for _, F in runs}), yticks=decade_ticks(*yr),
                     legend=[("tension", "black", ""), ("shear", "black", "4,2")] if j == len(phis) - 1 else None,
                     legend_outside=True)
    body.append(f'<text x="10" y="{30 + 3 * H}" font-size="10">open circles: a lower bound (peak not passed by a '
                f'strain of 0.3); r = 1: the campaign\'s forks (10x the compression rate); dashed gray: the 10 % '
                f'criterion</text>')
    write_svg(os.path.join(a.figures, "strength_rate.svg"), 70 + len(phis) * W + 110, 30 + 3 * H + 20, body)

    # Figure 2: the curves of one seed and phi at every rate.
    s, phi = a.curves_seed, round(a.curves_phi, 2)
    body = []
    shades = {}
    for k, r in enumerate(rates):
        shades[r] = ["#08306b", "#2171b5", "#6baed6", "#9ecae1", "#c6dbef", "#deebf7"][k % 6]
    for i, (test, name) in enumerate((("tension", "tension: S = -σzz [Pa]"), ("shear", "shear: (σxx - σzz)/2 [Pa]"))):
        series, legend, lo, hi = [], [], 0, 0
        for r in rates:
            pts = curves.get((s, phi, test, r))
            if not pts:
                continue
            series.append((rate_label(r), shades[r], [(e, y, True) for _, e, y in pts], ""))
            legend.append((f"r = {rate_label(r)}", shades[r], ""))
            lo, hi = min(lo, min(y for _, _, y in pts)), max(hi, max(y for _, _, y in pts))
        if test == "tension":
            for F in sorted({F for _, F in runs}, reverse=True):
                pts = curves.get((s, phi, "control", F))
                if pts:
                    series.append(("", shades[F], [(e, y, True) for _, e, y in pts], "2,2"))
                    lo, hi = min(lo, min(y for _, _, y in pts)), max(hi, max(y for _, _, y in pts))
            legend.append(("held control (of that r)", "gray", "2,2"))
        yr = (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
        step = 10 ** math.floor(math.log10(max(hi - lo, 1))) 
        yt = [k * step for k in range(int(math.ceil(yr[0] / step)), int(math.floor(yr[1] / step)) + 1)]
        loglog_panel(body, 80 + i * 400, 30, 320, 240, f"seed {s}, φ {phi:g}: {name}", (0, 0.31), yr, series,
                     xlabel="strain of the stretched axis", ylabel=name, logy=False, logx=False,
                     xticks=[0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3], yticks=yt, legend=legend,
                     hlines=[(0, "gray", "1,2")])
    write_svg(os.path.join(a.figures, "strength_rate_curves.svg"), 820, 310, body)


if __name__ == "__main__":
    main()
