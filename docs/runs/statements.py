#!/usr/bin/env python3
"""The numbers of the statement-by-statement table of docs/paper-comparison.md.

    python3 docs/runs/statements.py docs/runs/paper-newtonian/analysis.json \
        docs/runs/paper-carreau/analysis.json

Each file is `moldfill analyze OUTDIR --compare NEAT_OUTDIR` of one particle run at t = 8 (the
neat run gives the without-particles shear rate). Prints one line per measured quantity with the
value of each run, in the order of the table's rows.
"""
import json
import sys


def near_front_series(j, t):
    for tt, near, _total in j["first_set_near_front"]["series_t_near_total"]:
        if abs(tt - t) < 1e-9:
            return near
    return None


def arrivals(j, s):
    for e in j["wall_arrivals"]["per_set"]:
        if e["set"] == s:
            from_core = e["n_particles"] - e["n_started_near_wall"]
            return (f"{e['first_time_after_injection']:.3g} / {e['median_time_after_injection']:.3g}, "
                    f"{e['n_arrived']} of {from_core}")
    return "n/a"


def band(j, s, wall):
    for b in j["wall_order"]["bands"]:
        if b["set"] == s and b["wall"] == wall:
            return f"x {b['x_p10']:.2f}–{b['x_p90']:.2f} (width {b['width']:.2f}, n {b['n']})"
    return "n/a"


def maxima(m):
    if not m["n_maxima"]:
        return "n/a"
    return (f"{m['mean_distance_to_diagonal_deg']:.1f}°, {100 * m['fraction_within_15deg_of_diagonal']:.0f} % "
            f"({m['n_particles_used']} particles)")


def near_front_core(j, t):
    for e in j["first_set_near_front"]["at"]:
        if abs(e["t"] - t) < 1e-9 and e.get("reached") and "n_near_front_core" in e:
            return f"{e['n_near_front_core']} (all: {e['n_near_front']})"
    return "n/a"


def first_contact(j, s, level):
    tf = j.get("threshold_free")
    if not tf:
        return "n/a"
    for e in tf["first_wall_contacts"][level]["per_set"]:
        if e["set"] == s and e["n_events"]:
            return f"x {e['x_median']:.2f}, t {e['t_after_injection_median']:.3g} after injection, n {e['n_events']}"
    return "none"


def overlap(j, deposits):
    tf = j.get("threshold_free")
    if not tf or tf["deposit_overlap"][deposits]["mean_p_downstream"] is None:
        return "n/a"
    return f"{tf['deposit_overlap'][deposits]['mean_p_downstream']:.2f}"


def phase(sr, key):
    p = sr.get(key)
    if not p or not p["n_particles"]:
        return "n/a"
    return (f"{p['mean_distance_to_diagonal_deg']:.1f}°, {100 * p['fraction_within_15deg_of_diagonal']:.0f} % "
            f"(chance {100 * p['chance']['fraction_within_15deg']:.0f} %, {p['n_particles']} particles)")


def signed(v):
    return "n/a" if v is None else f"{v:+.2f}"


def rows(j):
    wo, sr, cmp = j["wall_order"], j["shear_rate"], j.get("compare", {}).get("shear_rate")
    rc = wo["rank_correlation"]
    ratio = j.get("shear_rate_ratio_to_compare", {})
    return [
        ("1 first set within H of the front, t = 3", near_front_series(j, 3)),
        ("2 set-1 arrivals: first / median after injection, number", arrivals(j, 1)),
        ("3 set-2 arrivals", arrivals(j, 2)),
        ("4 wall order rank corr. bottom / top / both",
         " / ".join(signed(rc[w]) for w in ("bottom", "top", "both"))),
        ("4 discordant pairs", f"{100 * wo['discordant_pair_fraction']:.1f} %"),
        ("4 set-1 band bottom", band(j, 1, "bottom")),
        ("4 set-1 band top", band(j, 1, "top")),
        ("4 set-2 band bottom", band(j, 2, "bottom")),
        ("4 set-2 band top", band(j, 2, "top")),
        ("4 near-wall deposits bottom / top (left out: started near a wall)",
         f"{wo['n_near_wall']['bottom']} / {wo['n_near_wall']['top']} ({wo['n_left_out_started_near_wall']})"),
        ("5 newer in the core: mean, negative / used",
         f"{j['newer_in_core']['mean_rank_correlation']:.2f}, "
         f"{j['newer_in_core']['n_slices_negative']}/{j['newer_in_core']['n_slices_used']}"),
        ("6 first set near the front t = 4, 5, 6, 7, 8",
         ", ".join(str(near_front_series(j, t)) for t in (4, 5, 6, 7, 8))),
        ("8 γ̇ mean / median with particles", f"{sr['mean']:.2f} / {sr['p50']:.2f}"),
        ("8 γ̇ mean / median without (compare)",
         f"{cmp['mean']:.2f} / {cmp['p50']:.2f}" if cmp else "n/a"),
        ("8 ratio mean / median",
         f"×{ratio['mean']:.2f} / ×{ratio['median']:.2f}" if ratio else "n/a"),
        ("9 γ̇ p99 with particles", f"{sr['p99']:.1f}"),
        ("10 maxima, sheared regions", maxima(sr["maxima_around_particles_high_shear"])),
        ("10 maxima, low-shear regions", maxima(sr["maxima_around_particles"])),
        ("11 γ̇ p10 with particles", f"{sr['p10']:.2f}"),
        # threshold-free measures (n/a in analyses made before them)
        ("1 first set near the front in the core |y - H/2| < H/4, t = 3", near_front_core(j, 3)),
        ("2 set-1 first wall contact (gap <= R): median x, t", first_contact(j, 1, "near")),
        ("3 set-2 first wall contact (gap <= R)", first_contact(j, 2, "near")),
        ("4 P(set k deposit downstream of set k+1), mean over k, deposits at t",
         overlap(j, "near_wall_at_analysis_time")),
        ("10 chance within 15° for the 5° sampling of the maxima",
         f"{100 * sr['maxima_around_particles']['chance_for_5deg_sampling']['fraction_within_15deg']:.1f} %"
         if "chance_for_5deg_sampling" in sr["maxima_around_particles"] else "n/a"),
        ("10 4th-mode phase, sheared regions", phase(sr, "ring_phase_high_shear")),
        ("10 4th-mode phase, low-shear regions", phase(sr, "ring_phase")),
    ]


def main(paths):
    runs = [json.load(open(p)) for p in paths]
    table = [rows(j) for j in runs]
    print(" | ".join(["quantity"] + [j["label"] for j in runs]))
    for i, (name, _) in enumerate(table[0]):
        print(" | ".join([name] + [str(t[i][1]) for t in table]))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
