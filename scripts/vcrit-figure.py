#!/usr/bin/env python3
"""The time-to-v_crit figure of docs/performance.md from a `dustcake_bench --json --vcrit --lammps` run.

    python3 scripts/vcrit-figure.py BENCH.json [docs/figures]

Writes <dir>/vcrit_dt.svg (v_crit(dt) / v_crit(finest) - 1 against n = T_min/dt, per model and engine, with the
tolerance band and each engine's converged step) and <dir>/vcrit_dt.json (the bench's `vcrit` rows, the figure's
data)."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from svgfig import write_svg  # noqa: E402


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else "docs/figures"
    with open(src) as f:
        rows = json.load(f).get("vcrit")
    if not rows:
        sys.exit(f"{src}: no 'vcrit' rows (run dustcake_bench with --vcrit)")
    tmp = os.path.join(out, "vcrit_dt.json.tmp")
    with open(tmp, "w") as f:
        json.dump({"source": "dustcake_bench --json --lammps (top-level key vcrit)", "vcrit": rows}, f, indent=1)
        f.write("\n")
    os.replace(tmp, os.path.join(out, "vcrit_dt.json"))

    W, H, L, R, T, B = 780, 420, 70, 300, 40, 50
    ns = sorted({p["n"] for r in rows for e in ("dustcake", "lammps") for p in r.get("vcrit_sequence_" + e, [])})
    xlo, xhi = math.log10(ns[0]) - 0.1, math.log10(ns[-1]) + 0.1
    ylo, yhi = -6.0, 6.0  # percent; values beyond are clipped at the frame and marked
    X = lambda n: L + (math.log10(n) - xlo) / (xhi - xlo) * (W - L - R)
    Y = lambda y: T + (yhi - min(max(y, ylo), yhi)) / (yhi - ylo) * (H - T - B)
    body = []
    tol = 100.0 * rows[0]["tolerance"]
    body.append(f'<rect x="{L}" y="{Y(tol):.1f}" width="{W - L - R}" height="{Y(-tol) - Y(tol):.1f}" fill="#e8f0e8"/>')
    body.append(f'<text x="{L + 4}" y="{Y(tol) - 3:.1f}" fill="#4a7a4a">±{tol:g} % of the finest step</text>')
    body.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="black"/>')
    for n in ns:
        body.append(f'<line x1="{X(n):.1f}" y1="{H - B}" x2="{X(n):.1f}" y2="{H - B + 4}" stroke="black"/>')
        body.append(f'<text x="{X(n):.1f}" y="{H - B + 16}" text-anchor="middle">{n}</text>')
    for y in range(int(ylo), int(yhi) + 1, 2):
        body.append(f'<line x1="{L - 4}" y1="{Y(y):.1f}" x2="{L}" y2="{Y(y):.1f}" stroke="black"/>')
        body.append(f'<text x="{L - 7}" y="{Y(y) + 4:.1f}" text-anchor="end">{y:+d}</text>')
    body.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">n = T_min / dt (steps per shortest '
                f'contact period)</text>')
    body.append(f'<text transform="translate(18 {(T + H - B) / 2}) rotate(-90)" text-anchor="middle">v_crit(dt) / '
                f'v_crit(finest) − 1 [%]</text>')
    body.append(f'<text x="{L}" y="{T - 14}">Two silica-pd08 grains (0.6 µm) head-on: v_crit against the step; ○ '
                f'= converged step</text>')
    styles = {("lammps-2021", "dustcake"): ("#1f5fbf", ""), ("lammps-2021", "lammps"): ("#c03020", ""),
              ("default", "dustcake"): ("#1f5fbf", "5,3"), ("default", "lammps"): ("#c03020", "5,3")}
    legend_y = T + 10
    for r in rows:
        for e in ("dustcake", "lammps"):
            seq = [p for p in r.get("vcrit_sequence_" + e, []) if p.get("rel_to_finest") is not None]
            if not seq:
                continue
            colour, dash = styles.get((r["model"], e), ("gray", ""))
            pts = " ".join(f"{X(p['n']):.1f},{Y(100 * p['rel_to_finest']):.1f}" for p in seq)
            da = f' stroke-dasharray="{dash}"' if dash else ""
            body.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="1.6"{da}/>')
            for p in seq:
                y = 100 * p["rel_to_finest"]
                body.append(f'<circle cx="{X(p["n"]):.1f}" cy="{Y(y):.1f}" r="2" fill="{colour}"/>')
                if y < ylo or y > yhi:
                    body.append(f'<text x="{X(p["n"]) + 6:.1f}" y="{Y(y) + (-6 if y < ylo else 14):.1f}" '
                                f'fill="{colour}">{y:+.1f} % (off scale)</text>')
            nc = r.get("n_converged_" + e)
            if nc is not None:
                c = next(p for p in seq if p["n"] == nc)
                body.append(f'<circle cx="{X(nc):.1f}" cy="{Y(100 * c["rel_to_finest"]):.1f}" r="5" fill="none" '
                            f'stroke="{colour}" stroke-width="2"/>')
            pair = r.get("lammps_pair_style") or ""
            label = f'{r["model"]}: ' + ("dustcake" if e == "dustcake" else f"LAMMPS (pair {pair})")
            x0 = W - R + 12
            body.append(f'<line x1="{x0}" y1="{legend_y}" x2="{x0 + 22}" y2="{legend_y}" stroke="{colour}" '
                        f'stroke-width="1.6"{da}/>')
            body.append(f'<text x="{x0 + 27}" y="{legend_y + 4}">{label}</text>')
            legend_y += 16
            if nc is not None:
                body.append(f'<text x="{x0 + 27}" y="{legend_y + 4}" fill="#555">converged at T_min/{nc}, '
                            f'{r["time_to_vcrit_" + e + "_s"]:.3g} s</text>')
                legend_y += 18
    write_svg(os.path.join(out, "vcrit_dt.svg"), W, H, body)


if __name__ == "__main__":
    main()
