#!/usr/bin/env python3
"""The per-phi rows of docs/validation.md "The shipped tables": every quantity of a table at the given filling
factors, through the reader (`dustcake table eval --json`), as one Markdown table. "ext." marks a value outside the
table's validated (simulated) range, held or capped; ">=" / "<=" a flagged lower / upper bound; "-" a quantity the
table does not carry.

usage: scripts/shipped-table-rows.py [--dustcake build/bin/dustcake] [--phi 0.05,0.1,...] TABLE.h5
"""
import argparse
import json
import subprocess
import sys

COLUMNS = [("compressive_strength", "Σ [Pa]"), ("tensile_strength", "T [Pa]"),
           ("tensile_strength_isotropic", "T_iso [Pa]"), ("shear_strength", "Y [Pa]"), ("bulk_modulus", "K [Pa]"),
           ("bulk_modulus_relaxed", "K_rel [Pa]"), ("shear_modulus", "G [Pa]"), ("sound_speed", "c_s [m/s]"),
           ("coordination_number", "C")]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dustcake", default="build/bin/dustcake")
    ap.add_argument("--phi", default="0.05,0.1,0.2,0.3,0.4,0.5,0.6")
    ap.add_argument("table")
    a = ap.parse_args()
    phis = [float(x) for x in a.phi.split(",")]
    print("| φ | " + " | ".join(h for _, h in COLUMNS) + " |")
    print("|---" * (len(COLUMNS) + 1) + "|")
    for phi in phis:
        cells = []
        for q, _ in COLUMNS:
            r = subprocess.run([a.dustcake, "table", "eval", a.table, "-q", q, "--phi", repr(phi), "--json"],
                               capture_output=True, text=True)
            if r.returncode != 0:
                if "invalid quantity" in r.stderr:
                    cells.append("-")
                    continue
                sys.exit(f"table eval {q} at {phi}: {r.stderr.strip()}")
            d = json.loads(r.stdout)
            notes = []
            if not d["in_valid_range"]:
                notes.append("ext.")
            if d["lower_bound"]:
                notes.append("≥")
            if d["upper_bound"]:
                notes.append("≤")
            cell = f"{d['value']:.3g} ± {d['sigma']:.2g}"
            cells.append(cell + (f" ({', '.join(notes)})" if notes else ""))
        print(f"| {phi:g} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
