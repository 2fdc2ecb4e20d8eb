#!/usr/bin/env python3
"""The fixed configuration of reference (d): 30 disks of R = 0.025 in the unit periodic cell,
drawn once by rejection sampling with Python's Mersenne Twister, seed 18; every gap (disk-disk,
disk-wall, disk-periodic side) is at least 0.5 R. Writes config_d.txt: N, then "x y" per disk."""
import math
import random

R, N, GAP = 0.025, 30, 0.5
rng = random.Random(18)
lo, hi = R * (1 + GAP), 1 - R * (1 + GAP)
disks = []
while len(disks) < N:
    x, y = rng.uniform(lo, hi), rng.uniform(lo, hi)
    if all(math.hypot(x - a, y - b) >= R * (2 + GAP) for a, b in disks):
        disks.append((x, y))
with open("config_d.txt", "w") as f:
    f.write(f"{N}\n")
    for x, y in disks:
        f.write(f"{x:.15f} {y:.15f}\n")
gw = min(min(y - R, 1 - y - R) for _, y in disks) / R
gp = min(math.hypot(a[0] - b[0], a[1] - b[1]) - 2 * R
         for i, a in enumerate(disks) for b in disks[i + 1:]) / R
print(f"{N} disks, area fraction {N * math.pi * R * R:.4f}, min wall gap {gw:.3f} R, "
      f"min pair gap {gp:.3f} R")
