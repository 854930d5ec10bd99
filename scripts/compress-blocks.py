#!/usr/bin/env python3
"""Block statistics of a wall-compression CSV: blocks of N samples (default 40)."""
import csv, sys, statistics as st
f = sys.argv[1]; N = int(sys.argv[2]) if len(sys.argv) > 2 else 40
r = list(csv.DictReader(l for l in open(f) if not l.startswith('#')))
print("| height [µm] | φ | ⟨P_mean⟩ [Pa] | P_filt median / max [Pa] | growth hull / gyration | coordination |")
print("|---|---|---|---|---|---|")
for k in range(0, len(r), N):
    b = r[k:k+N]
    g = lambda c: [float(d[c]) for d in b]
    print(f"| {st.mean(g('height_m'))*1e6:.1f} | {st.mean(g('filling_factor')):.3f} | {st.mean(g('pressure_mean_Pa')):.0f} | "
          f"{st.median(g('pressure_Pa')):.0f} / {max(g('pressure_Pa')):.0f} | {st.mean(g('growth_hull')):.2f} / {st.mean(g('growth_gyration')):.2f} | {st.mean(g('coordination')):.2f} |")
