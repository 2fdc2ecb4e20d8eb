#!/usr/bin/env python3
"""Collects results/*.txt (written by the .edp scripts) into references.json and prints the
convergence tables of README.md (markdown). For a quantity computed at levels 1, 2, 3 (mesh
refined by sqrt(2) per level) the reference is the finest value v3; its error estimate comes from
the observed convergence ratio rho = (v2 - v1) / (v3 - v2): |v3 - v2| / (rho - 1) (Richardson)
when rho >= 1.5, else max(|v3 - v2|, |v2 - v1|)."""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RES = os.path.join(HERE, "results")
LEVELS = (1, 2, 3)


def read(name):
    path = os.path.join(RES, name)
    if not os.path.exists(path):
        return None
    d = {}
    for line in open(path):
        k, _, v = line.strip().partition(" ")
        try:
            d[k] = float(v)
        except ValueError:
            d[k] = v
    return d


def levels(prefix):
    runs = [read(f"{prefix}_L{L}.txt") for L in LEVELS]
    return runs if all(runs) else None


def estimate(vals):
    v1, v2, v3 = vals
    d21, d32 = v2 - v1, v3 - v2
    rho = d21 / d32 if d32 != 0 else math.inf
    if d32 == 0:
        return v3, 0.0, v3, rho
    if rho >= 1.5:
        err = abs(d32) / (rho - 1)
        return v3, err, v3 + d32 / (rho - 1), rho
    return v3, max(abs(d32), abs(d21)), v3, rho


def quantity(runs, f):
    vals = [f(r) for r in runs]
    v, err, extrap, rho = estimate(vals)
    return {"value": v, "error": err, "extrapolated": extrap, "levels": vals,
            "ratio": rho if math.isfinite(rho) else None}


def mesh_info(runs):
    return [{"level": L, "triangles": int(r["triangles"]), "ndof": int(r["ndof"]),
             "h_disk_min": r["h_disk_min"]} for L, r in zip(LEVELS, runs)]


def fmt(q, digits=6):
    return f"{q['value']:.{digits}g} ± {q['error']:.1g}"


out = {
    "description": "2D Stokes (viscosity 1) body-fitted Taylor-Hood P2/P1 references for "
                   "particles near walls and near each other (tests/reference/bodyfitted).",
    "cell": {"length": 1, "height": 1, "periodic_x": True, "bottom": "no_slip",
             "top_velocity": [1, 0], "shear_rate": 1},
    "value_is": "finest level (3); error: estimated error of that value (see README.md)",
}
tables = []
version = None

# (a) single disk next to the bottom wall
wall = []
tables.append("| gap / R | y | level | triangles | U | V | ω |\n|---|---|---|---|---|---|---|")
for g in ("2", "1", "0.5", "0.25", "0.1", "19"):
    runs = levels(f"a_gap{g}")
    if not runs:
        continue
    version = runs[0]["freefem_version"]
    e = {"gap_over_R": float(g), "R": runs[0]["R"], "x": runs[0]["x0"], "y": runs[0]["y0"],
         "U": quantity(runs, lambda r: r["U0"]), "V": quantity(runs, lambda r: r["V0"]),
         "omega": quantity(runs, lambda r: r["omega0"]), "mesh": mesh_info(runs)}
    wall.append(e)
    lab = "mid" if g == "19" else g
    for L, r in zip(LEVELS, runs):
        tables.append(f"| {lab} | {r['y0']:.5g} | {L} | {int(r['triangles'])} | {r['U0']:.7f} | "
                      f"{r['V0']:.1e} | {r['omega0']:.7f} |")
    tables.append(f"| **{lab}** | | ref. | | **{fmt(e['U'])}** | | **{fmt(e['omega'])}** |")
out["single_disk_wall"] = [e for e in wall if e["gap_over_R"] < 5]
mid = [e for e in wall if e["gap_over_R"] >= 5]
if mid:
    out["single_disk_mid"] = mid[0]
tables.append("")

# (c) disk turned at omega = 1 at the centre, walls at rest
runs = levels("c")
if runs:
    R = runs[0]["R"]
    unb = -4 * math.pi * R * R
    q = quantity(runs, lambda r: r["K_2_2"])
    out["rotating_disk"] = {"R": R, "x": 0.5, "y": 0.5, "omega": 1, "torque": q,
                            "unbounded": unb, "confinement_correction": q["value"] / unb - 1,
                            "mesh": mesh_info(runs)}
    tables.append("| level | triangles | torque | torque / (−4πR²) − 1 |\n|---|---|---|---|")
    for L, r in zip(LEVELS, runs):
        tables.append(f"| {L} | {int(r['triangles'])} | {r['K_2_2']:.8f} | "
                      f"{r['K_2_2'] / unb - 1:.5f} |")
    tables.append(f"| ref. | | **{fmt(q, 7)}** | **{q['value'] / unb - 1:.5f}** |\n")

# (b) pair on the compressional axis
pair = []
hdr = "| gap / R | level | triangles | along | across | ω0 | ω1 |\n|---|---|---|---|---|---|---|"
rows = []
for g in ("0.5", "0.25", "0.1"):
    runs = levels(f"b_gap{g}")
    if not runs:
        continue
    e = {"gap_over_R": float(g), "R": runs[0]["R"],
         "disks": [[runs[0]["x0"], runs[0]["y0"]], [runs[0]["x1"], runs[0]["y1"]]],
         "rel_along": quantity(runs, lambda r: r["rel_along"]),
         "rel_across": quantity(runs, lambda r: r["rel_across"]),
         "rel_undisturbed": runs[0]["rel_undisturbed"],
         "omega": [quantity(runs, lambda r: r["omega0"]), quantity(runs, lambda r: r["omega1"])],
         "U": [[quantity(runs, lambda r, j=j, c=c: r[f"{c}{j}"]) for c in ("U", "V")]
               for j in (0, 1)],
         "mesh": mesh_info(runs)}
    pair.append(e)
    for L, r in zip(LEVELS, runs):
        rows.append(f"| {g} | {L} | {int(r['triangles'])} | {r['rel_along']:.7f} | "
                    f"{r['rel_across']:.7f} | {r['omega0']:.7f} | {r['omega1']:.7f} |")
    rows.append(f"| **{g}** | ref. | | **{fmt(e['rel_along'])}** | **{fmt(e['rel_across'])}** | "
                f"**{fmt(e['omega'][0])}** | **{fmt(e['omega'][1])}** |")
if pair:
    out["pair_compressional"] = pair
    tables += [hdr] + rows + [""]

# (d) many disks (with fewer than 3 levels: provisional, the finest level without an estimate)
runs = levels("d")
provisional = False
if not runs:
    runs = [r for r in (read(f"d_L{L}.txt") for L in LEVELS) if r]
    provisional = bool(runs)
    if provisional:
        def quantity(runs, f):
            vals = [f(r) for r in runs]
            return {"value": vals[-1], "error": None, "extrapolated": None, "levels": vals,
                    "ratio": None, "provisional": True}

        def fmt(q, digits=6):
            return f"{q['value']:.{digits}g} (level {len(q['levels'])}, not converged)"
if runs:
    n = int(runs[0]["nd"])
    disks = []
    for j in range(n):
        disks.append({"x": runs[0][f"x{j}"], "y": runs[0][f"y{j}"],
                      "U": quantity(runs, lambda r: r[f"U{j}"]),
                      "V": quantity(runs, lambda r: r[f"V{j}"]),
                      "omega": quantity(runs, lambda r: r[f"omega{j}"])})
    inc = quantity(runs, lambda r: r["tau_wall_free"] - 1)
    out["many_disks"] = {"R": runs[0]["R"], "n": n, "config": "config_d.txt (gen_config_d.py)",
                         "disks": disks,
                         "tau_wall_free": quantity(runs, lambda r: r["tau_wall_free"]),
                         "tau_wall_fixed": quantity(runs, lambda r: r["tau_wall_fixed"]),
                         "wall_stress_increment": inc, "mesh": mesh_info(runs)}
    dmax = [max(max(abs(r[f"{c}{j}"] - runs[-1][f"{c}{j}"]) for j in range(n))
                for c in ("U", "V", "omega")) for r in runs]
    tables.append("| level | triangles | τ_wall (free) − 1 | τ (disks held) − 1 | "
                  "max |ΔU|, |ΔV|, |Δω| to the finest |\n|---|---|---|---|---|")
    if provisional:
        out["many_disks"]["provisional"] = "levels " + ", ".join(str(L) for L in LEVELS[:len(runs)])
    for L, r, d in zip(LEVELS, runs, dmax):
        tables.append(f"| {L} | {int(r['triangles'])} | {r['tau_wall_free'] - 1:.7f} | "
                      f"{r['tau_wall_fixed'] - 1:.6f} | {d:.1e} |")
    tables.append(f"| ref. | | **{fmt(inc)}** | | |\n")

out["freefem_version"] = version
with open(os.path.join(HERE, "references.json"), "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
print("\n".join(tables))
