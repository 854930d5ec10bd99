#!/usr/bin/env python3
"""Rate and size convergence of the strength forks (tension T and pure shear Y of the live compression state), from
the run files of `dustcake table build` work dirs (docs/validation.md, "Rate and size convergence of silica's
strength forks"). No plotting library (scripts/svgfig.py).

usage: strength-convergence.py --run DIR [--run DIR ...] [--cpu LABEL=TIMEFILE ...] [--figure OUT.svg] [--csv OUT.csv]
                               [--limit 0.3] [--criterion 0.05]

Each DIR holds run files (DIR/*_g<N>_s<seed>.csv with their '# key:' line and one '# probe:' line per probe, and the
forks' curves DIR/*.strength.csv). Every run may come from another build (another --strength-rate-scale, campaign
revision 7 or 8, --grains, --max-filling-factor): the rate of each fork is read from the run itself, as
    r = strength_rate / (2.5 x strain_rate)   (the probe's fork rate over campaign revision 8's, 2.5 x the compression's)
so r = 1 is revision 8's campaign fork, r = 1/2 its half-rate check; a revision-7 run (10 x) gives r = 4 and 2.
A build at --strength-rate-scale F gives the rates F and F/2. Two runs that fork the same state (same N, seed,
compression rate: the forks work on copies, so the compression and its probes are the same whatever the forks)
are checked against each other: the probe pressure of the state (must be equal) and any rate both have (printed:
the largest relative difference; 0 means bit for bit).

Printed (markdown, stdout):
  * per N, seed and phi: T(r) and Y(r) at every rate found (* = a lower bound: the peak not passed by the strain
    limit), the ratio to the slowest rate's value, the change on halving |S(r/2)/S(r) - 1| with the verdict against
    --criterion (5 %: issue 10's halving criterion), and the strain at the peak against the fork's limit --limit;
  * per quantity, N, phi and rate: the range of the peak strains over the seeds and how many are lower bounds;
  * per phi and rate: mean, standard error and seed count of T and Y for each N (the size step), and the ratio of
    each N's mean to the largest N's;
  * the CPU seconds of the --cpu files (/usr/bin/time -f "... user %U sys %S wall %e" output of one build), and per
    worker thread (one run each) from FILE's sibling FILE.threads when present (lines "epoch tid ticks").
The shear never falls below half its peak by the strain limit (its peak is a lower bound at every rate), so the
shear's flow stress Y_0.1, the mean S over a strain of 0.08-0.12, is tabulated beside it ("F" in the CSV).
Writes --figure (T, Y and Y_0.1 against r per phi, one line per N and seed; a last row: the seed means of T and Y_0.1
against N at r = 1 and 1/2)
and --csv (one row per N, seed, phi, quantity and rate).
"""
import argparse
import csv
import glob
import importlib.util
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from svgfig import write_svg  # noqa: E402

_spec = importlib.util.spec_from_file_location("srf", os.path.join(HERE, "strength-rate-figures.py"))
srf = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(srf)  # read_probes, read_curves, loglog_panel, decade_ticks, nice_range (one reader)

REV8_FACTOR = 2.5  # tables::strength_rate_factor at campaign revision 8
MIN_STRAIN = 0.02  # tables::strength_min_strain: the peak is sought from this strain on
FLOW_WINDOW = (0.08, 0.12)  # the shear's flow stress Y_0.1: mean S over this strain window
COLOURS = {100: "#2ca02c", 250: "#1f77b4", 400: "#d62728", 1000: "#9467bd"}
DASH = {1: "", 2: "5,3", 3: "2,2", 4: "8,2,2,2", 5: "1,3"}


def read_key(path):
    """The run's key fields as a dict (the '# key:' line), and its wall_seconds."""
    key, wall = {}, float("nan")
    with open(path) as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            if line.startswith("# key: "):
                key = dict(kv.split("=", 1) for kv in line[7:].strip().split(";") if "=" in kv)
            elif line.startswith("# wall_seconds: "):
                wall = float(line.split()[2])
    return key, wall


def peak_strain(pts, value):
    """The strain of the largest S from MIN_STRAIN on, and that S (the curve's own peak, to check the recorded one)."""
    best = None
    for _, e, y in pts:
        if e >= MIN_STRAIN and (best is None or y > best[1]):
            best = (e, y)
    return best if best else (float("nan"), float("nan"))


def flow_stress(pts):
    """The shear's flow stress: the mean S over FLOW_WINDOW of strain (nan when the curve does not reach it)."""
    v = [y for _, e, y in pts if FLOW_WINDOW[0] <= e <= FLOW_WINDOW[1]]
    return sum(v) / len(v) if v and max(e for _, e, _ in pts) >= FLOW_WINDOW[1] else float("nan")


def collect(dirs):
    """pts[(N, seed, phi)][r] = dict(T, Tp, Te, Y, Yp, Ye, src); states[(N, seed, phi)] = [pressure per run];
    dups: [(N, seed, phi, r, q, a, b)] for a rate two runs both have."""
    pts, states, dups, runs = {}, {}, [], []
    for d in dirs:
        for f in sorted(glob.glob(os.path.join(d, "*_s[0-9]*.csv"))):
            if f.endswith(".strength.csv"):
                continue
            key, wall = read_key(f)
            probes = srf.read_probes(f)
            if probes is None or not key:
                print(f"skipped (truncated or no key): {f}", file=sys.stderr)
                continue
            N, seed, rate = int(key["grains"]), int(key["seed"]), float(key["strain_rate"])
            runs.append(dict(file=f, N=N, seed=seed, revision=key.get("campaign_revision"),
                             scale=float(key.get("strength_rate_scale", "1")), wall=wall))
            cv = srf.read_curves(f[:-4] + ".strength.csv")
            for phi, q in probes.items():
                k = (N, seed, phi)
                states.setdefault(k, []).append(q["pressure"])
                r = q["strength_rate"] / (REV8_FACTOR * rate)
                r = 2.0 ** round(math.log2(r)) if abs(math.log2(r) - round(math.log2(r))) < 1e-6 else r
                for rr, suffix, T, Tp, Y, Yp in ((r, "", q["tensile_uniaxial"], q["tensile_peak_passed"] == 1,
                                                  q["shear_peak"], q["shear_peak_passed"] == 1),
                                                 (r / 2, "-half", q["tensile_half"], q["tensile_half_passed"] == 1,
                                                  q["shear_half"], q["shear_half_passed"] == 1)):
                    te, tc = peak_strain(cv.get((phi, "tension" + suffix), []), T)
                    ye, yc = peak_strain(cv.get((phi, "shear" + suffix), []), Y)
                    yf = flow_stress(cv.get((phi, "shear" + suffix), []))
                    rec = dict(T=T, Tp=Tp, Te=te, Tcurve=tc, Y=Y, Yp=Yp, Ye=ye, Ycurve=yc, F=yf, Fp=yf == yf,
                               Fe=float("nan"), src=f)
                    P = pts.setdefault(k, {})
                    if rr in P:
                        for qq in ("T", "Y", "F"):
                            dups.append((N, seed, phi, rr, qq, P[rr][qq], rec[qq]))
                    else:
                        P[rr] = rec
    return pts, states, dups, runs


def fnum(v, star=False):
    if v != v:
        return "–"
    return ("%.0f" % v if abs(v) >= 10 else "%.3g" % v) + ("*" if star else "")


def rl(r):
    return "%g" % r if r >= 1 else "1/%g" % (1 / r)


def mean_sem(v):
    v = [x for x in v if x == x]
    if not v:
        return float("nan"), float("nan"), 0
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan"), 1
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, sd / math.sqrt(len(v)), len(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", action="append", required=True, help="a work directory of run files")
    ap.add_argument("--cpu", action="append", default=[], help="LABEL=FILE, a /usr/bin/time output of one run")
    ap.add_argument("--figure")
    ap.add_argument("--csv")
    ap.add_argument("--limit", type=float, default=0.3, help="the forks' strain limit (tables::strength_max_strain)")
    ap.add_argument("--criterion", type=float, default=0.05, help="the halving criterion (issue 10: 5 %%)")
    a = ap.parse_args()
    pts, states, dups, runs = collect(a.run)
    if not pts:
        sys.exit("no strength probes found in " + ", ".join(a.run))

    print("Runs read: " + "; ".join(f"{os.path.basename(os.path.dirname(x['file']))}/{os.path.basename(x['file'])} "
                                   f"(revision {x['revision']}, scale {x['scale']:g})" for x in runs) + "\n")
    # Controls: the same state forked by several builds.
    dp = [max(abs(p - v[0]) / abs(v[0]) for p in v) for v in states.values() if len(v) > 1]
    if dp:
        print(f"Same live state in several runs: {len(dp)} (N, seed, phi) states, largest relative difference of the "
              f"probe pressure {max(dp):.3g}")
    if dups:
        dd = [abs(b - x) / abs(x) if x else abs(b) for *_, x, b in dups]
        print(f"The same fork (N, seed, phi, rate) in two runs: {len(dups)} values, largest relative difference "
              f"{max(dd):.3g}\n")

    Ns = sorted({k[0] for k in pts})
    phis = sorted({k[2] for k in pts})
    rows = []
    for q, name in (("T", "tension T"), ("Y", "shear Y"), ("F", "shear flow stress Y_0.1 (mean over strain 0.08-0.12)")):
        print(f"\n#### {name} [Pa] per rate r (r = 1: campaign revision 8's fork, 2.5x the compression's rate; "
              f"* = a lower bound, peak not passed by the strain limit {a.limit:g}; (e) = the strain at the peak)\n")
        for N in Ns:
            keys = sorted((k for k in pts if k[0] == N), key=lambda k: (k[2], k[1]))
            rates = sorted({r for k in keys for r in pts[k]}, reverse=True)
            hdr = (f"| N = {N}: seed, φ | " + " | ".join(f"{q}({rl(r)}) (e)" for r in rates) +
                   " | ratio to the slowest | halving r → r/2 (< %.0f %%?) |" % (a.criterion * 100))
            print(hdr)
            print("|" + "---|" * (hdr.count("|") - 1))
            for k in keys:
                P = pts[k]
                slow = min(P)
                cells = [f"{k[1]}, {k[2]:g}"]
                for r in rates:
                    if r in P:
                        e = P[r][q + "e"]
                        cells.append(fnum(P[r][q], not P[r][q + "p"]) + (" (%.2f)" % e if e == e else ""))
                    else:
                        cells.append("–")
                cells.append(", ".join("%.2f" % (P[r][q] / P[slow][q]) if P[slow][q] > 0 else "–"
                                       for r in rates if r in P))
                ch = []
                for r in rates:
                    if r in P and r / 2 in P and P[r][q] > 0:
                        x = abs(P[r / 2][q] / P[r][q] - 1)
                        ok = x < a.criterion and P[r][q + "p"] and P[r / 2][q + "p"]
                        ch.append("%s: %.0f %% %s" % (rl(r), 100 * x, "**yes**" if ok else "no"))
                cells.append("; ".join(ch))
                print("| " + " | ".join(cells) + " |")
                for r in sorted(P):
                    nxt = P.get(r / 2)
                    rows.append(dict(N=N, seed=k[1], phi=k[2], quantity=q, rate=r, value=P[r][q],
                                     passed=int(P[r][q + "p"]), peak_strain=P[r][q + "e"],
                                     ratio_to_slowest=P[r][q] / P[slow][q] if P[slow][q] > 0 else float("nan"),
                                     halving=abs(nxt[q] / P[r][q] - 1) if nxt and P[r][q] > 0 else float("nan")))
            print()

    # Summary: halvings per rate that pass the criterion (both peaks passed and < criterion), all N.
    print("\nHalvings r → r/2 that meet the criterion (< %.0f %%, both peaks passed), per N:\n" % (a.criterion * 100))
    for q in ("T", "Y", "F"):
        for N in Ns:
            parts = []
            for r in sorted({x["rate"] for x in rows if x["N"] == N}, reverse=True):
                sel = [x for x in rows if x["N"] == N and x["quantity"] == q and x["rate"] == r and x["halving"] == x["halving"]]
                if not sel:
                    continue
                ok = 0
                for x in sel:
                    nxt = pts[(N, x["seed"], x["phi"])][r / 2]
                    ok += x["halving"] < a.criterion and x["passed"] and nxt[q + "p"]
                lb = sum(1 for x in sel if not x["passed"])
                parts.append(f"{rl(r)} → {rl(r / 2)}: {ok}/{len(sel)} (lower bounds at r: {lb})")
            if parts:
                print(f"* {q}, N = {N}: " + "; ".join(parts))

    # The strain of the peak against the fork's limit, per quantity, N, phi and rate.
    print("\n#### The strain at the peak against the strain limit %g: range over seeds, lower bounds / forks\n" % a.limit)
    print("| quantity, N, φ | " + " | ".join(f"r = {rl(r)}" for r in sorted({x["rate"] for x in rows}, reverse=True)) + " |")
    allr = sorted({x["rate"] for x in rows}, reverse=True)
    print("|" + "---|" * (len(allr) + 1))
    for q in ("T", "Y"):
        for N in Ns:
            for phi in phis:
                cells = [f"{q}, {N}, {phi:g}"]
                for r in allr:
                    sel = [x for x in rows if x["quantity"] == q and x["N"] == N and x["phi"] == phi and x["rate"] == r]
                    if not sel:
                        cells.append("–")
                        continue
                    e = [x["peak_strain"] for x in sel]
                    lb = sum(1 for x in sel if not x["passed"])
                    cells.append("%.2f–%.2f, %d/%d LB" % (min(e), max(e), lb, len(sel)))
                if any(c != "–" for c in cells[1:]):
                    print("| " + " | ".join(cells) + " |")

    # Size: per phi and rate, the seed mean for each N.
    print("\n#### Size: seed mean ± standard error [Pa] (seeds), ratio to the largest N's mean\n")
    common = sorted({r for k in pts for r in pts[k] if all(any(r in pts[kk] for kk in pts if kk[0] == N) for N in Ns)},
                    reverse=True)
    hdr = "| quantity, φ, r | " + " | ".join(f"N = {N}" for N in Ns) + " | " + \
          " | ".join(f"{N}/{Ns[-1]}" for N in Ns[:-1]) + " |"
    print(hdr)
    print("|" + "---|" * (hdr.count("|") - 1))
    size = {}
    for q in ("T", "Y", "F"):
        for phi in phis:
            for r in common:
                ms = []
                for N in Ns:
                    v = [pts[k][r][q] for k in pts if k[0] == N and k[2] == phi and r in pts[k]]
                    lb = sum(1 for k in pts if k[0] == N and k[2] == phi and r in pts[k] and not pts[k][r][q + "p"])
                    ms.append(mean_sem(v) + (lb,))
                    size[(q, phi, r, N)] = ms[-1]
                if all(m[2] == 0 for m in ms):
                    continue
                cells = [f"{q}, {phi:g}, {rl(r)}"]
                cells += [("%s ± %s (%d%s)" % (fnum(m), fnum(s), n, f", {lb} LB" if lb else "")) if n else "–"
                          for m, s, n, lb in ms]
                ref = ms[-1][0]
                cells += ["%.2f" % (m / ref) if n and ref == ref and ref > 0 else "–" for m, _, n, _ in ms[:-1]]
                print("| " + " | ".join(cells) + " |")

    # Pooled: the seed mean (the table's node) at r and r/2, its change and the change's standard error.
    print("\n#### Pooled over seeds: change of the seed mean on halving, mean(r/2)/mean(r) - 1 ± the standard "
          "error of the paired per-seed differences (seeds with both rates); **yes**: |change| and its error both < the "
          "criterion; unresolved: |change| < the criterion but its error is not\n")
    print("| quantity, N, φ | " + " | ".join(f"{rl(r)} → {rl(r / 2)}" for r in sorted({x["rate"] for x in rows},
                                                                                  reverse=True)) + " |")
    allrates = sorted({x["rate"] for x in rows}, reverse=True)
    print("|" + "---|" * (len(allrates) + 1))
    for q in ("T", "Y", "F"):
        for N in Ns:
            for phi in phis:
                cells, any_ = [f"{q}, {N}, {phi:g}"], False
                for r in allrates:
                    ks = [k for k in pts if k[0] == N and k[2] == phi and r in pts[k] and r / 2 in pts[k]
                          and pts[k][r][q] == pts[k][r][q] and pts[k][r / 2][q] == pts[k][r / 2][q]]
                    if len(ks) < 2:
                        cells.append("–")
                        continue
                    # paired: the same states forked at both rates, so the change's error is that of the
                    # per-seed differences
                    m1, _, n = mean_sem([pts[k][r][q] for k in ks])
                    md, sd, _ = mean_sem([pts[k][r / 2][q] - pts[k][r][q] for k in ks])
                    c, e = md / m1, sd / abs(m1)
                    lb = sum(1 for k in ks if not (pts[k][r][q + "p"] and pts[k][r / 2][q + "p"]))
                    verdict = ""
                    if abs(c) < a.criterion and not lb:
                        verdict = " **yes**" if e < a.criterion else " (unresolved)"
                    cells.append("%+.0f ± %.0f %% (%d%s)%s" % (100 * c, 100 * e, n, f", {lb} LB" if lb else "", verdict))
                    any_ = True
                if any_:
                    print("| " + " | ".join(cells) + " |")

    if a.cpu:
        print("\n#### CPU time per run (user + sys) [s]\n")
        print("| run | user + sys | wall |")
        print("|---|---|---|")
        for c in a.cpu:
            label, _, path = c.partition("=")
            txt = open(path).read()
            m = re.search(r"user ([\d.]+) sys ([\d.]+) wall ([\d.]+)", txt)
            if m:
                print(f"| {label} | {float(m.group(1)) + float(m.group(2)):.0f} | {float(m.group(3)):.0f} |")
            threads = os.path.splitext(path)[0] + ".threads"
            if os.path.exists(threads):
                # lines "epoch tid ticks" sampled from /proc/PID/task/TID/stat (utime + stime, 100 ticks/s): the
                # last sample of each worker thread (the ones that ran a seed: > 10 % of the total)
                last, first = {}, {}
                for line in open(threads):
                    t, tid, ticks = line.split()
                    first.setdefault(tid, int(t))
                    last[tid] = (int(t), int(ticks))
                tot = sum(v[1] for v in last.values())
                for tid, (t, ticks) in sorted(last.items(), key=lambda x: x[1][0]):
                    if ticks > 0.1 * tot:
                        print(f"| {label}, thread {tid} (one run; sampled every 5 s, last at +{t - first[tid]} s) | "
                              f"≥ {ticks / 100:.0f} | – |")

    if a.csv:
        with open(a.csv + ".tmp", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["grains", "seed", "phi", "quantity", "rate_factor_rev8", "value_Pa", "peak_passed",
                        "peak_strain", "ratio_to_slowest", "halving_change"])
            for x in rows:
                w.writerow([x["N"], x["seed"], x["phi"], x["quantity"], "%g" % x["rate"], "%.6g" % x["value"],
                            x["passed"], "%.4f" % x["peak_strain"], "%.4f" % x["ratio_to_slowest"],
                            "%.4f" % x["halving"]])
        os.replace(a.csv + ".tmp", a.csv)

    if a.figure:
        allr = sorted({r for k in pts for r in pts[k]})
        xr = (min(allr) / 1.5, max(allr) * 1.5)
        W, H, pw, ph = 260, 200, 190, 130
        body = []
        for j, phi in enumerate(phis):
            for i, (q, name) in enumerate((("T", "tension T [Pa]"), ("Y", "shear peak Y [Pa]"),
                                           ("F", "shear flow Y_0.1 [Pa]"))):
                series, vals = [], []
                for k in sorted(kk for kk in pts if kk[2] == phi):
                    P = pts[k]
                    p = [(r, P[r][q], P[r][q + "p"]) for r in sorted(P)]
                    vals += [y for _, y, _ in p]
                    series.append((f"N {k[0]} s{k[1]}", COLOURS.get(k[0], "black"), p, DASH.get(k[1], "")))
                yr = srf.nice_range(vals)
                srf.loglog_panel(body, 70 + j * W, 30 + i * H, pw, ph, f"{name}, φ {phi:g}", xr, yr, series,
                                 xlabel="fork rate factor r", ylabel=name if j == 0 else "", xticks=allr,
                                 yticks=srf.decade_ticks(*yr))
            # the size row: T and Y at r = 1 and 1/2 against N
        for j, phi in enumerate(phis):
            series, vals = [], []
            for q, colour in (("T", "#1f77b4"), ("F", "#d62728")):
                for r, dash in ((1.0, ""), (0.5, "5,3")):
                    p = [(N, size[(q, phi, r, N)][0], size[(q, phi, r, N)][3] == 0) for N in Ns
                         if (q, phi, r, N) in size and size[(q, phi, r, N)][2]]
                    vals += [y for _, y, _ in p]
                    series.append((f"{q} r {rl(r)}", colour, p, dash))
            if vals:
                yr = srf.nice_range(vals)
                srf.loglog_panel(body, 70 + j * W, 30 + 3 * H, pw, ph, f"seed means vs N, φ {phi:g}",
                                 (min(Ns) / 1.3, max(Ns) * 1.3), yr, series, xlabel="grains N",
                                 ylabel="T, Y [Pa]" if j == 0 else "", xticks=Ns, yticks=srf.decade_ticks(*yr))
        lx = 70 + len(phis) * W
        legend = [(f"N = {N}", COLOURS.get(N, "black"), "") for N in Ns] + \
                 [(f"seed {s}", "gray", DASH.get(s, "")) for s in sorted({k[1] for k in pts})]
        for k, (label, colour, dash) in enumerate(legend):
            ly = 44 + 14 * k
            body.append(f'<line x1="{lx}" y1="{ly - 4}" x2="{lx + 18}" y2="{ly - 4}" stroke="{colour}" '
                        f'stroke-width="1.5" {f"stroke-dasharray={chr(34)}{dash}{chr(34)}" if dash else ""}/>')
            body.append(f'<text x="{lx + 22}" y="{ly}">{label}</text>')
        ly = 30 + 3 * H + 14
        for k, (label, colour, dash) in enumerate([("T, r = 1", "#1f77b4", ""), ("T, r = 1/2", "#1f77b4", "5,3"),
                                                   ("Y_0.1, r = 1", "#d62728", ""), ("Y_0.1, r = 1/2", "#d62728", "5,3")]):
            body.append(f'<line x1="{lx}" y1="{ly + 14 * k - 4}" x2="{lx + 18}" y2="{ly + 14 * k - 4}" '
                        f'stroke="{colour}" stroke-width="1.5" {f"stroke-dasharray={chr(34)}{dash}{chr(34)}" if dash else ""}/>')
            body.append(f'<text x="{lx + 22}" y="{ly + 14 * k}">{label}</text>')
        body.append(f'<text x="10" y="{30 + 4 * H + 4}" font-size="10">r = 1: campaign revision 8\'s fork (2.5x the '
                    f'compression rate). Open circles: a lower bound (peak not passed by a strain of {a.limit:g}; '
                    f'size row: any seed a lower bound).</text>')
        write_svg(a.figure, lx + 110, 30 + 4 * H + 16, body)


if __name__ == "__main__":
    main()
