#!/usr/bin/env python3
"""The same command on the embedded engine and on LAMMPS with the DUSTCAKE package (pair_style dustcake)
agrees: every number of OUTDIR/embedded.json equals the one at the same place of OUTDIR/lammps.json to a
relative tolerance (absolute below `floor`), but for keys that name the run rather than its physics (paths,
wall times, the engine keys) and keys given with --skip. Exit 0 when they agree, 1 with the worst differences.

usage: seam_agree.py OUTDIR TOL [--floor F] [--skip key,key,...]
"""
import json
import math
import sys

RUN_KEYS = {"engine", "lammps_dir", "ranks", "parse_only", "not_mapped", "unavailable", "wall_seconds",
            "seconds", "elapsed_s", "output", "csv", "h5", "log", "dir", "input", "note", "model"}


def leaves(x, path=""):
    if isinstance(x, dict):
        for k, v in x.items():
            yield from leaves(v, f"{path}.{k}" if path else k)
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from leaves(v, f"{path}[{i}]")
    else:
        yield path, x


def main():
    args = sys.argv[1:]
    outdir, tol = args[0], float(args[1])
    floor, skip = 0.0, set()
    if "--floor" in args:
        floor = float(args[args.index("--floor") + 1])
    if "--skip" in args:
        skip = set(args[args.index("--skip") + 1].split(","))
    with open(f"{outdir}/embedded.json") as f:
        e = dict(leaves(json.load(f)))
    with open(f"{outdir}/lammps.json") as f:
        l = dict(leaves(json.load(f)))
    with open(f"{outdir}/lammps.json") as f:
        unavailable = set(json.load(f).get("unavailable", []))  # keys LAMMPS has no value for (null)
    bad, worst, compared = [], 0.0, 0

    def skipped(path):
        parts = [p.split("[")[0] for p in path.split(".")]
        return any(p in RUN_KEYS or p in skip or p in unavailable for p in parts)

    for path, ve in e.items():
        if skipped(path):
            continue
        if path not in l:
            bad.append(f"{path}: only on the embedded engine")
            continue
        vl = l[path]
        if isinstance(ve, str) and ve.startswith("/"):  # an output path (named after the variant)
            continue
        if isinstance(ve, bool) or isinstance(ve, str) or ve is None:
            if ve != vl:
                bad.append(f"{path}: {ve!r} (embedded) vs {vl!r} (lammps)")
            continue
        if not isinstance(vl, (int, float)) or isinstance(vl, bool):
            bad.append(f"{path}: {ve!r} (embedded) vs {vl!r} (lammps)")
            continue
        compared += 1
        if ve == vl or (math.isnan(ve) and math.isnan(vl)):
            continue
        d = abs(ve - vl) / max(abs(ve), abs(vl), floor) if max(abs(ve), abs(vl), floor) > 0 else 0.0
        worst = max(worst, d)
        if d > tol:
            bad.append(f"{path}: {ve!r} (embedded) vs {vl!r} (lammps), relative difference {d:.3g} > {tol:g}")
    print(f"{compared} numbers compared, largest relative difference {worst:.3g} (tolerance {tol:g})")
    if bad:
        print("\n".join(bad[:40]), flush=True)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
