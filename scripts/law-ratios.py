#!/usr/bin/env python3
"""Ratio per phi of table quantities to the field's published laws, as one CSV for `dustcake plot`.

Usage: scripts/law-ratios.py [--dustcake build/bin/dustcake] [--phi 0.02,0.03,...] [--valid-only] [--law-range-only] -o OUT.csv
                             LABEL=TABLE.h5 ...

For every table (LABEL=path) it runs `dustcake table compare TABLE --json` for
  compressive_strength against kataoka2013 and tatsuuma2023, and
  tensile_strength against tatsuuma2019 (when the table has it),
and writes one row per (label, law, phi) with the table value, the law, the ratio and its 1-sigma, the reader's
flags (DUSTCAKE_FLAG_*), decoded: `bound` (1: the table value is a lower or upper bound, flags 16/32),
`in_valid_range` (0: outside the quantity's simulated range, flags 1/2), and whether phi lies inside the law's
stated range. The numbers are the reader's (`table compare`),
nothing is recomputed here. --valid-only keeps only the rows inside the table's simulated range, --law-range-only only those inside the law's
stated range (for plots). Rows whose law is infinite (Kataoka et al. 2013 above phi = 0.33) are left out.
"""
import argparse
import json
import math
import os
import subprocess
import sys

LAWS = [("compressive_strength", "kataoka2013"), ("compressive_strength", "tatsuuma2023"),
        ("tensile_strength", "tatsuuma2019")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dustcake", default="build/bin/dustcake")
    ap.add_argument("--phi", default="0.02,0.03,0.04,0.05,0.07,0.1,0.12,0.15,0.2,0.25,0.3,0.35,0.4,0.45,0.5,0.55,0.6")
    ap.add_argument("--valid-only", action="store_true", help="only phi inside the table's simulated range")
    ap.add_argument("--law-range-only", action="store_true", help="only phi inside the law's stated range")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("tables", nargs="+", help="LABEL=TABLE.h5")
    a = ap.parse_args()
    rows = []
    for spec in a.tables:
        if "=" not in spec:
            sys.exit(f"law-ratios.py: '{spec}' is not LABEL=TABLE")
        label, path = spec.split("=", 1)
        for quantity, law in LAWS:
            cmd = [a.dustcake, "table", "compare", path, "--law", law, "--quantity", quantity, "--phi", a.phi, "--json"]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                print(f"law-ratios.py: {label}: {law} on {quantity} skipped: {r.stderr.strip()}", file=sys.stderr)
                continue
            for block in json.loads(r.stdout):
                for row in block["rows"]:
                    law_v = row["law"]
                    if not isinstance(law_v, (int, float)) or not math.isfinite(law_v):
                        continue
                    fl = int(row["flags"])
                    if (a.valid_only and fl & (1 | 2)) or (a.law_range_only and not row["in_law_range"]):
                        continue
                    rows.append((label, law, quantity, row["phi"], row["table"], row["table_sigma"], law_v,
                                 row["ratio"], row["ratio_sigma"], fl, int(bool(fl & (16 | 32))),
                                 int(bool(row["in_law_range"])), int(not (fl & (1 | 2)))))
    with open(a.output + ".tmp", "w") as f:
        f.write("# " + " ".join(sys.argv) + "\n")
        f.write("table,law,quantity,phi,value,value_sigma,law_value,ratio,ratio_sigma,flags,bound,in_law_range,"
                "in_valid_range,series\n")
        for r in rows:
            f.write(",".join(str(x) for x in r) + f",{r[0]} / {r[1]}\n")
    os.replace(a.output + ".tmp", a.output)


if __name__ == "__main__":
    main()
