#!/usr/bin/env python3
"""Ratios (variation / reference) per phi of the table's measured quantities from the run files of
scripts/convergence-study.sh, the M = K + 4G/3 check, their markdown tables and SVG figures (no plotting library).

usage: convergence-figures.py [--work build/convergence] [--figures docs/figures] [--csv OUT.csv]

Reads WORK/<variation>.work/*_s<seed>.csv (the run files `dustcake table build` keeps: samples and one '# probe:'
line per probe, fields in tables::run_to_text's order) for the variations ref, rate, probe, n400 (those present).
  * compressive strength: the table's binning (bins of 0.01 in phi; per seed the bin's mean pressure, then the mean
    and standard error over the seeds), the ratio per bin where both have every seed, its 1-sigma from both SEs;
  * probe quantities (tensile_strength = uniaxial tension's peak, tensile_strength_isotropic, shear_strength, the
    live bulk_modulus_relaxed and shear_modulus, sound_speed = the pulse): per probe phi the mean over the seeds
    that measured it (every measured value, also those the table's checks leave out; the passing count is given)
    and its standard error; the ratio and its 1-sigma;
  * the checks each run makes itself, per seed: the half-rate tension and shear (peak ratio), the moduli's halved
    set (|change|);
  * M: per seed and probe c_s^2 rho / (K_rel + 4 G / 3), rho = phi rho_s; mean and standard error over the seeds.
Prints the markdown tables on stdout; writes FIGURES/convergence_compressive_strength.svg,
convergence_probes.svg and convergence_longitudinal_modulus.svg, and the numbers as CSV (--csv).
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

RHO_S = 2650.0  # silica-pd08 matrix density [kg m-3]
FIELDS = ["phi", "pressure", "bulk_modulus", "bulk_modulus_sigma", "tensile_strength", "tensile_strain",
          "coordination", "sound_speed", "sound_responded", "sound_speed_sigma", "sound_far_mean",
          "tensile_uniaxial", "tensile_uniaxial_strain", "tensile_peak_passed", "shear_peak", "shear_peak_strain",
          "shear_peak_passed", "tensile_half", "tensile_half_passed", "control_change", "control_peak",
          "control_signal", "strength_rate", "shear_half", "shear_half_passed", "shear_control_change",
          "shear_control_signal", "K_live", "K_live_sigma", "K_live_unloading", "K_live_change", "K_live_drift",
          "K_live_response", "G_live", "G_live_sigma", "G_live_change", "G_live_drift", "G_live_response",
          "moduli_flags", "K_live_unloading_sigma", "K_live_unloading_change"]
VARIATIONS = [("rate", "strain rate halved", "#d62728"), ("n400", "N 100 -> 400", "#1f77b4"),
              ("probe", "probe amplitude halved", "#2ca02c")]
CRITERION = {"rate": 0.05, "n400": 0.10, "probe": 0.10}
TOL_STRENGTH, TOL_MODULI = 0.1, 0.1  # tables::strength_rate_tolerance, strength_control_tolerance, moduli_tolerance


def read_runs(work):
    runs = []
    for f in sorted(glob.glob(os.path.join(work, "*_s[0-9]*.csv"))):
        if f.endswith(".strength.csv"):
            continue
        seed = int(re.search(r"_s(\d+)\.csv$", f).group(1))
        samples, probes, ok = [], [], False
        with open(f) as fh:
            header = False
            for line in fh:
                line = line.rstrip("\n")
                if line == "# end":
                    ok = True
                    break
                if line.startswith("# probe: "):
                    v = line[9:].split()
                    probes.append({k: float(x) for k, x in zip(FIELDS, v)})
                    continue
                if line.startswith("#"):
                    continue
                if not header:
                    header = True
                    continue
                x = line.split(",")
                samples.append((float(x[3]), float(x[4])))
        if ok:
            runs.append({"seed": seed, "samples": samples, "probes": probes})
    return runs


def mean_se(v):
    n = len(v)
    if n == 0:
        return float("nan"), float("nan"), 0
    m = sum(v) / n
    if n < 2:
        return m, float("nan"), 1
    s2 = sum((x - m) ** 2 for x in v) / (n - 1)
    return m, math.sqrt(s2 / n), n


def bins(runs, width=0.01):
    per = {}
    for k, r in enumerate(runs):
        for phi, p in r["samples"]:
            b = int(math.floor(phi / width))
            per.setdefault(b, {}).setdefault(k, []).append((phi, p))
    out = {}
    for b, d in per.items():
        means = [sum(p for _, p in v) / len(v) for v in d.values()]
        phis = [sum(x for x, _ in v) / len(v) for v in d.values()]
        m, se, n = mean_se(means)
        out[b] = (sum(phis) / len(phis), m, se, n)
    return out


def seed_bins(run, width=0.01):
    """{bin: mean pressure} of one run."""
    d = {}
    for phi, p in run["samples"]:
        d.setdefault(int(math.floor(phi / width)), []).append(p)
    return {b: sum(v) / len(v) for b, v in d.items()}


def matched(ref_runs, var_runs, value):
    """Seed by seed (the same initial cake): value(run) -> {key: x}; per key the mean and SE over the common seeds of
    x_variation / x_reference."""
    ref = {r["seed"]: value(r) for r in ref_runs}
    out = {}
    for r in var_runs:
        if r["seed"] not in ref:
            continue
        a, b = value(r), ref[r["seed"]]
        for k in a:
            if k in b and a[k] > 0 and b[k] > 0:
                out.setdefault(k, []).append(a[k] / b[k])
    return {k: mean_se(v) for k, v in out.items()}


def ratio(a, sa, b, sb):
    """a / b and its 1-sigma from both standard errors (relative errors in quadrature)."""
    if not (a > 0 and b > 0):
        return float("nan"), float("nan")
    r = a / b
    ra = sa / a if sa == sa else 0.0
    rb = sb / b if sb == sb else 0.0
    return r, r * math.sqrt(ra * ra + rb * rb)


def probe_phi(phi):
    return round(phi / 0.05) * 0.05


PROBE_Q = [  # name, symbol, value(probe) or None, passes the table's checks(probe)
    ("tensile_strength", "T", lambda q: q["tensile_uniaxial"] if q["tensile_peak_passed"] >= 0 and q["tensile_uniaxial"] > 0 else None,
     lambda q: (q["tensile_half_passed"] < 0 or abs(q["tensile_half"] / q["tensile_uniaxial"] - 1) <= TOL_STRENGTH)
     and (not q["control_signal"] > 0 or abs(q["control_change"]) <= TOL_STRENGTH * q["control_signal"])),
    ("tensile_strength_isotropic", "T_iso", lambda q: q["tensile_strength"] if q["tensile_strength"] > 0 else None,
     lambda q: True),
    ("shear_strength", "Y", lambda q: q["shear_peak"] if q["shear_peak_passed"] >= 0 and q["shear_peak"] > 0 else None,
     lambda q: (q["shear_half_passed"] < 0 or abs(q["shear_half"] / q["shear_peak"] - 1) <= TOL_STRENGTH)
     and (not q["shear_control_signal"] > 0 or abs(q["shear_control_change"]) <= TOL_STRENGTH * q["shear_control_signal"])),
    ("bulk_modulus_relaxed", "K_rel", lambda q: q["K_live"] if q["moduli_flags"] >= 0 else None,
     lambda q: q["K_live"] > 2 * q["K_live_sigma"] and 0 <= q["K_live_change"] <= TOL_MODULI and not int(q["moduli_flags"]) & 1),
    ("shear_modulus", "G", lambda q: q["G_live"] if q["moduli_flags"] >= 0 else None,
     lambda q: q["G_live"] > 2 * q["G_live_sigma"] and 0 <= q["G_live_change"] <= TOL_MODULI and not int(q["moduli_flags"]) & 2),
    ("sound_speed", "c_s", lambda q: q["sound_speed"] if q["sound_speed"] > 0 and q["sound_responded"] > 0 else None,
     lambda q: True),
]


def probe_stats(runs):
    """{quantity: {phi: (mean, se, n, n_passing, [values])}}"""
    out = {}
    for name, _, value, passes in PROBE_Q:
        d = {}
        for r in runs:
            for q in r["probes"]:
                v = value(q)
                if v is None:
                    continue
                d.setdefault(probe_phi(q["phi"]), []).append((v, passes(q)))
        out[name] = {phi: mean_se([v for v, _ in l]) + (sum(1 for _, p in l if p), [v for v, _ in l])
                     for phi, l in d.items()}
    return out


def builtin_checks(runs):
    """Per probe phi: the half-rate tension and shear peak ratios, the moduli's halved |change| (mean, se, n)."""
    acc = {}
    for r in runs:
        for q in r["probes"]:
            phi = probe_phi(q["phi"])
            d = acc.setdefault(phi, {"T_half": [], "Y_half": [], "K_halved": [], "G_halved": []})
            if q["tensile_half_passed"] >= 0 and q["tensile_uniaxial"] > 0 and q["tensile_half"] > 0:
                d["T_half"].append(q["tensile_half"] / q["tensile_uniaxial"])
            if q["shear_half_passed"] >= 0 and q["shear_peak"] > 0 and q["shear_half"] > 0:
                d["Y_half"].append(q["shear_half"] / q["shear_peak"])
            if q["moduli_flags"] >= 0 and q["K_live_change"] >= 0:
                d["K_halved"].append(q["K_live_change"])
            if q["moduli_flags"] >= 0 and q["G_live_change"] >= 0:
                d["G_halved"].append(q["G_live_change"])
    return {phi: {k: mean_se(v) for k, v in d.items()} for phi, d in acc.items()}


def m_check(runs):
    """Per probe phi: c_s^2 rho / (K_rel + 4G/3) per seed -> (mean, se, n); and the passing-only version."""
    d, dp = {}, {}
    for r in runs:
        for q in r["probes"]:
            c, K, G = q["sound_speed"], q["K_live"], q["G_live"]
            if not (c > 0 and q["sound_responded"] > 0 and q["moduli_flags"] >= 0 and K + 4 * G / 3 > 0):
                continue
            rho = q["phi"] * RHO_S
            x = c * c * rho / (K + 4.0 * G / 3.0)
            phi = probe_phi(q["phi"])
            d.setdefault(phi, []).append(x)
            if PROBE_Q[3][3](q) and PROBE_Q[4][3](q):
                dp.setdefault(phi, []).append(x)
    return {phi: mean_se(v) for phi, v in d.items()}, {phi: mean_se(v) for phi, v in dp.items()}


# ---------------------------------------------------------------------------------------------------------------
# SVG

def fmt_tick(v):
    return ("%.2f" % v).rstrip("0").rstrip(".")


def panel(svg, x0, y0, w, h, title, xr, yr, series, hlines, xlabel="filling factor", ylabel="ratio", legend=True,
          legend_right=False):
    """Log-y panel: series = [(label, colour, xs, ys, errs)], hlines = [(y, colour, dash)]."""
    lo, hi = math.log10(yr[0]), math.log10(yr[1])
    X = lambda x: x0 + (x - xr[0]) / (xr[1] - xr[0]) * w
    Y = lambda y: y0 + (hi - math.log10(min(max(y, yr[0]), yr[1]))) / (hi - lo) * h
    svg.append(f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="black"/>')
    svg.append(f'<text x="{x0 + w / 2}" y="{y0 - 6}" text-anchor="middle" font-weight="bold">{title}</text>')
    ticks = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 512.0) if yr[1] / yr[0] > 20 else (0.25, 0.5, 0.8, 1.0, 1.25, 2.0, 4.0)
    for t in ticks:
        if yr[0] <= t <= yr[1]:
            svg.append(f'<line x1="{x0 - 4}" y1="{Y(t):.1f}" x2="{x0}" y2="{Y(t):.1f}" stroke="black"/>')
            svg.append(f'<text x="{x0 - 6}" y="{Y(t) + 4:.1f}" text-anchor="end">{fmt_tick(t)}</text>')
    t = math.ceil(xr[0] / 0.1 - 1e-9) * 0.1
    while t <= xr[1] + 1e-9:
        svg.append(f'<line x1="{X(t):.1f}" y1="{y0 + h}" x2="{X(t):.1f}" y2="{y0 + h + 4}" stroke="black"/>')
        svg.append(f'<text x="{X(t):.1f}" y="{y0 + h + 16}" text-anchor="middle">{fmt_tick(t)}</text>')
        t += 0.1
    svg.append(f'<text x="{x0 + w / 2}" y="{y0 + h + 32}" text-anchor="middle">{xlabel}</text>')
    svg.append(f'<text transform="translate({x0 - 40},{y0 + h / 2}) rotate(-90)" text-anchor="middle">{ylabel}</text>')
    for y, colour, dash in hlines:
        svg.append(f'<line x1="{x0}" y1="{Y(y):.1f}" x2="{x0 + w}" y2="{Y(y):.1f}" stroke="{colour}" '
                   f'stroke-dasharray="{dash}" stroke-width="1"/>')
    for k, (label, colour, xs, ys, es) in enumerate(series):
        pts = [(x, y, e) for x, y, e in zip(xs, ys, es) if y == y and y > 0]
        off = (k - (len(series) - 1) / 2) * 0.008 if len(xs) < 12 else 0
        for x, y, e in pts:
            if e == e and e > 0:
                svg.append(f'<line x1="{X(x + off):.1f}" y1="{Y(y + e):.1f}" x2="{X(x + off):.1f}" '
                           f'y2="{Y(max(y - e, yr[0])):.1f}" stroke="{colour}" stroke-opacity="0.6"/>')
            svg.append(f'<circle cx="{X(x + off):.1f}" cy="{Y(y):.1f}" r="2.6" fill="{colour}"/>')
        if len(pts) > 1 and len(xs) >= 12:
            svg.append('<polyline fill="none" stroke="%s" stroke-width="1" points="%s"/>'
                       % (colour, " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y, _ in pts)))
        if legend:
            ly = y0 + 14 + 15 * k
            lx = x0 + w - 250 if legend_right else x0 + 12
            svg.append(f'<circle cx="{lx}" cy="{ly - 4}" r="3" fill="{colour}"/>')
            svg.append(f'<text x="{lx + 8}" y="{ly}">{label}</text>')




# ---------------------------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", default="build/convergence")
    ap.add_argument("--figures", default="docs/figures")
    ap.add_argument("--csv", default=None)
    a = ap.parse_args()
    runs = {v: read_runs(os.path.join(a.work, v + ".work")) for v in ("ref", "rate", "probe", "n400")}
    runs = {k: v for k, v in runs.items() if v}
    if "ref" not in runs:
        sys.exit("convergence-figures.py: no reference runs in %s/ref.work" % a.work)
    rows = []
    out = []
    p = lambda s="": out.append(s)
    p("Seeds: " + ", ".join(f"{k} {len(v)} ({', '.join(str(r['seed']) for r in v)})" for k, v in runs.items()))

    # Compressive strength.
    bref = bins(runs["ref"])
    nref = len(runs["ref"])
    sig = {}
    for v, label, _ in VARIATIONS:
        if v not in runs or v == "probe":
            continue
        bv = bins(runs[v])
        xs, ys, es = [], [], []
        for b in sorted(bref):
            if b not in bv:
                continue
            phi, m, se, n = bref[b]
            phiv, mv, sev, nv = bv[b]
            if n < nref or nv < len(runs[v]) or not (m > 0 and mv > 0) or phi < 0.15:
                continue
            r, e = ratio(mv, sev, m, se)
            xs.append(phi), ys.append(r), es.append(e)
            rows.append(["compressive_strength", v, "%.4f" % phi, repr(mv), repr(sev), repr(m), repr(se), repr(r), repr(e)])
        sig[v] = (xs, ys, es)
    sig_matched = {}
    if "rate" in runs:
        sig_matched = matched(runs["ref"], runs["rate"], seed_bins)
    # The seed scatter: the reference's relative standard error per bin.
    p()
    p("**Compressive strength Σ** (bins of 0.01; ratio ± 1σ from both seed SEs; the reference's relative SE is its seed scatter):")
    p()
    p("| φ | Σ ref [Pa] | ref SE | " + " | ".join(f"{label}: ratio" for v, label, _ in VARIATIONS if v in sig) +
      (" | rate halved, seed by seed |" if sig_matched else " |"))
    p("|---|---|---|" + "---|" * (len(sig) + (1 if sig_matched else 0)))
    for target in [0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6]:
        b = int(math.floor(target / 0.01 + 1e-9))
        if b not in bref:
            continue
        phi, m, se, n = bref[b]
        cells = []
        for v in sig:
            xs, ys, es = sig[v]
            k = [i for i, x in enumerate(xs) if int(math.floor(x / 0.01)) == b]
            cells.append("%.3f ± %.3f" % (ys[k[0]], es[k[0]]) if k else "–")
        if sig_matched:
            x = sig_matched.get(b)
            cells.append("–" if not x else "%.3f ± %.3f" % x[:2])
        p(f"| {target:.2f} | {m:.3g} | {100 * se / m:.1f} % | " + " | ".join(cells) + " |")
    p()
    for v in sig:
        xs, ys, es = sig[v]
        tol = CRITERION[v]
        inside = sum(1 for y in ys if abs(y - 1) < tol)
        within2 = sum(1 for y, e in zip(ys, es) if abs(y - 1) < tol or abs(y - 1) - tol < 2 * e)
        worst = max(range(len(ys)), key=lambda i: abs(ys[i] - 1)) if ys else None
        p(f"* {dict((x[0], x[1]) for x in VARIATIONS)[v]}: {inside} of {len(ys)} bins (φ {xs[0]:.3f}–{xs[-1]:.3f}) within "
          f"{100 * tol:.0f} %, {within2} within it or 2σ of it; the largest departure: a ratio of {ys[worst]:.3f} ± {es[worst]:.3f} "
          f"at φ {xs[worst]:.3f}")
    if sig_matched:
        ks = sorted(k for k in sig_matched if k * 0.01 >= 0.15 and sig_matched[k][2] == nref)
        ys = [sig_matched[k][0] for k in ks]
        es = [sig_matched[k][1] for k in ks]
        inside = sum(1 for y in ys if abs(y - 1) < CRITERION["rate"])
        within2 = sum(1 for y, e in zip(ys, es) if abs(y - 1) < CRITERION["rate"] or abs(y - 1) - CRITERION["rate"] < 2 * e)
        p(f"* strain rate halved, seed by seed (the same cakes): {inside} of {len(ys)} bins within 5 %, {within2} within "
          f"it or 2σ of it")
        for k, y, e in zip(ks, ys, es):
            rows.append(["compressive_strength", "rate_matched", "%.4f" % ((k + 0.5) * 0.01), "", "", "", "", repr(y), repr(e)])
    body = []
    series = [(label, colour) + sig[v] for v, label, colour in VARIATIONS if v in sig]
    if sig_matched:
        series.append(("strain rate halved, seed by seed", "#ff9896", [(k + 0.5) * 0.01 for k in ks], ys, es))
    hl = [(1.0, "black", "none")]
    for v, _, colour in VARIATIONS:
        if v in sig:
            hl += [(1 + CRITERION[v], colour, "5,3"), (1 - CRITERION[v], colour, "5,3")]
    panel(body, 70, 30, 640, 300, "Compressive strength: variation / reference (silica-pd08, standard protocol)",
          (0.15, 0.63), (0.5, 2.0), series, hl)
    body.append('<text x="70" y="395">dashed: the criteria (rate halved: ±5 %; N → 4N: ±10 %); bars: 1σ from both '
                'seed standard errors</text>')
    write_svg(os.path.join(a.figures, "convergence_compressive_strength.svg"), 740, 405, body)

    # Probe quantities.
    st = {v: probe_stats(r) for v, r in runs.items()}
    p()
    p("**Probe quantities** (per probe φ: the mean over the seeds that measured it, every measured value; "
      "n = seeds measured / passing the table's checks; ratio ± 1σ):")
    body = []
    for k, (name, sym, _, _) in enumerate(PROBE_Q):
        p()
        p(f"*{name}* ({sym}):")
        p()
        nmt = sum(1 for v in ("rate", "probe") if v in runs)
        head = ("| φ | ref [Pa or m/s] (n) | ref rel. SE | " + " | ".join(f"{label}" for v, label, _ in VARIATIONS if v in st) +
                "".join(f" | {v}, seed by seed" for v in ("rate", "probe") if v in runs) + " |")
        p(head)
        p("|---|---|---|" + "---|" * (sum(1 for v, _, _ in VARIATIONS if v in st) + nmt))
        sref = st["ref"][name]
        series = []
        for v, label, colour in VARIATIONS:
            if v not in st:
                continue
            xs, ys, es = [], [], []
            for phi in sorted(sref):
                if phi in st[v][name]:
                    m, se, n = sref[phi][:3]
                    mv, sev, nv = st[v][name][phi][:3]
                    r, e = ratio(mv, sev, m, se)
                    xs.append(phi), ys.append(r), es.append(e)
                    rows.append([name, v, "%.2f" % phi, repr(mv), repr(sev), repr(m), repr(se), repr(r), repr(e)])
            series.append((label, colour, xs, ys, es))
        mt = {}
        for v in ("rate", "probe"):
            if v in runs:
                def per_run(r, name=name):
                    out = {}
                    for q in r["probes"]:
                        x = dict((n_, f_) for n_, _, f_, _ in PROBE_Q)[name](q)
                        if x is not None:
                            out[probe_phi(q["phi"])] = x
                    return out
                mt[v] = matched(runs["ref"], runs[v], per_run)
                ph = sorted(mt[v])
                series.append((dict((x[0], x[1]) for x in VARIATIONS)[v] + ", seed by seed",
                               {"rate": "#ff9896", "probe": "#98df8a"}[v], ph, [mt[v][x][0] for x in ph],
                               [mt[v][x][1] for x in ph]))
        for phi in sorted(sref):
            m, se, n, npass, _ = sref[phi]
            cells = []
            for v, _, _ in VARIATIONS:
                if v not in st:
                    continue
                if phi in st[v][name]:
                    mv, sev, nv, npv, _ = st[v][name][phi]
                    r, e = ratio(mv, sev, m, se)
                    cells.append("%.2f ± %.2f (%d/%d)" % (r, e, nv, npv))
                else:
                    cells.append("–")
            for v in mt:
                x = mt[v].get(phi)
                cells.append("–" if not x else ("%.2f ± %.2f" % x[:2] if x[2] > 1 else "%.2f" % x[0]))
            rse = "%.0f %%" % (100 * se / m) if se == se else "–"
            p(f"| {phi:.2f} | {m:.3g} ({n}/{npass}) | {rse} | " + " | ".join(cells) + " |")
        col, row = k % 3, k // 3
        hl = [(1.0, "black", "none"), (1.1, "#777", "5,3"), (0.9, "#777", "5,3")]
        panel(body, 70 + col * 330, 40 + row * 300, 250, 210, f"{name} ({sym})", (0.175, 0.425), (0.25, 4.0), series,
              hl, legend=(k == 0))
    body.append('<text x="70" y="630">ratio variation / reference per probe φ (every measured value, seed means; bars: '
                '1σ from both seed standard errors); dashed: ±10 %</text>')
    write_svg(os.path.join(a.figures, "convergence_probes.svg"), 1030, 640, body)

    # The checks inside each run.
    p()
    p("**The checks each run makes itself** (the ref and n400 runs; per seed, then mean ± SE over seeds): the half-rate "
      "tension and shear forks (peak ratio), the moduli's halved set (amplitude and rate halved, the same duration: the absolute relative change):")
    p()
    p("| runs | φ | T half rate / T | Y half rate / Y | K_rel halved: abs. change | G halved: abs. change |")
    p("|---|---|---|---|---|---|")
    for v in ("ref", "n400"):
        if v not in runs:
            continue
        bc = builtin_checks(runs[v])
        for phi in sorted(bc):
            d = bc[phi]
            cell = lambda x: "–" if x[2] == 0 else ("%.2f" % x[0] if x[2] == 1 else "%.2f ± %.2f (%d)" % x)
            cellp = lambda x: "–" if x[2] == 0 else ("%.0f %%" % (100 * x[0]) if x[2] == 1 else "%.0f ± %.0f %% (%d)" % (100 * x[0], 100 * x[1], x[2]))
            p(f"| {v} | {phi:.2f} | {cell(d['T_half'])} | {cell(d['Y_half'])} | {cellp(d['K_halved'])} | {cellp(d['G_halved'])} |")

    # M = K + 4G/3.
    p()
    p("**c_s² ρ / (K_rel + 4G/3)** per probe φ (per seed, then mean ± SE over seeds; in brackets: only the seeds whose "
      "K_rel and G pass the table's checks):")
    p()
    mc = {v: m_check(r) for v, r in runs.items()}
    order = ["ref", "rate", "probe", "n400"]
    p("| φ | " + " | ".join(v for v in order if v in mc) + " |")
    p("|---|" + "---|" * sum(1 for v in order if v in mc))
    allphi = sorted(set(phi for v in mc for phi in mc[v][0]))
    for phi in allphi:
        cells = []
        for v in order:
            if v not in mc:
                continue
            x = mc[v][0].get(phi)
            xp = mc[v][1].get(phi)
            c = "–" if not x else ("%.2f ± %.2f (%d)" % x if x[2] > 1 else "%.2f (1)" % x[0])
            if xp:
                c += " [" + ("%.2f ± %.2f, %d" % xp if xp[2] > 1 else "%.2f, 1" % xp[0]) + "]"
            cells.append(c)
            rows.append(["c2rho_over_M", v, "%.2f" % phi, "", "", "", "", repr(x[0]) if x else "", repr(x[1]) if x else ""])
        p(f"| {phi:.2f} | " + " | ".join(cells) + " |")
    p()
    p("For comparison, **c_s² ρ / K_unloading** (the table's `bulk_modulus`: the expansion probe's first 1e-4 of strain at "
      "the compression's edge speed, the unrelaxed modulus; only where it is > 2σ; per seed, then mean ± SE):")
    p()
    p("| φ | " + " | ".join(v for v in order if v in runs) + " |")
    p("|---|" + "---|" * sum(1 for v in order if v in runs))
    for phi in allphi:
        cells = []
        for v in order:
            if v not in runs:
                continue
            xs = [q["sound_speed"] ** 2 * q["phi"] * RHO_S / q["bulk_modulus"] for r in runs[v] for q in r["probes"]
                  if probe_phi(q["phi"]) == phi and q["sound_speed"] > 0 and q["bulk_modulus"] > 2 * q["bulk_modulus_sigma"]]
            x = mean_se(xs)
            cells.append("–" if x[2] == 0 else ("%.2f ± %.2f (%d)" % x if x[2] > 1 else "%.2f (1)" % x[0]))
        p(f"| {phi:.2f} | " + " | ".join(cells) + " |")
    body = []
    colours = {"ref": "black", "rate": "#d62728", "probe": "#2ca02c", "n400": "#1f77b4"}
    labels = {"ref": "2 x 100 grains (reference)", "rate": "2 x 100, strain rate halved", "probe": "2 x 100, probe amplitude halved",
              "n400": "5 x 400 grains (the shipped build's runs)"}
    series = []
    for v in order:
        if v in mc:
            ph = sorted(mc[v][0])
            series.append((labels[v], colours[v], ph, [mc[v][0][x][0] for x in ph], [mc[v][0][x][1] for x in ph]))
    panel(body, 70, 30, 560, 300, "Pulse against moduli: c_s² ρ / (K_rel + 4G/3) (silica-pd08)", (0.175, 0.425),
          (0.5, 1000.0), series, [(1.0, "black", "5,3")], ylabel="c_s² ρ / M", legend_right=True)
    body.append('<text x="70" y="385">per seed at each probe, mean ± SE over the seeds; 1 = the pulse travels at the</text>')
    body.append('<text x="70" y="399">longitudinal speed of the relaxed moduli, sqrt((K_rel + 4G/3)/ρ), ρ = φ ρ_s</text>')
    write_svg(os.path.join(a.figures, "convergence_longitudinal_modulus.svg"), 680, 405, body)

    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["quantity", "variation", "phi", "variation_value", "variation_se", "reference_value",
                        "reference_se", "ratio", "ratio_sigma"])
            w.writerows(rows)
    print("\n".join(out))


if __name__ == "__main__":
    main()
