#!/usr/bin/env python3
"""Figures and tables of scripts/relaxation-study.sh (docs/validation.md "Stress relaxation"; no plotting library).

usage: relaxation-figures.py [--work build/relaxation] [--figures docs/figures] [--csv OUT.csv]

Reads WORK/step.<phi>.csv|json (tensile --mode relaxation: steps of 2e-5, 1e-4, 5e-4 held 10 us), osc.<phi>.<T>.json
(oscillatory strain, storage and loss moduli), nodamp.<phi>.* and noroll.<phi>.* (the 1e-4 step without damping /
without rolling), table.<phi>.json and long.<phi>.json (tensile --mode moduli: the table's 2.9 us probe and the
11.4 us one) and pulse.<phi>.json where present (wave --control; else the pulse speeds of the same snapshots in
docs/validation.md "The pulse speed with a paired zero-push control").
  * K(t), G(t): the modulus averaged over the samples in [t / 1.4, t * 1.4] (the ringing of the first 0.1 us
    averaged out) at t = 1 ns, 10 ns, 0.1 us, 1 us, 2.9 us, 10 us;
  * M(t) = K(t) + 4 G(t) / 3 against the pulse's c_s^2 rho (rho = phi rho_s) and the oscillatory M'(T) at t = T / 2 pi;
  * the energy: the excess dissipation per channel (beyond the control, mean of + and -) at the end, against the
    energy the relaxation gives up, (M_0 - M(t)) x^2 V / 2 (the `released_energy_J` of the run).
Prints markdown tables; writes FIGURES/relaxation_moduli.svg, relaxation_energy.svg, and the numbers (--csv).
"""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from svgfig import write_svg  # noqa: E402

RHO_S = 2650.0  # silica-pd08 [kg m-3]
PULSE_DOC = {"0.200": (43.0, 3.0), "0.300": (86.0, 7.0), "0.400": (165.0, 6.0)}  # m/s, docs/validation.md
PHIS = ["0.200", "0.300", "0.400"]
COL = {"0.200": "#1f77b4", "0.300": "#2ca02c", "0.400": "#d62728"}
AMPS = [2e-05, 1e-04, 5e-04]
DASH = {2e-05: "2,2", 1e-04: "", 5e-04: "6,3"}
TIMES = [1e-9, 1e-8, 1e-7, 1e-6, 2.86e-6, 1e-5]
PERIODS = ["10ns", "30ns", "100ns", "300ns", "1us", "3us"]


def seconds(t):
    return float(t[:-2]) * (1e-9 if t.endswith("ns") else 1e-6)


def load_json(path):
    if not os.path.exists(path):
        return None
    try:
        with open(path) as f:
            return json.load(f)
    except json.JSONDecodeError:  # a run still writing (or killed): left out
        return None


def load_curves(path):
    """{(mode, amplitude): [(t, K, plus, rolling, sliding, twisting, damping, events, sr, ss, st)]}"""
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    head = rows[0]
    ix = {k: i for i, k in enumerate(head)}
    for r in rows[1:]:
        if r[ix["run"]] != "pair":
            continue
        key = (r[ix["mode"]], float(r[ix["amplitude"]]))
        out.setdefault(key, []).append([float(r[ix[k]]) for k in (
            "time_s", "modulus_Pa", "plus_modulus_Pa", "excess_rolling_J", "excess_sliding_J", "excess_twisting_J",
            "excess_damping_J", "excess_events_J", "slipped_rolling", "slipped_sliding", "slipped_twisting")])
    return out


def at(curve, t, width=1.4):
    """Mean modulus of the samples in [t / width, t * width] (None if none)."""
    v = [row[1] for row in curve if t / width <= row[0] <= t * width]
    return sum(v) / len(v) if v else None


def window_mean(curve, t0, t1, col=1):
    v = [row[col] for row in curve if t0 <= row[0] <= t1]
    return sum(v) / len(v) if v else None


def sample_at(curve, t):
    """The row of the sample nearest to t (log distance)."""
    return min(curve, key=lambda r: abs(math.log(r[0] / t))) if curve else None


def fmt(v, digits=3):
    if v is None:
        return "–"
    if v == 0:
        return "0"
    return f"{v:.{digits}g}"


# ------------------------------------------------------------------------------------------------ SVG
Y_SCALE = 1e4  # the asinh axis: linear within +-1e4 Pa, logarithmic beyond, sign kept (the ringing goes negative)


def log_panel(body, x0, y0, w, h, title, xr, yr, series, hlines=(), vlines=(), points=(), xlabel="time since the step [s]",
              ylabel="modulus [Pa]", asinh=True):
    """series: (label, colour, dash, xs, ys) on a log time axis and an asinh(y / Y_SCALE) axis (asinh; else log y,
    non-positive ys left out); hlines: (y, colour, label); vlines: (x, colour, label); points: (x, y, colour, label)."""
    lx0, lx1 = math.log10(xr[0]), math.log10(xr[1])
    f = (lambda y: math.asinh(y / Y_SCALE)) if asinh else (lambda y: math.log10(y))
    fy0, fy1 = f(yr[0]), f(yr[1])
    X = lambda x: x0 + (math.log10(x) - lx0) / (lx1 - lx0) * w
    Y = lambda y: y0 + h - (f(min(max(y, yr[0]), yr[1])) - fy0) / (fy1 - fy0) * h
    body.append(f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="#444"/>')
    body.append(f'<text x="{x0 + w / 2}" y="{y0 - 8}" text-anchor="middle" font-size="12">{title}</text>')
    for e in range(math.ceil(lx0), math.floor(lx1) + 1):
        xx = X(10 ** e)
        body.append(f'<line x1="{xx:.1f}" y1="{y0}" x2="{xx:.1f}" y2="{y0 + h}" stroke="#eee"/>')
        body.append(f'<text x="{xx:.1f}" y="{y0 + h + 13}" text-anchor="middle">1e{e}</text>')
    if asinh:
        ticks = [0.0] + [sg * 10.0 ** e for e in range(4, 10) for sg in (1, -1)]
    else:
        ticks = [10.0 ** e for e in range(math.ceil(fy0), math.floor(fy1) + 1)]
    for t in ticks:
        if not (yr[0] <= t <= yr[1]):
            continue
        yy = Y(t)
        label = "0" if t == 0 else ("-" if t < 0 else "") + f"1e{round(math.log10(abs(t)))}"
        body.append(f'<line x1="{x0}" y1="{yy:.1f}" x2="{x0 + w}" y2="{yy:.1f}" stroke="{"#bbb" if t == 0 else "#eee"}"/>')
        body.append(f'<text x="{x0 - 4}" y="{yy + 4:.1f}" text-anchor="end">{label}</text>')
    body.append(f'<text x="{x0 + w / 2}" y="{y0 + h + 28}" text-anchor="middle">{xlabel}</text>')
    body.append(f'<text x="{x0 - 42}" y="{y0 + h / 2}" text-anchor="middle" transform="rotate(-90 {x0 - 42} {y0 + h / 2})">'
                f'{ylabel}</text>')
    for (y, colour, label) in hlines:
        if yr[0] < y < yr[1]:
            body.append(f'<line x1="{x0}" y1="{Y(y):.1f}" x2="{x0 + w}" y2="{Y(y):.1f}" stroke="{colour}" '
                        f'stroke-dasharray="1,3" stroke-width="1.5"/>')
            if label:
                body.append(f'<text x="{x0 + w - 3}" y="{Y(y) - 3:.1f}" text-anchor="end" fill="{colour}" '
                            f'font-size="9">{label}</text>')
    for (x, colour, label) in vlines:
        if xr[0] < x < xr[1]:
            body.append(f'<line x1="{X(x):.1f}" y1="{y0}" x2="{X(x):.1f}" y2="{y0 + h}" stroke="{colour}" '
                        f'stroke-dasharray="4,2"/>')
            if label:
                body.append(f'<text x="{X(x) + 2:.1f}" y="{y0 + 10}" fill="{colour}" font-size="9">{label}</text>')
    for (label, colour, dash, xs, ys) in series:
        segs, cur = [], []
        for x, y in zip(xs, ys):
            if y is not None and (asinh or y > 0) and xr[0] <= x <= xr[1]:
                cur.append(f"{X(x):.1f},{Y(y):.1f}")
            elif cur:
                segs.append(cur)
                cur = []
        if cur:
            segs.append(cur)
        for sgm in segs:
            d = f' stroke-dasharray="{dash}"' if dash else ""
            body.append(f'<polyline points="{" ".join(sgm)}" fill="none" stroke="{colour}" stroke-width="1.3"{d}/>')
    for (x, y, colour, label) in points:
        if xr[0] <= x <= xr[1] and yr[0] <= y <= yr[1]:
            body.append(f'<circle cx="{X(x):.1f}" cy="{Y(y):.1f}" r="3.5" fill="none" stroke="{colour}" stroke-width="1.5"/>')


def legend(body, x, y, items, per_column=4):
    for k, (label, colour, dash) in enumerate(items):
        xx, yy = x + 150 * (k // per_column), y + 14 * (k % per_column)
        d = f' stroke-dasharray="{dash}"' if dash else ""
        body.append(f'<line x1="{xx}" y1="{yy}" x2="{xx + 22}" y2="{yy}" stroke="{colour}" stroke-width="1.5"{d}/>')
        body.append(f'<text x="{xx + 27}" y="{yy + 4}">{label}</text>')




# ------------------------------------------------------------------------------------------------ main
def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", default="build/relaxation")
    ap.add_argument("--figures", default="docs/figures")
    ap.add_argument("--csv", default=None)
    a = ap.parse_args()
    W = a.work
    data = {}
    for phi in PHIS:
        d = {"step": load_curves(f"{W}/step.{phi}.csv"), "step_json": load_json(f"{W}/step.{phi}.json"),
             "nodamp": load_curves(f"{W}/nodamp.{phi}.csv"), "noroll": load_curves(f"{W}/noroll.{phi}.csv"),
             "nodamp_json": load_json(f"{W}/nodamp.{phi}.json"), "noroll_json": load_json(f"{W}/noroll.{phi}.json"),
             "table": load_json(f"{W}/table.{phi}.json"), "long": load_json(f"{W}/long.{phi}.json"),
             "osc": {T: load_json(f"{W}/osc.{phi}.{T}.json") for T in PERIODS},
             "ramp": load_curves(f"{W}/ramp.{phi}.csv"), "ramp_json": load_json(f"{W}/ramp.{phi}.json"),
             "small": load_curves(f"{W}/small.{phi}.csv"), "small_json": load_json(f"{W}/small.{phi}.json")}
        pj = load_json(f"{W}/pulse.{phi}.json")
        pr = pj["runs"][0] if pj and pj.get("runs") else {}
        if pr.get("pulse_measured"):
            d["pulse"] = (pr["pulse_speed_m_per_s"], pr["pulse_speed_sigma_m_per_s"], "measured here")
            d["pulse_length"] = pr["length_m"]
        else:
            d["pulse"] = PULSE_DOC[phi] + ("docs",)
            d["pulse_length"] = None
        if d["step_json"] is None:
            continue
        data[phi] = d
    if not data:
        sys.exit(f"relaxation-figures.py: no step.<phi>.json in {W}")
    rows = []
    print("### K(t) and G(t) (step held; mean over [t/1.4, 1.4 t])\n")
    print("| phi | mode | amplitude | affine (normal springs) | " + " | ".join(f"{t:.3g} s" for t in TIMES) + " |")
    print("|---|---|---|---|" + "---|" * len(TIMES))
    for phi, d in data.items():
        j = d["step_json"]
        for mode, aff in (("bulk", j["affine_bulk_modulus_Pa"]), ("shear", j["affine_shear_modulus_Pa"])):
            for amp in AMPS:
                c = d["step"].get((mode, amp))
                if not c:
                    continue
                vals = [at(c, t) for t in TIMES]
                print(f"| {phi} | {'K' if mode == 'bulk' else 'G'} | {amp:g} | {fmt(aff)} | " +
                      " | ".join(fmt(v) for v in vals) + " |")
                rows.append([phi, mode, amp, aff] + vals)
    print("\n### M(t) = K + 4G/3 at 1e-4 against the pulse (c_s^2 rho, rho = phi rho_s) and the oscillatory M'\n")
    print("| phi | c_s [m/s] | c_s^2 rho [Pa] | M affine | M(10 ns) | M(0.1 us) | M(1 us) | M(10 us) | t where M(t) = c_s^2 rho | "
          "M'(10 ns) | M'(100 ns) | M'(1 us) | M'(3 us) | table probe K + 4G/3 (2.9 us) | long probe (11.4 us) | "
          "time of flight L / c_s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    mrows = {}
    for phi, d in data.items():
        j = d["step_json"]
        cK, cG = d["step"].get(("bulk", 1e-4)), d["step"].get(("shear", 1e-4))
        if not cK or not cG:
            continue
        rho = float(phi) * RHO_S
        cs, cs_sig, src = d["pulse"]
        Mp = cs * cs * rho
        Maff = j["affine_bulk_modulus_Pa"] + 4 / 3 * j["affine_shear_modulus_Pa"]
        def M(t, cK=cK, cG=cG):  # bound now: the figure calls it after the loop
            k, g = at(cK, t), at(cG, t)
            return k + 4 / 3 * g if k is not None and g is not None else None
        # The first time (log grid of the samples) after which the smoothed M(t) stays below c_s^2 rho.
        ts = sorted(set(r[0] for r in cK))
        cross = None
        for t in ts:
            m = M(t)
            if m is not None and m < Mp:
                cross = t
                break
        osc = {}
        for T in PERIODS:
            o = d["osc"].get(T)
            if o:
                k = {c["mode"]: c for c in o["curves"]}
                if "bulk" in k and "shear" in k:
                    osc[T] = (k["bulk"]["storage_modulus_Pa"] + 4 / 3 * k["shear"]["storage_modulus_Pa"],
                              k["bulk"]["loss_modulus_Pa"] + 4 / 3 * k["shear"]["loss_modulus_Pa"])
        tab = d["table"]
        lng = d["long"]
        Mt = tab["bulk_modulus_Pa"] + 4 / 3 * tab["shear_modulus_Pa"] if tab else None
        Ml = lng["bulk_modulus_Pa"] + 4 / 3 * lng["shear_modulus_Pa"] if lng else None
        mrows[phi] = dict(Mp=Mp, Maff=Maff, M=M, osc=osc, cross=cross, ts=ts, cK=cK, cG=cG)
        print(f"| {phi} | {cs:.3g} ± {cs_sig:.2g} ({src}) | {fmt(Mp)} | {fmt(Maff)} | {fmt(M(1e-8))} | {fmt(M(1e-7))} | "
              f"{fmt(M(1e-6))} | {fmt(M(1e-5))} | {fmt(cross)} | " +
              " | ".join(fmt(osc[T][0]) if T in osc else "–" for T in ("10ns", "100ns", "1us", "3us")) +
              f" | {fmt(Mt)} | {fmt(Ml)} | {fmt(d['pulse_length'] / cs if d['pulse_length'] else None)} |")
    print("\n### Oscillatory 1e-4: storage / loss of K and G per period\n")
    print("| phi | " + " | ".join(PERIODS) + " |")
    print("|---|" + "---|" * len(PERIODS))
    for phi, d in data.items():
        cells = []
        for T in PERIODS:
            o = d["osc"].get(T)
            if not o:
                cells.append("–")
                continue
            k = {c["mode"]: c for c in o["curves"]}
            cells.append(f"K' {fmt(k['bulk']['storage_modulus_Pa'], 2)}, K'' {fmt(k['bulk']['loss_modulus_Pa'], 2)}; "
                         f"G' {fmt(k['shear']['storage_modulus_Pa'], 2)}, G'' {fmt(k['shear']['loss_modulus_Pa'], 2)}")
        print(f"| {phi} | " + " | ".join(cells) + " |")
    print("\n### Where the released energy goes (excess over the control at 10 us, mean of + and -) and the slips\n")
    print("| phi | mode | amplitude | released (M0 - M) x^2 V / 2 [J] | damping | rolling | sliding | twisting | events | "
          "slipped contacts r / s / t (of contacts) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    erows = []
    for phi, d in data.items():
        j = d["step_json"]
        ncont = round(j["coordination"] * j["grains"] / 2)
        for cv in j["curves"]:
            e, s = cv["excess_dissipation_J"], cv["slipped_contacts"]
            rel = cv["released_energy_J"]
            ev = e["asperity"] + e["onset"] + e["breaking"]
            f = lambda v: f"{fmt(v)} ({100 * v / rel:.0f} %)" if rel > 0 else fmt(v)
            print(f"| {phi} | {cv['mode']} | {cv['amplitude']:g} | {fmt(rel)} | {f(e['damping'])} | {f(e['rolling'])} | "
                  f"{f(e['sliding'])} | {f(e['twisting'])} | {f(ev)} | {s['rolling']:g} / {s['sliding']:g} / "
                  f"{s['twisting']:g} (of {ncont}) |")
            erows.append([phi, cv["mode"], cv["amplitude"], rel, e["damping"], e["rolling"], e["sliding"], e["twisting"],
                          ev, s["rolling"], s["sliding"], s["twisting"], ncont])
        cj = j.get("control_slipped_contacts")
        if cj:
            print(f"| {phi} | control | 0 | – | {fmt(j['control_dissipation_J']['damping'])} | "
                  f"{fmt(j['control_dissipation_J']['rolling'])} | {fmt(j['control_dissipation_J']['sliding'])} | "
                  f"{fmt(j['control_dissipation_J']['twisting'])} | – | {cj['rolling']} / {cj['sliding']} / "
                  f"{cj['twisting']} | ")
    print("\n### Without damping, without rolling (1e-4, held 3 us): K and G at 0.1, 1, 2.9 us\n")
    print("| phi | model | K(0.1 us) | K(1 us) | K(2.9 us) | G(0.1 us) | G(1 us) | G(2.9 us) |")
    print("|---|---|---|---|---|---|---|---|")
    for phi, d in data.items():
        for name in ("step", "nodamp", "noroll"):
            cK, cG = d[name].get(("bulk", 1e-4)), d[name].get(("shear", 1e-4))
            if not cK or not cG:
                continue
            label = {"step": "default", "nodamp": "--damping none", "noroll": "--rolling none"}[name]
            print(f"| {phi} | {label} | " + " | ".join(fmt(at(cK, t)) for t in (1e-7, 1e-6, 2.86e-6)) + " | " +
                  " | ".join(fmt(at(cG, t)) for t in (1e-7, 1e-6, 2.86e-6)) + " |")
    print("\n### The table's probe and the long probe on the same snapshots (tensile --mode moduli)\n")
    print("| phi | probe | K | halved change | G | halved change | K(t) of the step at the probe's duration (1e-4) |")
    print("|---|---|---|---|---|---|---|")
    for phi, d in data.items():
        for name, dur in (("table", 2.86e-6), ("long", 1.14e-5)):
            t = d[name]
            if not t:
                continue
            cK = d["step"].get(("bulk", 1e-4))
            print(f"| {phi} | {t['amplitude']:g} at {t['strain_rate_per_s']:g} /s ({fmt(t['duration_s'])} s) | "
                  f"{fmt(t['bulk_modulus_Pa'])} ± {fmt(t['bulk_modulus_sigma_Pa'], 2)} | {100 * t['bulk_change']:.1f} % | "
                  f"{fmt(t['shear_modulus_Pa'])} ± {fmt(t['shear_modulus_sigma_Pa'], 2)} | {100 * t['shear_change']:.1f} % | "
                  f"{fmt(at(cK, min(dur, 1e-5)) if cK else None)} |")

    print("\n### The table's probe as a relaxation run: a ramp at the table's rate (2.86 us), then held 1 us\n")
    print("| phi | mode | amplitude | secant modulus at the ramp's end | after 1 us held | slipped contacts r / s / t at the "
          "ramp's end (beyond the control) |")
    print("|---|---|---|---|---|---|")
    for phi, d in data.items():
        for mode in ("bulk", "shear"):
            for amp in (5e-4, 2.5e-4, 1e-4, 5e-5):
                c = d["ramp"].get((mode, amp))
                if not c:
                    continue
                r = sample_at(c, 2.86e-6)
                print(f"| {phi} | {'K' if mode == 'bulk' else 'G'} | {amp:g} | {fmt(r[1])} | {fmt(c[-1][1])} | "
                      f"{r[8]:g} / {r[9]:g} / {r[10]:g} |")
    print("\n### Ramp and hold: the held modulus (after 1 us) halved, amplitude and rate together (the same 2.86 us ramp)\n")
    print("| phi | mode | 5e-4 -> 2.5e-4 (the table's amplitude) | 1e-4 -> 5e-5 |")
    print("|---|---|---|---|")
    for phi, d in data.items():
        for mode in ("bulk", "shear"):
            f = {amp: d["ramp"][(mode, amp)][-1][1] for amp in (5e-4, 2.5e-4, 1e-4, 5e-5) if (mode, amp) in d["ramp"]}
            if len(f) < 4:
                continue
            print(f"| {phi} | {'K' if mode == 'bulk' else 'G'} | {fmt(f[5e-4])} -> {fmt(f[2.5e-4])} "
                  f"({100 * abs(f[2.5e-4] / f[5e-4] - 1):.1f} %) | {fmt(f[1e-4])} -> {fmt(f[5e-5])} "
                  f"({100 * abs(f[5e-5] / f[1e-4] - 1):.1f} %) |")
    print("\n### A small fast step: 2e-5 and 1e-5, held 3 us; the modulus = the mean over 1-3 us\n")
    print("| phi | mode | 2e-5 | 1e-5 | halved: change | slipped contacts r / s / t (2e-5; 1e-5) | steps (all runs) |")
    print("|---|---|---|---|---|---|---|")
    prows = []
    for phi, d in data.items():
        sj = d["small_json"]
        for mode in ("bulk", "shear"):
            c2, c1 = d["small"].get((mode, 2e-5)), d["small"].get((mode, 1e-5))
            if not c2 or not c1:
                continue
            m2, m1 = window_mean(c2, 1e-6, 3e-6), window_mean(c1, 1e-6, 3e-6)
            ch = abs(m1 / m2 - 1) if m2 else None
            prows.append([phi, mode, m2, m1, ch])
            print(f"| {phi} | {'K' if mode == 'bulk' else 'G'} | {fmt(m2)} | {fmt(m1)} | "
                  f"{100 * ch:.1f} % | {c2[-1][8]:g} / {c2[-1][9]:g} / {c2[-1][10]:g}; {c1[-1][8]:g} / {c1[-1][9]:g} / "
                  f"{c1[-1][10]:g} | {sj['steps'] if sj else '–'} |")

    # ------------------------------------------------------------------ figures
    os.makedirs(a.figures, exist_ok=True)
    body = []
    xr, yr = (1e-10, 1.2e-5), (-3e7, 2e8)
    pw, ph = 330, 260
    for k, (mode, title) in enumerate((("bulk", "bulk modulus K(t)"), ("shear", "shear modulus G(t)"))):
        series, hl = [], []
        for phi, d in data.items():
            for amp in AMPS:
                c = d["step"].get((mode, amp))
                if c:
                    series.append((f"{phi} {amp:g}", COL[phi], DASH[amp], [r[0] for r in c], [r[1] for r in c]))
            j = d["step_json"]
            hl.append((j["affine_bulk_modulus_Pa" if mode == "bulk" else "affine_shear_modulus_Pa"], COL[phi],
                       "affine" if phi == "0.300" else ""))
        log_panel(body, 70 + k * (pw + 75), 40, pw, ph, title, xr, yr, series, hl)
    # M(t) with the pulse and the storage moduli
    series, hl, pts, vl = [], [], [], []
    for phi, m in mrows.items():
        ts = m["ts"]
        series.append((phi, COL[phi], "", ts, [m["M"](t) for t in ts]))
        series.append((phi + " raw", COL[phi], "1,2", ts, [(a_ + 4 / 3 * b_) for (a_, b_) in
                                                        zip([r[1] for r in m["cK"]], [r[1] for r in m["cG"]])][:len(ts)]))
        hl.append((m["Mp"], COL[phi], f"c_s² ρ, φ {float(phi):.1f}"))
        for T, (Mst, _) in m["osc"].items():
            pts.append((seconds(T) / (2 * math.pi), Mst, COL[phi], T))
        cs = data[phi]["pulse"][0]
        j = data[phi]["step_json"]
        length = data[phi]["pulse_length"] or (j["grains"] * 4 / 3 * math.pi * (0.6e-6) ** 3 / float(phi)) ** (1 / 3)
        vl.append((length / cs, COL[phi], ""))
    log_panel(body, 70 + 2 * (pw + 75), 40, pw, ph, "M(t) = K + 4G/3 (1e-4: smoothed; raw dotted), pulse, M'(T)", xr, yr,
              series, hl, vl, pts)
    legend(body, 80, ph + 90, [(f"φ {float(p):.1f}", COL[p], "") for p in PHIS] + [("", "white", "")] +
           [(f"amplitude {x:g}", "#444", DASH[x]) for x in AMPS])
    body.append(f'<text x="420" y="{ph + 80}">vertical axis: asinh(M / 1e4 Pa), linear within ±1e4 Pa and logarithmic '
                'beyond, so the ringing (negative) shows</text>')
    body.append(f'<text x="420" y="{ph + 94}">dotted: the affine moduli of the normal springs (K, G) and the pulse c_s² ρ (M); '
                'dashed verticals: the pulse\'s time of flight over the opened slab</text>')
    body.append(f'<text x="420" y="{ph + 108}">circles: the storage modulus M\'(T) of the oscillatory strain at t = T/2π '
                '(T = 10 ns ... 3 us); 250-grain silica-pd08 RBD cake, seed 1</text>')
    write_svg(os.path.join(a.figures, "relaxation_moduli.svg"), 3 * (pw + 75) + 40, ph + 140, body)

    # energy: excess dissipation per channel against time, phi 0.3, amplitudes 1e-4 and 5e-4 (bulk and shear)
    body = []
    chans = [("damping", 6, "#9467bd"), ("rolling", 3, "#ff7f0e"), ("sliding", 4, "#8c564b"), ("twisting", 5, "#17becf")]
    for k, mode in enumerate(("bulk", "shear")):
        series = []
        yrr = (1e-22, 1e-13)
        phi = "0.300" if "0.300" in data else list(data)[0]
        for amp in (1e-4, 5e-4):
            c = data[phi]["step"].get((mode, amp))
            if not c:
                continue
            for name, col_ix, colour in chans:
                series.append((f"{name} {amp:g}", colour, DASH[amp], [r[0] for r in c], [r[col_ix] for r in c]))
            rel = next(cv["released_energy_J"] for cv in data[phi]["step_json"]["curves"]
                       if cv["mode"] == mode and cv["amplitude"] == amp)
            series.append((f"released {amp:g}", "#000", DASH[amp], [c[0][0], c[-1][0]], [rel, rel]))
        log_panel(body, 70 + k * (pw + 75), 40, pw, ph, f"{'bulk' if mode == 'bulk' else 'shear'} step, φ {float(phi):.1f}: "
                  "dissipation beyond the control", xr, yrr, series, ylabel="energy [J]", asinh=False)
    legend(body, 80, ph + 90, [(n, c, "") for n, _, c in chans] + [("released (M0 − M) x² V / 2", "#000", "")] +
           [(f"amplitude {x:g}", "#444", DASH[x]) for x in (1e-4, 5e-4)], per_column=3)
    write_svg(os.path.join(a.figures, "relaxation_energy.svg"), 2 * (pw + 75) + 40, ph + 200, body)

    if a.csv:
        tmp = a.csv + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["phi", "mode", "amplitude", "affine_Pa"] + [f"modulus_at_{t:g}s_Pa" for t in TIMES])
            w.writerows(rows)
            w.writerow([])
            w.writerow(["phi", "mode", "amplitude", "released_J", "damping_J", "rolling_J", "sliding_J", "twisting_J",
                        "events_J", "slipped_rolling", "slipped_sliding", "slipped_twisting", "contacts"])
            w.writerows(erows)
        os.replace(tmp, a.csv)


if __name__ == "__main__":
    main()
