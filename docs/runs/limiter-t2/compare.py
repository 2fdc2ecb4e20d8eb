#!/usr/bin/env python3
"""The bounded-phi runs to t = 2 beside the committed paper runs (made before the limiter existed).

  python3 docs/runs/limiter-t2/compare.py            (from the repository root)

For paper-newtonian and paper-carreau: the phi range and the volume identity error of both runs
(summary.json), the flow front at every output time up to t = 2 (front.csv: the centre-line and the
wall position; their difference in elements of h = L/nx), and the wall arrivals by set up to each
output time (a particle has arrived once its centre is within one diameter of a wall, the rule of
`moldfill analyze`; particles that start there are not counted).
"""
import csv
import json
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
RUNS = HERE.parent
T_END = 2.0


def summary(d):
    return json.loads((d / "summary.json").read_text())


def front(d):
    with open(d / "front.csv") as f:
        return {round(float(r["t"]), 9): (float(r["front_x_center"]), float(r["front_x_wall"]))
                for r in csv.DictReader(f) if float(r["t"]) <= T_END + 1e-9}


def arrivals(d, height, radius):
    """{t: {set: number of particles arrived by t}} for the output times up to T_END."""
    first, arrived, out = {}, {}, {}
    with open(d / "particles.csv") as f:
        rows = [r for r in csv.DictReader(f) if float(r["t"]) <= T_END + 1e-9]
    rows.sort(key=lambda r: float(r["t"]))
    times = sorted({round(float(r["t"]), 9) for r in rows})
    for r in rows:
        t, pid, s, y = round(float(r["t"]), 9), int(r["id"]), int(r["set"]), float(r["y"])
        first.setdefault(pid, t)
        if pid in arrived or min(y, height - y) > 2 * radius:
            continue
        arrived[pid] = (t, s, first[pid] == t)
    for t in times:
        counts = {}
        for (ta, s, started) in arrived.values():
            if ta <= t and not started:
                counts[s] = counts.get(s, 0) + 1
        out[t] = counts
    return out


def main():
    worst_front, worst_count = 0.0, 0
    for case in [c for c in ("paper-newtonian", "paper-carreau") if (HERE / c / "summary.json").exists()]:
        old, new = RUNS / case, HERE / case
        so, sn = summary(old), summary(new)
        rc = sn["resolved_case"]
        h = rc["domain"]["length"] / rc["mesh"]["nx"]
        radius = rc["particles"]["radius"]
        print(f"## {case}  (h = {h:g}, R = {radius:g}; old: {so['git_commit']}, new: {sn['git_commit']})")
        for key in ("phi_min", "phi_max"):
            print(f"  {key:8s} old (to t = 8) {so[key]: .6g}   new (to t = 2) {sn[key]: .12g}")
        for s, label in ((so, "old (t = 8)"), (sn, "new (t = 2)")):
            err = s["final_fluid_volume"] - (s["expected_fluid_volume"] - s["fluid_lost"])
            print(f"  volume identity V - (V0 + Q t - fluid_lost), {label}: {err:.2e}")
        fo, fn = front(old), front(new)
        print("  t      centre old  new    d/h     wall old  new    d/h")
        for t in sorted(fn):
            if t not in fo:
                continue
            (co, wo), (cn, wn) = fo[t], fn[t]
            dc, dw = (cn - co) / h, (wn - wo) / h
            worst_front = max(worst_front, abs(dc), abs(dw))
            print(f"  {t:5.2f}  {co:9.4f} {cn:9.4f} {dc:+6.2f}   {wo:9.4f} {wn:9.4f} {dw:+6.2f}")
        ao = arrivals(old, rc["domain"]["height"], radius)
        an = arrivals(new, rc["domain"]["height"], radius)
        print("  wall arrivals by set up to t (old -> new):")
        for t in sorted(an):
            if t not in ao:
                continue
            sets = sorted(set(ao[t]) | set(an[t]))
            diffs = {s: an[t].get(s, 0) - ao[t].get(s, 0) for s in sets}
            worst_count = max([worst_count] + [abs(v) for v in diffs.values()])
            cells = "  ".join(f"set {s}: {ao[t].get(s, 0)} -> {an[t].get(s, 0)}" for s in sets)
            print(f"  {t:5.2f}  {cells if cells else '(none)'}")
        print()
    print(f"largest front change: {worst_front:.2f} elements; largest change of an arrival count: {worst_count}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
