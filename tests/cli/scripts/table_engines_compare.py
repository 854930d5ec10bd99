#!/usr/bin/env python3
"""Node-by-node comparison of a table built with `--engine lammps` (B) against the embedded one (A) for every
quantity both carry with a sigma, at the nodes where both are measured or interpolated (flags 0, 1), the node
of B nearest to A's (the grids are data-dependent and may part by round-off). Prints, per quantity, the
distance |B - A| in units of A's band (sigma_A: the seed scatter) and of the combined band
sqrt(sigma_A^2 + sigma_B^2), and writes the nodes as CSV (--csv FILE).

Pass (exit 0) when, for every quantity compared, at least --min-within (default 0.9) of the nodes lie within 2
sigma_A; exit 1 otherwise. With two seeds sigma_A is a two-sample scatter and nearly vanishes where the two seeds'
curves cross, hence a fraction, not every node: the same build on LAMMPS with 1 and with 2 ranks (round-off
alone) parts from itself beyond 2 sigma_A at 7 % of the nodes and beyond 3 combined sigmas at some
(docs/validation.md), so the combined band is reported, not required.

usage: table_engines_compare.py A.csv B.csv [--csv OUT] [--min-within F]
"""
import csv
import math
import sys


def load(path):
    rows = list(csv.reader(line for line in open(path) if not line.startswith("#")))
    head = rows[0]
    return head, [dict(zip(head, r)) for r in rows[1:]]


def column(head, name):
    for c in head:
        if c.split("[")[0] == name:
            return c
    return None


def main():
    args = sys.argv[1:]
    a_path, b_path = args[0], args[1]
    out = args[args.index("--csv") + 1] if "--csv" in args else None
    min_within = float(args[args.index("--min-within") + 1]) if "--min-within" in args else 0.9
    ha, A = load(a_path)
    hb, B = load(b_path)
    names = [c.split("[")[0] for c in hb if c.split("[")[0] + "_sigma" in [x.split("[")[0] for x in hb]]
    ok, rows, compared = True, [], 0
    for q in names:
        ca, cb, sa, sb = column(ha, q), column(hb, q), column(ha, q + "_sigma"), column(hb, q + "_sigma")
        if not (ca and cb and sa and sb):
            continue
        nodes = []
        for ra in A:
            if ra.get(q + "_flag", "0") not in ("0", "1"):
                continue
            phi = float(ra["phi"])
            rb = min(B, key=lambda r: abs(float(r["phi"]) - phi))
            if abs(float(rb["phi"]) - phi) > 1e-9 or rb.get(q + "_flag", "0") not in ("0", "1"):
                continue
            va, vb, ea, eb = float(ra[ca]), float(rb[cb]), float(ra[sa]), float(rb[sb])
            za = abs(vb - va) / ea if ea > 0 else (0.0 if vb == va else math.inf)
            zc = abs(vb - va) / math.hypot(ea, eb) if ea > 0 or eb > 0 else (0.0 if vb == va else math.inf)
            nodes.append((phi, va, ea, vb, eb, za, zc))
            rows.append((q, phi, va, ea, vb, eb, za, zc))
        if not nodes:
            continue
        compared += 1
        za = [n[5] for n in nodes]
        zc = [n[6] for n in nodes]
        w1, w2 = sum(z <= 1 for z in za), sum(z <= 2 for z in za)
        frac = w2 / len(nodes)
        good = frac >= min_within
        ok = ok and good
        print(f"{q}: {len(nodes)} nodes, phi {nodes[0][0]:.4g}..{nodes[-1][0]:.4g}: within 1 sigma_A {w1}, within 2 "
              f"sigma_A {w2} ({frac:.2f}), max |dB-A|/sigma_A {max(za):.3g}, max over the combined band "
              f"{max(zc):.3g}, median {sorted(za)[len(za) // 2]:.3g} sigma_A: {'ok' if good else 'PARTED'}")
    if out:
        with open(out, "w") as f:
            f.write("quantity,phi,a,a_sigma,b,b_sigma,z_a,z_combined\n")
            for r in rows:
                f.write(",".join(r[0:1] + tuple(f"{x:.17g}" for x in r[1:])) + "\n")
    if compared == 0:
        print("no quantity compared")
        return 1
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
