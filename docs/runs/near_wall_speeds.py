#!/usr/bin/env python3
"""Near-wall particle motion of paper runs: median |u|, |v| and |omega| of the particle rows of
particles.csv whose wall gap (the smaller of y - R and H - y - R) lies in each band, over the
outputs up to a time, beyond the buffer zone (x > 1: the walls at rest).

    python3 docs/runs/near_wall_speeds.py [--until T] [--x-min X] [--radius R] [--height H] RUN_DIR ...

One table per run: the band of gaps (in R), the number of particle rows in it, and their median
|u|, |v| and |omega|. A disk locked to the wall row barely moves while it spins.
"""
import argparse
import csv
import statistics
import sys

BANDS = [(0.1, 0.2), (0.2, 0.3), (0.3, 0.5), (0.5, 1.0), (1.0, 2.0)]


def rows(path, until, x_min, radius, height):
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            t = float(r["t"])
            if t > until + 1e-9 or float(r["x"]) <= x_min:
                continue
            y = float(r["y"])
            gap = min(y - radius, height - y - radius) / radius
            yield gap, abs(float(r["u"])), abs(float(r["v"])), abs(float(r["omega"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--until", type=float, default=1e300)
    ap.add_argument("--x-min", type=float, default=1.0, help="only particles beyond (buffer_length)")
    ap.add_argument("--radius", type=float, default=0.025)
    ap.add_argument("--height", type=float, default=1.0)
    a = ap.parse_args()
    for run in a.runs:
        data = list(rows(f"{run}/particles.csv", a.until, a.x_min, a.radius, a.height))
        print(f"{run} (outputs up to t = {a.until:g})" if a.until < 1e300 else run)
        print(f"  {'gap / R':>10} {'rows':>6} {'median |u|':>11} {'median |v|':>11} {'median |omega|':>15}")
        for lo, hi in BANDS:
            sel = [d for d in data if lo <= d[0] < hi]
            if not sel:
                print(f"  {lo:4.1f}-{hi:<5.1f} {0:6d}")
                continue
            med = [statistics.median(d[k] for d in sel) for k in (1, 2, 3)]
            print(f"  {lo:4.1f}-{hi:<5.1f} {len(sel):6d} {med[0]:11.4f} {med[1]:11.4f} {med[2]:15.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
