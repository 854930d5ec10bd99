#!/usr/bin/env python3
"""Tests of table_engines_compare.py (label unit): the Student t quantiles against tabulated values, the null
bound, and the rule end to end on synthetic tables: B equal to A up to noise of the controls' size passes, B
shifted by 3x that noise fails on the null, B shifted by 10x the band fails on the Welch band too; with --draws, four draws within the null pass and four
shifted ones fail.

usage: table_engines_compare_test.py SCRIPT WORKDIR
"""
import importlib.util
import math
import os
import random
import subprocess
import sys

script, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
spec = importlib.util.spec_from_file_location("compare", script)
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)
        print("FAILED:", what)


# Tabulated two-sided 95 % (0.975) and one-sided 95 % quantiles.
for nu, q975, q95 in ((1, 12.706, 6.314), (2, 4.303, 2.920), (3, 3.182, 2.353), (10, 2.228, 1.812)):
    check(abs(m.t_quantile(0.975, nu) - q975) < 2e-3, f"t_0.975({nu}) = {m.t_quantile(0.975, nu)}, table {q975}")
    check(abs(m.t_quantile(0.95, nu) - q95) < 2e-3, f"t_0.95({nu}) = {m.t_quantile(0.95, nu)}, table {q95}")
check(abs(m.t_quantile(0.975, math.inf) - 1.95996) < 1e-3, "normal quantile")
# Null bound: equal values give that value; it grows with the scatter.
check(abs(m.null_bound([2.0, 2.0, 2.0], 0.95) - 2.0) < 1e-12, "null bound of equal controls")
check(m.null_bound([1.0, 2.0, 3.0], 0.95) > 3.0, "null bound above the largest of scattered controls")


def write(path, values, sigmas, seeds=2):
    with open(path, "w") as f:
        f.write("# seeds: " + " ".join(str(k + 1) for k in range(seeds)) + "\n")
        f.write("phi,q[1],q_sigma[1],q_flag\n")
        for k, (v, s) in enumerate(zip(values, sigmas)):
            f.write(f"{0.2 + 0.01 * k:.17g},{v:.17g},{s:.17g},0\n")


rng = random.Random(1)
n = 30
base = [3.0 + 0.02 * k for k in range(n)]
sig = [0.01] * n
noise = 0.01
write(f"{work}/A.csv", base, sig)
for j in range(4):
    write(f"{work}/C{j}.csv", [v + rng.gauss(0, noise) for v in base], sig)
write(f"{work}/B_ok.csv", [v + rng.gauss(0, noise) for v in base], sig)
write(f"{work}/B_shift.csv", [v + 3 * noise for v in base], sig)
write(f"{work}/B_far.csv", [v + 10 * 12.7 * 0.0142 for v in base], sig)
ctl = [f"{work}/C{j}.csv" for j in range(4)]


def rc(b, extra=()):
    return subprocess.run([sys.executable, script, f"{work}/A.csv", b, *extra], capture_output=True, text=True).returncode


check(rc(f"{work}/B_ok.csv", ["--control", *ctl]) == 0, "B within the null passes")
check(rc(f"{work}/B_shift.csv", ["--control", *ctl]) == 1, "B shifted by 3 noise fails on the null")
check(rc(f"{work}/B_shift.csv") == 0, "the same B passes the Welch band alone (two seeds: a weak test)")
check(rc(f"{work}/B_far.csv") == 1, "B shifted by 10 Welch half-widths fails the band")
check(rc(f"{work}/B_ok.csv", ["--control", ctl[0], ctl[1]]) == 2, "fewer than 3 controls: refused")
# --draws: more draws of B's ensemble. The geometric mean's bound narrows with k (prediction of a mean).
check(m.null_bound([1.0, 2.0, 3.0], 0.95, 4) < m.null_bound([1.0, 2.0, 3.0], 0.95, 1), "the bound of a mean of 4 is tighter")
for j in range(3):
    write(f"{work}/B_ok{j}.csv", [v + rng.gauss(0, noise) for v in base], sig)
    write(f"{work}/B_shift{j}.csv", [v + 3 * noise for v in base], sig)
ok_draws = [f"{work}/B_ok{j}.csv" for j in range(3)]
check(rc(f"{work}/B_ok.csv", ["--draws", *ok_draws, "--control", *ctl]) == 0, "four draws within the null pass")
check(rc(f"{work}/B_shift.csv", ["--draws", *[f"{work}/B_shift{j}.csv" for j in range(3)], "--control", *ctl]) == 1,
      "four shifted draws fail on the null")
check(rc(f"{work}/B_ok.csv", ["--draws", "--control", *ctl]) == 2, "--draws without a table: refused")
print("ok" if not fails else f"{len(fails)} failed")
sys.exit(1 if fails else 0)
