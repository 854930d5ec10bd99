#!/usr/bin/env python3
"""Node-by-node comparison of a table B (built with `--engine lammps`) against a table A (the embedded one) for
every quantity both carry with a sigma, at the nodes where both are measured or interpolated (flags 0, 1; the
node of B nearest to A's, the grids being data-dependent), with a null distribution from control tables C_j
(A's build with `--perturb j`: every initial coordinate moved by one ulp, round-off alone).

Per node: d = B - A against the combined band s = sqrt(sigma_A^2 + sigma_B^2), with the Welch-Satterthwaite
degrees of freedom nu = s^4 / (sigma_A^4 / nu_A + sigma_B^4 / nu_B), nu_X = (seeds of X) - 1 (conservative: the
tables' sigmas are standard errors over seeds; the coordination number's is pooled over bins, so its nominal
dof is larger), and the node is within when |d| <= t_{(1+level)/2}(nu) s (Student t; level 0.95).

Per comparison (A vs B, A vs each C_j) and quantity, three metrics:
  within  the fraction of nodes within their Welch band (expected >= level for independent tables; nodes are
          correlated along phi, so a single comparison scatters widely about it),
  rms_z   sqrt(mean((d/s)^2)),
  rms_rel sqrt(mean((d/A)^2)) (independent of the sigmas).
The null of rms_z and rms_rel is the controls' values: B passes a metric when it lies below the one-sided
prediction bound exp(mean + t_level(m-1) sd sqrt(1 + 1/m)) of the controls' log metric (m >= 3 controls; a new
draw of the null lies below it with probability `level`).

--draws B2.csv ...: more draws of B's own ensemble (B's build again with `--perturb j`). One run of a chaotic
compaction is one draw; with k draws in all (B and these), B's metric is the geometric mean of the k draws' and
its bound the prediction bound of the mean of k new null draws, exp(mean + t_level(m-1) sd sqrt(1/k + 1/m)), so
a single tail draw of B neither fails nor passes the rule by itself. Each draw's `within` must hold.

Pass (exit 0) when, for every quantity compared, B's `within` >= --min-within (default 0.9) and, with controls,
B's rms_z and rms_rel lie below their null bounds; exit 1 otherwise; exit 2 on bad input.

usage: table_engines_compare.py A.csv B.csv [--draws B2.csv ...] [--control C1.csv C2.csv C3.csv ...] [--csv OUT]
                                [--min-within F]
                                [--level L]
"""
import csv
import math
import sys


def load(path):
    seeds = None
    lines = []
    for line in open(path):
        if line.startswith("#"):
            if line.startswith("# seeds:"):
                seeds = len(line.split(":", 1)[1].split())
            continue
        lines.append(line)
    rows = list(csv.reader(lines))
    head = rows[0]
    return head, [dict(zip(head, r)) for r in rows[1:]], seeds or 1


def column(head, name):
    for c in head:
        if c.split("[")[0] == name:
            return c
    return None


def t_cdf(x, nu):
    """P(T <= x) for Student t with nu > 0 degrees of freedom, x >= 0 (Simpson on the density)."""
    if math.isinf(nu):
        return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))
    c = math.exp(math.lgamma((nu + 1) / 2) - math.lgamma(nu / 2)) / math.sqrt(nu * math.pi)
    n = 400
    h = x / n
    s = 0.0
    for k in range(n + 1):
        t = k * h
        w = 1 if k in (0, n) else (4 if k % 2 else 2)
        s += w * (1 + t * t / nu) ** (-(nu + 1) / 2)
    return 0.5 + c * s * h / 3


_tq = {}


def t_quantile(p, nu):
    """x with P(T <= x) = p (p > 0.5)."""
    key = (round(p, 6), (round(nu, 2) if nu < 1e3 else math.inf) if not math.isinf(nu) else nu)
    if key in _tq:
        return _tq[key]
    lo, hi = 0.0, 1.0
    while t_cdf(hi, key[1]) < p:
        hi *= 2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if t_cdf(mid, key[1]) < p else (lo, mid)
    _tq[key] = 0.5 * (lo + hi)
    return _tq[key]


def nodes(A, B, ha, hb, q):
    ca, cb, sa, sb = column(ha, q), column(hb, q), column(ha, q + "_sigma"), column(hb, q + "_sigma")
    if not (ca and cb and sa and sb):
        return None
    out = []
    for ra in A:
        if ra.get(q + "_flag", "0") not in ("0", "1"):
            continue
        phi = float(ra["phi"])
        rb = min(B, key=lambda r: abs(float(r["phi"]) - phi))
        if abs(float(rb["phi"]) - phi) > 1e-9 or rb.get(q + "_flag", "0") not in ("0", "1"):
            continue
        out.append((phi, float(ra[ca]), float(ra[sa]), float(rb[cb]), float(rb[sb])))
    return out


def compare(A, B, ha, hb, nu_a, nu_b, q, level):
    ns = nodes(A, B, ha, hb, q)
    if not ns:
        return None
    rows, within, z2, r2 = [], 0, 0.0, 0.0
    for phi, va, ea, vb, eb in ns:
        d = vb - va
        s = math.hypot(ea, eb)
        if s > 0:
            nu = s ** 4 / (ea ** 4 / nu_a + eb ** 4 / nu_b)
            tq = t_quantile(0.5 * (1 + level), nu)
            z = abs(d) / s
        else:
            nu, tq, z = math.inf, t_quantile(0.5 * (1 + level), math.inf), (0.0 if d == 0 else math.inf)
        within += z <= tq
        z2 += z * z
        r2 += (d / va) ** 2 if va != 0 else (0.0 if d == 0 else math.inf)
        rows.append((phi, va, ea, vb, eb, z, nu, tq))
    n = len(ns)
    return {"n": n, "phi": (ns[0][0], ns[-1][0]), "within": within / n, "rms_z": math.sqrt(z2 / n),
            "rms_rel": math.sqrt(r2 / n), "max_z": max(r[5] for r in rows), "rows": rows}


def null_bound(values, level, k=1):
    """One-sided prediction bound of the geometric mean of k new draws from the log-normal null of `values` (>= 3)."""
    logs = [math.log(max(v, 1e-300)) for v in values]
    m = len(logs)
    mu = sum(logs) / m
    sd = math.sqrt(sum((x - mu) ** 2 for x in logs) / (m - 1))
    return math.exp(mu + t_quantile(level, m - 1) * sd * math.sqrt(1 / k + 1 / m))


def geometric_mean(values):
    return math.exp(sum(math.log(max(v, 1e-300)) for v in values) / len(values))


def listed(args, flag):
    """The file names after `flag` up to the next option."""
    out = []
    if flag in args:
        for x in args[args.index(flag) + 1:]:
            if x.startswith("--"):
                break
            out.append(x)
    return out


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        print(__doc__)
        return 2
    a_path, b_path = args[0], args[1]
    out = args[args.index("--csv") + 1] if "--csv" in args else None
    min_within = float(args[args.index("--min-within") + 1]) if "--min-within" in args else 0.9
    level = float(args[args.index("--level") + 1]) if "--level" in args else 0.95
    controls = listed(args, "--control")
    draws = listed(args, "--draws")
    if "--draws" in args and not draws:
        print("--draws: no table given; allowed: one or more CSV tables of B's build with --perturb j")
        return 2
    if "--control" in args:
        if len(controls) < 3:
            print(f"--control: {len(controls)} control table(s); allowed: >= 3 (a null distribution)")
            return 2
    ha, A, sa = load(a_path)
    hb, B, sb = load(b_path)
    C = [load(p) for p in controls]
    D = [load(p) for p in draws]
    names = [c.split("[")[0] for c in hb if c.split("[")[0] + "_sigma" in [x.split("[")[0] for x in hb]]
    ok, compared, csv_rows = True, 0, []
    for q in names:
        def against_a(tables, paths, what, tag, first):
            """Each table against A for quantity q (rows into the CSV as tag + number); None when one has no node."""
            out = []
            for j, (hx, X, sx) in enumerate(tables):
                rx = compare(A, X, ha, hx, max(sa - 1, 1), max(sx - 1, 1), q, level)
                if rx is None:
                    print(f"{q}: {what} {paths[j]} has no node in common with {a_path}")
                    return None
                out.append(rx)
                csv_rows.extend((q, f"{tag}{j + first}") + r for r in rx["rows"])
            return out

        res = compare(A, B, ha, hb, max(sa - 1, 1), max(sb - 1, 1), q, level)
        if res is None:
            continue
        compared += 1
        good = res["within"] >= min_within
        extra = against_a(D, draws, "draw", "B", 2)
        if extra is None:
            return 2
        good = good and all(e["within"] >= min_within for e in extra)
        k = 1 + len(extra)
        line = (f"{q}: {res['n']} nodes, phi {res['phi'][0]:.4g}..{res['phi'][1]:.4g}: within the Welch {level:g} "
                f"band {res['within']:.3f} (>= {min_within:g}), rms_z {res['rms_z']:.3g}, rms_rel {res['rms_rel']:.3g}, "
                f"max_z {res['max_z']:.3g}")
        for r in res["rows"]:
            csv_rows.append((q, "B") + r)
        if C:
            ctl = against_a(C, controls, "control", "C", 1)
            if ctl is None:
                return 2
            for metric in ("rms_z", "rms_rel"):
                vals = [c[metric] for c in ctl]
                bound = null_bound(vals, level, k)
                bvals = [res[metric]] + [e[metric] for e in extra]
                bm = geometric_mean(bvals)
                inside = bm <= bound
                good = good and inside
                what = (f"B {bm:.3g}" if k == 1 else
                        f"B (geometric mean of {k} draws: " + " ".join(f"{v:.3g}" for v in bvals) + f") {bm:.3g}")
                line += (f"\n    {metric}: {what}, controls " + " ".join(f"{v:.3g}" for v in vals) +
                         f", null bound {bound:.3g}: {'within' if inside else 'BEYOND'}")
            line += "\n    controls within the Welch band: " + " ".join(f"{c['within']:.3f}" for c in ctl)
        ok = ok and good
        print(line + f"\n    -> {'ok' if good else 'PARTED'}")
    if out:
        with open(out, "w") as f:
            f.write("quantity,table,phi,a,a_sigma,b,b_sigma,z_combined,welch_dof,t_quantile\n")
            for r in csv_rows:
                f.write(",".join(r[0:2] + tuple(f"{x:.17g}" for x in r[2:])) + "\n")
    if compared == 0:
        print("no quantity compared")
        return 1
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
