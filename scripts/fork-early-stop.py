#!/usr/bin/env python3
"""What an early stop of the strength forks would have measured (docs/performance.md "The table build").

For every fork curve in the *.strength.csv files of the given table-build work directories: the campaign's peak
(the largest S from min_strain on, the fork run to its max_strain) against the peak an early stop would keep (stop at
the first sample from min_strain on whose S is below FRACTION of the running maximum), and the strain fraction the
early stop would run. Usage: fork-early-stop.py [--fraction 0.5] [--min-strain 0.02] WORKDIR...
"""
import argparse, collections, csv, glob, os, sys

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument('--fraction', type=float, default=0.5)
ap.add_argument('--min-strain', type=float, default=0.02)
ap.add_argument('workdirs', nargs='+')
a = ap.parse_args()
for d in a.workdirs:
    rows = collections.defaultdict(list)
    files = sorted(glob.glob(os.path.join(d, '*.strength.csv')))
    if not files:
        sys.exit(f'fork-early-stop: no *.strength.csv in {d}')
    for f in files:
        seed = f.rsplit('_s', 1)[-1].split('.')[0]
        with open(f) as fh:
            for r in csv.reader(l for l in fh if not l.startswith('#')):
                if r[0] == 'phi':
                    continue
                rows[(seed, round(float(r[0]), 3), r[1])].append((float(r[3]), float(r[4])))
    n = same = 0
    run_fraction = []
    for k, c in sorted(rows.items()):
        if k[2].startswith('control'):
            continue
        c = [x for x in c if x[0] >= a.min_strain]
        if not c:
            continue
        full = max(s for _, s in c)
        m, stop = -1e300, None
        for e, s in c:
            m = max(m, s)
            if s < a.fraction * m:
                stop = e
                break
        early = full if stop is None else m
        stop = c[-1][0] if stop is None else stop
        n += 1
        same += early == full
        run_fraction.append(stop / c[-1][0])
        if early != full:
            print(f'  {d}: seed {k[0]} phi {k[1]} {k[2]}: early/full peak {early / full:.3f}, stopped at strain {stop:.3f}')
    print(f'{d}: {n} fork curves; early peak == full peak in {same}; mean strain fraction run '
          f'{sum(run_fraction) / len(run_fraction):.2f}')
