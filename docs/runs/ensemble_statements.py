#!/usr/bin/env python3
"""The ensemble column of docs/paper-comparison.md: each of the paper's statements over seeds.

    python3 docs/runs/ensemble_statements.py docs/runs/ensembles/paper-newtonian \
        docs/runs/ensembles/paper-carreau [--neat N.json C.json]

--neat: for statement 8, the neat fluids' shear rate on the same mesh; each file is the
analysis.json of `moldfill analyze SEED_DIR --compare NEAT_DIR -o ANY_DIR` (its "compare" part
holds the neat run's shear_rate; a neat run alone has no particles to analyse).

Reads every finished seed's analysis.json (`moldfill analyze --ensemble DIR` writes them; a seed
counts when it has one) and pairs the two fluids by seed name (seed k of both: the same injection
and placement seeds). Each statement is decided by one test, named in its row:
  - a one-fluid statement by the one-sample t-test of the per-seed values against the stated
    level (0 for a sign, the chance level, ...);
  - a statement about shear-thinning by the paired t-test of the per-seed differences C-Y minus N.
The p-values are two-sided and Holm-corrected over the tests of the table (one family: the
statements). Verdict: "agree" when the corrected p < 0.05 with the paper's sign, "disagree" when it
is < 0.05 with the other sign, "undetermined" otherwise. "seeds to decide": the smallest number of
seeds at which the same test, at level 0.05 / m (m the tests of the table: the level Holm's
smallest p must meet), has power 0.8 if the true mean and SD were the observed ones (a prospective
power calculation with the noncentral t, integrated numerically here; ensemble.json's
seeds_for_power_80* are the same calculation by Boost.Math). Prints markdown rows.
"""
import json
import math
import sys
from pathlib import Path


# --- the Student t distribution (regularized incomplete beta by its continued fraction) --------
def _betacf(a, b, x):
    tiny, eps = 1e-300, 1e-15
    qab, qap, qam = a + b, a + 1, a - 1
    c, d = 1.0, 1 - qab * x / qap
    d = 1 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 500):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1 + aa * d
        d = 1 / (d if abs(d) > tiny else tiny)
        c = 1 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1 + aa * d
        d = 1 / (d if abs(d) > tiny else tiny)
        c = 1 + aa / c
        c = c if abs(c) > tiny else tiny
        de = d * c
        h *= de
        if abs(de - 1) < eps:
            break
    return h


def _ibeta(a, b, x):
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0
    lb = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1 - x)
    if x < (a + 1) / (a + b + 2):
        return math.exp(lb) * _betacf(a, b, x) / a
    return 1 - math.exp(lb) * _betacf(b, a, 1 - x) / b


def t_cdf(t, nu):
    p = 0.5 * _ibeta(nu / 2, 0.5, nu / (nu + t * t))
    return 1 - p if t > 0 else p


def t_quantile(q, nu):
    lo, hi = -1e3, 1e3
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, nu) < q:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def mean_sd(x):
    n = len(x)
    m = sum(x) / n
    sd = math.sqrt(sum((v - m) ** 2 for v in x) / (n - 1)) if n > 1 else float("nan")
    return m, sd


def t_test(x, level=0.0):
    """One-sample two-sided t-test of mean(x) = level: n, mean, sd, 95 % interval, p."""
    n = len(x)
    m, sd = mean_sd(x) if n else (float("nan"), float("nan"))
    if n < 2 or not sd > 0:
        return n, m, sd, (float("nan"), float("nan")), float("nan")
    half = t_quantile(0.975, n - 1) * sd / math.sqrt(n)
    t = (m - level) / (sd / math.sqrt(n))
    return n, m, sd, (m - half, m + half), 2 * t_cdf(-abs(t), n - 1)


def _phi(z):
    return 0.5 * math.erfc(-z / math.sqrt(2))


def t_test_power(effect, n, alpha):
    """Power of the two-sided one-sample t-test at level alpha with n observations against a true
    mean of `effect` SDs: P(|Z + lam| > tc S), lam = effect sqrt(n), S = sqrt(chi2_nu / nu),
    nu = n - 1, integrated over S's density by Simpson's rule (the noncentral t, as Boost's)."""
    nu = n - 1
    tc = t_quantile(1 - alpha / 2, nu)
    lam = abs(effect) * math.sqrt(n)
    w = 12 / math.sqrt(2 * nu)
    lo, hi, k = max(0.0, 1 - w), 1 + w + (8 if nu < 4 else 0), 4000
    c = math.log(2) + (nu / 2) * math.log(nu / 2) - math.lgamma(nu / 2)

    def f(s):
        if s <= 0:
            return 0.0
        dens = math.exp(c + (nu - 1) * math.log(s) - nu * s * s / 2)
        return dens * (1 - _phi(tc * s - lam) + _phi(-tc * s - lam))

    h = (hi - lo) / k
    tot = f(lo) + f(hi) + sum((4 if i % 2 else 2) * f(lo + i * h) for i in range(1, k))
    return tot * h / 3


def seeds_to_decide(effect, alpha, power=0.8, n_max=100000):
    """The smallest n >= 2 at which t_test_power reaches `power` (doubling, then bisection: the
    power grows with n); None when effect is 0/NaN or n would pass n_max."""
    if not effect or math.isnan(effect):
        return None
    enough = lambda n: t_test_power(effect, n, alpha) >= power
    lo, hi = 1, 2
    while not enough(hi):
        if hi >= n_max:
            return None
        lo, hi = hi, min(2 * hi, n_max)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if enough(mid) else (mid, hi)
    return hi


def holm(p):
    idx = sorted((i for i in range(len(p)) if not math.isnan(p[i])), key=lambda i: p[i])
    out, running, m = [float("nan")] * len(p), 0.0, len(idx)
    for j, i in enumerate(idx):
        running = max(running, min(1.0, (m - j) * p[i]))
        out[i] = running
    return out


# --- the findings of one seed's analysis.json ----------------------------------------------------
def at_time(j, t, key):
    for e in j["first_set_near_front"]["at"]:
        if abs(e["t"] - t) < 1e-9:
            return e[key] if e.get("reached", True) else None
    for tt, near, _total in j["first_set_near_front"]["series_t_near_total"]:
        if abs(tt - t) < 1e-9 and key == "n_near_front":
            return near
    return None


def per_set(rows, s, key):
    for e in rows:
        if e["set"] == s:
            return e.get(key)
    return None


def mean_band(j):
    w = j["wall_order"]["mean_band_width"]
    v = [w[k] for k in ("bottom", "top") if isinstance(w.get(k), (int, float))]
    return sum(v) / len(v) if v else None


def excess(block):
    return block["fraction_within_15deg_of_diagonal"] - block["chance_for_5deg_sampling"]["fraction_within_15deg"]


def ring_excess(block):
    return block["fraction_within_15deg_of_diagonal"] - block["chance"]["fraction_within_15deg"]


# (statement, what, fluid(s), getter, level, paper's sign: +1 the value exceeds the level / C-Y
#  exceeds N, -1 below), one test per row
ROWS = [
    ("1", "first-set particles within H behind the centre-line front at t = 3 (against half the set)",
     "each", lambda j: at_time(j, 3.0, "n_near_front"), 25, +1),
    ("2", "set-1 wall arrivals from the core by t = 8 (number)", "each",
     lambda j: per_set(j["wall_arrivals"]["per_set"], 1, "n_arrived"), 0, +1),
    ("3", "set-2 wall arrivals from the core by t = 8 (number)", "each",
     lambda j: per_set(j["wall_arrivals"]["per_set"], 2, "n_arrived"), 0, +1),
    ("4", "wall order: rank correlation of x with set, both walls, t = 8", "each",
     lambda j: j["wall_order"]["rank_correlation"]["both"], 0, +1),
    ("4", "P(set-k deposit downstream of set k+1), first contact (gap < R), mean over k (against 1/2)",
     "each", lambda j: j["threshold_free"]["deposit_overlap"]["first_contact_near"]["mean_p_downstream"],
     0.5, -1),
    ("5", "newer in the core: rank correlation of |y - H/2| with set, mean over sections", "each",
     lambda j: j["newer_in_core"]["mean_rank_correlation"], 0, -1),
    ("6", "first-set particles near the front at t = 7, C-Y minus N", "paired",
     lambda j: at_time(j, 7.0, "n_near_front"), 0, +1),
    ("6", "the same in the core (|y - H/2| < H/4), C-Y minus N", "paired",
     lambda j: at_time(j, 7.0, "n_near_front_core"), 0, +1),
    ("7", "mean near-wall band width (10-90 % of x, sets with >= 3), C-Y minus N", "paired", mean_band, 0, +1),
    ("7", "discordant pairs of the wall order, C-Y minus N", "paired",
     lambda j: j["wall_order"]["discordant_pair_fraction"], 0, +1),
    ("7", "deposit overlap P(set k downstream of k+1), first contact, C-Y minus N", "paired",
     lambda j: j["threshold_free"]["deposit_overlap"]["first_contact_near"]["mean_p_downstream"], 0, +1),
    ("10", "maxima of γ̇ on r = 1.5R within 15° of a diagonal, sheared regions, excess over chance (5° sampling)",
     "each", lambda j: excess(j["shear_rate"]["maxima_around_particles_high_shear"]), 0, +1),
    ("10", "the 4th-mode phase within 15° of a diagonal, sheared regions, excess over chance (1/3)", "each",
     lambda j: ring_excess(j["shear_rate"]["ring_phase_high_shear"]), 0, +1),
    ("11", "γ̇ 10th percentile over the fluid, C-Y minus N", "paired", lambda j: j["shear_rate"]["p10"], 0, -1),
]


def seeds(d):
    out = {}
    for a in sorted(Path(d).glob("seed-*/analysis.json")):
        if (a.parent / "summary.json").exists():
            out[a.parent.name] = json.loads(a.read_text())
    return out


def values(runs, get):
    out = {}
    for name, j in runs.items():
        try:
            v = get(j)
        except (KeyError, TypeError, ZeroDivisionError):
            v = None
        if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
            out[name] = float(v)
    return out


def fmt_ci(n, m, ci):
    if n == 0:
        return "n/a"
    if n < 2:
        return f"{m:.3g} (n 1)"
    return f"{m:.3g} [{ci[0]:.3g}, {ci[1]:.3g}] (n {n})"


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    newt, carr = seeds(argv[0]), seeds(argv[1])
    neat = None
    if "--neat" in argv:
        k = argv.index("--neat")
        neat = argv[k + 1:k + 3]
        if len(neat) != 2 or k < 2:
            sys.exit("--neat takes two analysis.json files (Newtonian, Carreau-Yasuda), after the two ensembles")
    rows = list(ROWS)
    if neat:  # statement 8: the shear-rate mean with particles against the neat fluid's (one run)
        for fluid, path in zip(("N", "C-Y"), neat):
            j = json.loads(Path(path).read_text())
            level = j.get("compare", j)["shear_rate"]["mean"]  # the neat run's, as a --compare run
            rows.append(("8", f"γ̇ mean over the fluid at t = 8 (against the neat run's {level:.3g})",
                         fluid, lambda j: j["shear_rate"]["mean"], level, +1))
    tests = []
    for st, what, kind, get, level, sign in rows:
        vn, vc = values(newt, get), values(carr, get)
        if kind == "paired":
            common = sorted(set(vn) & set(vc))
            x = [vc[s] - vn[s] for s in common]
            tests.append((st, what, kind, sign, level, [t_test(list(vn[s] for s in common)),
                                                       t_test(list(vc[s] for s in common))], t_test(x, level), x))
        else:
            per = {"N": vn, "C-Y": vc}
            for fluid in (("N", "C-Y") if kind == "each" else (kind,)):
                x = list(per[fluid].values())
                tests.append((st, f"{what} ({fluid})", kind, sign, level, None, t_test(x, level), x))
    m = sum(1 for t in tests if not math.isnan(t[6][4]))
    ph = holm([t[6][4] for t in tests])
    print(f"seeds with an analysis: N {len(newt)}, C-Y {len(carr)}; tests in the Holm family: {m}")
    print("| # | measure (test) | N | C-Y | C-Y − N | p (Holm) | verdict | seeds to decide |")
    print("|---|---|---|---|---|---|---|---|")
    for (st, what, kind, sign, level, pair, (n, mu, sd, ci, p), x), p_h in zip(tests, ph):
        if n >= 2 and sd == 0:
            verdict = f"no test: the same value in all {n} seeds"
        elif math.isnan(p_h):
            verdict = "undetermined (no test)"
        elif p_h < 0.05:
            verdict = "**agree**" if (mu - level) * sign > 0 else "**disagree**"
        else:
            verdict = "undetermined"
        need = seeds_to_decide((mu - level) / sd if n > 1 and sd > 0 else float("nan"), 0.05 / max(1, m))
        need_s = "–" if need is None else str(need)
        p_s = "–" if math.isnan(p) else f"{p:.2g} ({p_h:.2g})"
        if kind == "paired":
            cells = [fmt_ci(*pair[0][0:2], pair[0][3]), fmt_ci(*pair[1][0:2], pair[1][3]), fmt_ci(n, mu, ci)]
        else:
            c = fmt_ci(n, mu, ci)
            cells = [c, "", ""] if what.endswith("(N)") else ["", c, ""]
        test = "paired t" if kind == "paired" else ("one-sample t vs " + (f"{level:g}" if level else "0"))
        print(f"| {st} | {what}; {test} | {cells[0]} | {cells[1]} | {cells[2]} | {p_s} | {verdict} | {need_s} |")


if __name__ == "__main__":
    main(sys.argv[1:])
