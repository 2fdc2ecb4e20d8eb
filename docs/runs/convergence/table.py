#!/usr/bin/env python3
"""Convergence table of the paper's findings (docs/paper-comparison.md).

    python3 docs/runs/convergence/table.py BASE_ANALYSIS.json NAME=ANALYSIS.json ...

Each ANALYSIS.json is `moldfill analyze OUTDIR --at T` of one rerun (the base run analysed at the
same T); prints a markdown table with one column per run and the change from the base.
"""
import json
import sys


def get(j, *path):
    for p in path:
        if j is None:
            return None
        if isinstance(p, int):
            j = j[p] if isinstance(j, list) and p < len(j) else None
        else:
            j = j.get(p) if isinstance(j, dict) else None
    return j


def near_front(j, t):
    for e in get(j, "first_set_near_front", "at") or []:
        if abs(e["t"] - t) < 1e-9 and e.get("reached"):
            return e["n_near_front"]
    return None


def set1_arrivals(j):
    for s in get(j, "wall_arrivals", "per_set") or []:
        if s["set"] == 1:
            return s
    return {}


def front_at(j, t):
    for e in get(j, "first_set_near_front", "at") or []:
        if abs(e["t"] - t) < 1e-9 and e.get("reached"):
            return e["front_x_center"]
    return None


ROWS = [
    ("centre-line front x, t = 4", lambda j: front_at(j, 4), "{:.3f}"),
    ("first set within H behind the front, t = 3", lambda j: near_front(j, 3), "{:d}"),
    ("first set within H behind the front, t = 4", lambda j: near_front(j, 4), "{:d}"),
    ("set-1 particles arrived at a wall from the core", lambda j: set1_arrivals(j).get("n_arrived"), "{:d}"),
    ("set-1 median arrival time after injection", lambda j: set1_arrivals(j).get("median_time_after_injection"), "{:.3g}"),
    ("set-1 median arrival x", lambda j: set1_arrivals(j).get("median_x"), "{:.3g}"),
    ("near-wall deposits past the buffer (bottom + top)",
     lambda j: (get(j, "wall_order", "n_near_wall", "bottom") or 0) + (get(j, "wall_order", "n_near_wall", "top") or 0), "{:d}"),
    ("wall order, rank correlation (both walls)", lambda j: get(j, "wall_order", "rank_correlation", "both"), "{:+.3f}"),
    ("newer in the core, mean rank correlation", lambda j: get(j, "newer_in_core", "mean_rank_correlation"), "{:+.3f}"),
    ("sections with a negative correlation / used",
     lambda j: "{}/{}".format(get(j, "newer_in_core", "n_slices_negative"), get(j, "newer_in_core", "n_slices_used")), "{}"),
    # shear rate of the run's final state (t = 4 for the reruns; n/a for a base run analysed at an
    # earlier time than its end)
    ("γ̇ mean / median in the fluid (with particles)",
     lambda j: None if shear(j, "mean") is None else "{:.2f} / {:.2f}".format(shear(j, "mean"), shear(j, "p50")),
     "{}"),
    ("γ̇ maxima within 15° of ±45°/±135°, low-shear particles",
     lambda j: shear(j, "maxima_around_particles", "fraction_within_15deg_of_diagonal"), "{:.0%}"),
    ("γ̇ maxima within 15° of ±45°/±135°, sheared particles",
     lambda j: shear(j, "maxima_around_particles_high_shear", "fraction_within_15deg_of_diagonal"), "{:.0%}"),
]


def shear(j, *path):
    """A shear-rate statistic, only when it is of the analysis time (the state at a run's end)."""
    t = get(j, "shear_rate", "t")
    if t is None or abs(t - (j.get("analysis_time") or 0)) > 1e-9:
        return None
    return get(j, "shear_rate", *path)


def fmt(v, f):
    if v is None:
        return "n/a"
    try:
        return f.format(v)
    except (ValueError, TypeError):
        return str(v)


def main():
    runs = [("base", json.load(open(sys.argv[1])))]
    for a in sys.argv[2:]:
        name, path = a.split("=", 1)
        runs.append((name, json.load(open(path))))
    print("| finding (t = {:g}) | ".format(runs[0][1].get("analysis_time", 0)) + " | ".join(n for n, _ in runs) + " |")
    print("|---|" + "---|" * len(runs))
    for label, f, spec in ROWS:
        print("| " + label + " | " + " | ".join(fmt(f(j), spec) for _, j in runs) + " |")


if __name__ == "__main__":
    main()
