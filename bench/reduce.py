"""Reduces one benchmark run (log.csv + summary.json) to bench/results/NAME.{txt,json}, or
prints the table of all results (--table DIR) with the plain/optimized ratio per case."""
import csv
import glob
import json
import os
import statistics
import sys

STAGES = ["assembly", "analysis", "factorization", "solve", "concentration", "particles", "output", "thermal"]


def reduce(run_dir, rss_kb, name, command, load, out):
    rows = list(csv.DictReader(open(os.path.join(run_dir, "log.csv"))))
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    n_steps = round(summary["resolved_case"]["time"]["end"] / summary["resolved_case"]["time"]["dt"])
    # skip 2 warm-up steps and the extra solve at the end time (step == n_steps)
    measured = [r for r in rows if 2 <= int(r["step"]) < n_steps]
    sec = [float(r["seconds"]) for r in measured]
    picard = [int(r["picard_iterations"]) for r in measured]
    d = {
        "name": name,
        "command": command,
        "load_average": load,
        "measured_steps": len(sec),
        "median_s_per_step": statistics.median(sec),
        "max_s_per_step": max(sec),
        "median_stages": {"thermal": 0.0, **summary["seconds_per_step"]["median_stages"]},
        "picard_iterations_median": statistics.median(picard),
        "factorizations": summary["solver"]["factorizations"],
        "symbolic_analyses": summary.get("symbolic_analyses"),
        # summary.json adds the solver's worker process (--threads 2) to ours; /usr/bin/time sees
        # only the largest single process
        "peak_rss_mb": (summary["peak_memory_bytes"] / 2**20 if summary.get("peak_memory_bytes")
                        else int(rss_kb) / 1024),
        "peak_rss_mb_largest_process": int(rss_kb) / 1024,
        "n_particles": summary["n_particles"],
    }
    json.dump(d, open(out + ".json", "w"), indent=2)
    with open(out + ".txt", "w") as f:
        for k, v in d.items():
            f.write(f"{k}: {v}\n")


def table(results):
    runs = {}
    for p in sorted(glob.glob(os.path.join(results, "*.json"))):
        if os.path.basename(p) == "summary.json":
            continue
        d = json.load(open(p))
        runs[d["name"]] = d
    head = f"{'run':34} {'median':>8} {'max':>8} {'MB':>6} {'picard':>6} " + " ".join(
        f"{s[:8]:>8}" for s in STAGES[:5] + ["particles", "thermal"]) + "  load"
    lines = [head]
    for n, d in runs.items():
        m = d["median_stages"]
        lines.append(f"{n:34} {d['median_s_per_step']:8.3f} {d['max_s_per_step']:8.3f} {d['peak_rss_mb']:6.0f} "
                     f"{d['picard_iterations_median']:6g} " +
                     " ".join(f"{m.get(s, 0.0):8.3f}" for s in STAGES[:5] + ["particles", "thermal"]) +
                     f"  {d['load_average']}")
    lines.append("")
    for n, d in runs.items():
        if n.endswith("-optimized") and n[:-10] + "-plain" in runs:
            p = runs[n[:-10] + "-plain"]
            lines.append(f"{n[:-10]}: plain / optimized = {p['median_s_per_step'] / d['median_s_per_step']:.2f} "
                         f"(median s/step {p['median_s_per_step']:.3f} / {d['median_s_per_step']:.3f})")
    if "bench-450-optimized" in runs and "bench-450-thermal" in runs:
        t, i = runs["bench-450-thermal"], runs["bench-450-optimized"]
        lines.append(f"thermal / isothermal (bench-450, optimized) = {t['median_s_per_step'] / i['median_s_per_step']:.2f} "
                     f"(median s/step {t['median_s_per_step']:.3f} / {i['median_s_per_step']:.3f}; target <= 1.3)")
    if "bench-450-optimized" in runs and "bench-450-carreau-optimized" in runs:
        r = runs["bench-450-carreau-optimized"]["median_s_per_step"] / runs["bench-450-optimized"]["median_s_per_step"]
        lines.append(f"carreau / newtonian (optimized) = {r:.2f}")
        e = runs["bench-450-carreau-optimized"]["median_s_per_step"] - runs["bench-450-optimized"]["median_s_per_step"]
        lines.append(f"carreau extra over newtonian (optimized) = {e:.3f} s (target <= 0.15)")
    if "bench-450-optimized" in runs and "bench-450-walls-optimized" in runs:
        w, u = runs["bench-450-walls-optimized"], runs["bench-450-optimized"]
        lines.append(f"walls / uniform mesh (bench-450, optimized) = {w['median_s_per_step'] / u['median_s_per_step']:.2f}, "
                     f"memory {w['peak_rss_mb']:.0f} / {u['peak_rss_mb']:.0f} MB = {w['peak_rss_mb'] / u['peak_rss_mb']:.2f}")
    for mesh in ("400x40", "walls-400x82"):
        a, b = runs.get(f"scale-{mesh}-R0.025-900"), runs.get(f"scale-{mesh}-R0.025-450")
        if a and b:
            lines.append(f"900 / 450 particles ({mesh}) = {a['median_s_per_step'] / b['median_s_per_step']:.2f} (target <= 2)")
    print("\n".join(lines))
    json.dump(runs, open(os.path.join(results, "summary.json"), "w"), indent=2)


if __name__ == "__main__":
    if sys.argv[1] == "--table":
        table(sys.argv[2])
    else:
        reduce(*sys.argv[1:])
