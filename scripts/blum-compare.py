#!/usr/bin/env python3
"""Uniaxial (wall) compression curves against Blum & Schraepler 2004, as a ratio per phi (docs/validation.md,
"A laboratory-calibrated silica").

usage: scripts/blum-compare.py OUT.csv LABEL=compress.csv [LABEL=compress.csv ...]

Each compress.csv is the output of `dustcake compress CAKE --walls flat --pressure mean` (columns filling_factor,
pressure_mean_Pa). The samples are binned in phi (0.02 wide, from 0.15); per bin the median of the interval-mean
wall pressure. The law is the representation of the laboratory curve in tables::laws::blum_schraepler2004_uniaxial
(lib/dustcake/tables/laws.cpp; the same constants: Sigma = pm ((phi2 - phi1)/(phi2 - phi) - 1)^(Delta K),
pm = 5 kPa, phi1 = 0.15, phi2 = 0.34, Delta = 0.5, K = 2.302585, stated for phi 0.16 .. 0.33). Prints a Markdown
table of the ratio model/law per bin and writes OUT.csv (phi, Sigma_Pa, series) for `dustcake plot --group series`.
"""
import csv
import statistics
import sys

PM, PHI1, PHI2, DELTA, K = 5e3, 0.15, 0.34, 0.5, 2.302585
LAW_MIN, LAW_MAX = 0.16, 0.33


def law(phi):
    if phi >= PHI2:
        return float("inf")
    x = (PHI2 - PHI1) / (PHI2 - phi) - 1.0
    return PM * x ** (DELTA * K) if 0 < x else 0.0


def read(path):
    rows = []
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    for r in csv.DictReader(lines):
        rows.append((float(r["filling_factor"]), float(r["pressure_mean_Pa"])))
    return rows


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    out = argv[1]
    series = []
    for a in argv[2:]:
        label, path = a.split("=", 1)
        series.append((label, read(path)))
    edges = [0.15 + 0.02 * k for k in range(11)]
    table = {}
    plot_rows = []
    for label, rows in series:
        for lo, hi in zip(edges, edges[1:]):
            ps = [p for phi, p in rows if lo <= phi < hi]
            phis = [phi for phi, p in rows if lo <= phi < hi]
            if len(ps) < 3:
                continue
            phi = statistics.mean(phis)
            p = statistics.median(ps)
            table.setdefault(round(0.5 * (lo + hi), 3), {})[label] = (phi, p)
            if p > 0:
                plot_rows.append((phi, p, label))
    for lo, hi in zip(edges, edges[1:]):
        phi = 0.5 * (lo + hi)
        if LAW_MIN <= phi <= LAW_MAX:
            plot_rows.append((phi, law(phi), "Blum & Schraepler 2004 (law representation)"))
    labels = [l for l, _ in series]
    print("| phi bin | law [Pa] | " + " | ".join(f"{l} [Pa] | ratio" for l in labels) + " |")
    print("|---|---|" + "---|---|" * len(labels))
    for b in sorted(table):
        cells = []
        lawv = law(b)
        for l in labels:
            if l in table[b]:
                phi, p = table[b][l]
                r = p / law(phi) if 0 < law(phi) < float("inf") else float("nan")
                cells.append(f"{p:.3g} | " + (f"{r:.2f}" if r == r else "—"))
            else:
                cells.append("— | —")
        inside = LAW_MIN <= b <= LAW_MAX
        print(f"| {b - 0.01:.2f}-{b + 0.01:.2f} | {lawv:.3g}{'' if inside else ' (outside)'} | " + " | ".join(cells) + " |")
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["phi", "Sigma_Pa", "series"])
        for r in plot_rows:
            w.writerow([f"{r[0]:.6g}", f"{r[1]:.6g}", r[2]])


if __name__ == "__main__":
    main(sys.argv)
