#include "analysis/statements.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "analysis/statistics.h"

namespace moldfill::analysis::statements {

namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The finite number at a JSON pointer of j, or empty.
std::optional<double> number(const json& j, const std::string& pointer) {
  try {
    const json::json_pointer p(pointer);
    if (!j.contains(p)) return std::nullopt;
    const json& v = j.at(p);
    if (!v.is_number()) return std::nullopt;
    const double d = v.get<double>();
    return std::isfinite(d) ? std::optional<double>(d) : std::nullopt;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

/// first_set_near_front's `key` at time t: from its "at" entries (empty when the front had not
/// reached the time's position), else, for n_near_front and fraction, from its series [t, near,
/// total] (analyze's --at times are the "at" entries; the series has every output time).
std::optional<double> near_front_at(const json& j, double t, const std::string& key) {
  const json* nf = j.contains("first_set_near_front") ? &j["first_set_near_front"] : nullptr;
  if (!nf || !nf->is_object()) return std::nullopt;
  if (nf->contains("at") && (*nf)["at"].is_array())
    for (const auto& e : (*nf)["at"])
      if (e.is_object() && e.contains("t") && e["t"].is_number() &&
          std::abs(e["t"].get<double>() - t) < 1e-9) {
        if (e.contains("reached") && e["reached"].is_boolean() && !e["reached"].get<bool>())
          return std::nullopt;
        return number(e, "/" + key);
      }
  if ((key == "n_near_front" || key == "fraction") && nf->contains("series_t_near_total") &&
      (*nf)["series_t_near_total"].is_array())
    for (const auto& e : (*nf)["series_t_near_total"])
      if (e.is_array() && e.size() >= 3 && e[0].is_number() && std::abs(e[0].get<double>() - t) < 1e-9) {
        const auto near = number(e, "/1"), total = number(e, "/2");
        if (key == "n_near_front") return near;
        return near && total && *total > 0 ? std::optional<double>(*near / *total) : std::nullopt;
      }
  return std::nullopt;
}

/// `key` of set s's entry in the array at `pointer`.
std::optional<double> of_set(const json& j, const std::string& pointer, int s, const std::string& key) {
  try {
    const json::json_pointer p(pointer);
    if (!j.contains(p) || !j.at(p).is_array()) return std::nullopt;
    for (const auto& e : j.at(p))
      if (e.is_object() && e.contains("set") && e["set"].is_number_integer() && e["set"].get<int>() == s)
        return number(e, "/" + key);
  } catch (const json::exception&) {
  }
  return std::nullopt;
}

/// The mean of the bottom and top values at `pointer` (of those that exist).
std::optional<double> mean_of_walls(const json& j, const std::string& pointer) {
  double sum = 0;
  int n = 0;
  for (const char* w : {"/bottom", "/top"})
    if (const auto v = number(j, pointer + w)) sum += *v, ++n;
  return n ? std::optional<double>(sum / n) : std::nullopt;
}

/// a − b, when both exist.
std::optional<double> minus(const std::optional<double>& a, const std::optional<double>& b) {
  return a && b ? std::optional<double>(*a - *b) : std::nullopt;
}

std::function<std::optional<double>(const json&)> at(const std::string& pointer) {
  return [pointer](const json& j) { return number(j, pointer); };
}

json summary_json(const stats::Summary& s) {
  const auto n = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"n", s.n}, {"mean", n(s.mean)}, {"sd", n(s.sd)}, {"ci95", {n(s.ci_low), n(s.ci_high)}}};
}

/// One test of the table: its description and its values per seed.
struct Test {
  std::string statement, measure, test, fluid;
  double level = 0;
  int sign = +1;
  std::map<std::string, double> values;  // seed -> value (the difference for a paired test)
  std::optional<std::pair<stats::Summary, stats::Summary>> fluids;  // N, C-Y over the paired seeds
};

std::map<std::string, double> values_of(const std::vector<SeedAnalysis>& seeds, const Statement& s) {
  std::map<std::string, double> out;
  for (const auto& a : seeds)
    if (const auto v = s.value(a.analysis)) out[a.name] = *v;
  return out;
}

std::vector<double> column(const std::map<std::string, double>& m) {
  std::vector<double> v;
  for (const auto& [k, x] : m) v.push_back(x);
  return v;
}

std::string level_text(double level) { return level == 0 ? "0" : fmt::format("{:.4g}", level); }

/// A table cell's text: `|` escaped (|y - H/2| inside a cell).
std::string escape_bars(std::string text) {
  for (std::size_t i = 0; (i = text.find('|', i)) != std::string::npos; i += 2) text.replace(i, 1, "\\|");
  return text;
}

/// The per-seed differences of the paired rows, one row each, a column per seed (the union of the
/// rows' seeds in name order; "–" where a row lacks the seed); a paired row without values is left
/// out, and the whole table when none is left.
std::string paired_values_markdown(const json& table) {
  std::vector<const json*> paired;
  std::set<std::string> seeds;
  for (const auto& r : table["rows"])
    if (r.contains("newtonian") && r.contains("values") && r["values"].is_object() && !r["values"].empty()) {
      paired.push_back(&r);
      for (auto it = r["values"].begin(); it != r["values"].end(); ++it) seeds.insert(it.key());
    }
  if (paired.empty()) return {};
  std::string md =
      "\nper-seed differences C-Y − N of the paired rows (seeds paired by name):\n\n| # | measure |";
  std::string rule = "|---|---|";
  for (const std::string& name : seeds) md += " " + name + " |", rule += "---|";
  md += "\n" + rule + "\n";
  for (const json* r : paired) {
    md += fmt::format("| {} | {} |", (*r)["statement"].get<std::string>(),
                      escape_bars((*r)["measure"].get<std::string>()));
    for (const std::string& name : seeds) {
      const json& v = (*r)["values"];
      if (!v.contains(name) || !v[name].is_number()) {
        md += " – |";
        continue;
      }
      const double x = v[name].get<double>();
      md += x == 0 ? std::string(" 0 |") : fmt::format(" {:+.3g} |", x);
    }
    md += "\n";
  }
  return md;
}

}  // namespace

const std::vector<Statement>& paper_statements() {
  using K = Kind;
  static const std::vector<Statement> table = {
      {"1", "fraction of the first set within H behind the centre-line front at t = 3 (against 1/2)",
       K::each_fluid, [](const json& j) { return near_front_at(j, 3.0, "fraction"); }, 0.5, +1},
      {"2", "set-1 wall arrivals from the core by the analysis time (number)", K::each_fluid,
       [](const json& j) { return of_set(j, "/wall_arrivals/per_set", 1, "n_arrived"); }, 0, +1},
      {"3", "set-2 wall arrivals from the core by the analysis time (number)", K::each_fluid,
       [](const json& j) { return of_set(j, "/wall_arrivals/per_set", 2, "n_arrived"); }, 0, +1},
      {"4", "wall order: rank correlation of x with set, both walls", K::each_fluid,
       at("/wall_order/rank_correlation/both"), 0, +1},
      {"4", "P(set-k deposit downstream of set k+1), first contact (gap <= R), mean over k (against 1/2)",
       K::each_fluid, at("/threshold_free/deposit_overlap/first_contact_near/mean_p_downstream"), 0.5, -1},
      {"5", "newer in the core: rank correlation of |y - H/2| with set, mean over sections", K::each_fluid,
       at("/newer_in_core/mean_rank_correlation"), 0, -1},
      {"6", "first-set particles near the front at t = 7, C-Y minus N", K::paired,
       [](const json& j) { return near_front_at(j, 7.0, "n_near_front"); }, 0, +1},
      {"6", "the same in the core (|y - H/2| < H/4), C-Y minus N", K::paired,
       [](const json& j) { return near_front_at(j, 7.0, "n_near_front_core"); }, 0, +1},
      {"7", "mean near-wall band width (10-90 % of x, sets with >= 3), C-Y minus N", K::paired,
       [](const json& j) { return mean_of_walls(j, "/wall_order/mean_band_width"); }, 0, +1},
      {"7", "discordant pairs of the wall order, C-Y minus N", K::paired,
       at("/wall_order/discordant_pair_fraction"), 0, +1},
      {"7", "deposit overlap P(set k downstream of k+1), first contact (gap <= R), C-Y minus N", K::paired,
       at("/threshold_free/deposit_overlap/first_contact_near/mean_p_downstream"), 0, +1},
      {"10",
       "maxima of γ̇ on r = 1.5R within 15° of a diagonal, sheared regions, excess over chance (5° sampling)",
       K::each_fluid,
       [](const json& j) {
         return minus(
             number(j, "/shear_rate/maxima_around_particles_high_shear/fraction_within_15deg_of_diagonal"),
             number(j,
                    "/shear_rate/maxima_around_particles_high_shear/chance_for_5deg_sampling/"
                    "fraction_within_15deg"));
       },
       0, +1},
      {"10", "the 4th-mode phase within 15° of a diagonal, sheared regions, excess over chance (1/3)",
       K::each_fluid,
       [](const json& j) {
         return minus(number(j, "/shear_rate/ring_phase_high_shear/fraction_within_15deg_of_diagonal"),
                      number(j, "/shear_rate/ring_phase_high_shear/chance/fraction_within_15deg"));
       },
       0, +1},
      {"11", "γ̇ 10th percentile over the fluid, C-Y minus N", K::paired, at("/shear_rate/p10"), 0, -1},
  };
  return table;
}

json statements_table(const std::vector<SeedAnalysis>& newtonian,
                      const std::vector<SeedAnalysis>& carreau_yasuda, const NeatLevels& neat, double alpha,
                      double power) {
  std::vector<Statement> rows = paper_statements();
  // statement 8: the shear-rate mean with particles against the neat fluid's, one fluid each
  const Statement eight{
      "8", "γ̇ mean over the fluid (against the neat run's)", Kind::each_fluid, at("/shear_rate/mean"), 0, +1};
  std::vector<Test> tests;
  const auto one_fluid = [&](const Statement& s, const std::vector<SeedAnalysis>& seeds, const char* fluid,
                             double level) {
    Test t{s.id, s.measure, "one-sample t vs " + level_text(level), fluid, level, s.sign, values_of(seeds, s),
           {}};
    tests.push_back(std::move(t));
  };
  for (const auto& s : rows) {
    if (s.kind == Kind::each_fluid) {
      one_fluid(s, newtonian, "N", s.level);
      one_fluid(s, carreau_yasuda, "C-Y", s.level);
      continue;
    }
    const auto vn = values_of(newtonian, s), vc = values_of(carreau_yasuda, s);
    Test t{s.id, s.measure, "paired t", "C-Y - N", 0, s.sign, {}, {}};
    std::vector<double> n, c;
    for (const auto& [name, x] : vc)
      if (const auto it = vn.find(name); it != vn.end()) {
        t.values[name] = x - it->second;
        n.push_back(it->second), c.push_back(x);
      }
    t.fluids = std::make_pair(stats::summarize(n), stats::summarize(c));
    tests.push_back(std::move(t));
  }
  if (neat.newtonian) one_fluid(eight, newtonian, "N", *neat.newtonian);
  if (neat.carreau_yasuda) one_fluid(eight, carreau_yasuda, "C-Y", *neat.carreau_yasuda);
  std::stable_sort(tests.begin(), tests.end(), [](const Test& a, const Test& b) {
    return std::stoi(a.statement) < std::stoi(b.statement);
  });

  std::vector<double> p;
  std::vector<bool> testable;
  for (const auto& t : tests) {
    const std::vector<double> x = column(t.values);
    const stats::PairedTest r = stats::one_sample_t_test(x, t.level);
    p.push_back(r.p);
    testable.push_back(r.testable);
  }
  const std::vector<double> p_holm = stats::holm(p);
  const int m = static_cast<int>(std::count_if(p.begin(), p.end(), [](double v) { return !std::isnan(v); }));
  const auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };

  json out_rows = json::array();
  for (std::size_t k = 0; k < tests.size(); ++k) {
    const Test& t = tests[k];
    const stats::Summary s = stats::summarize(column(t.values));
    std::string verdict;
    if (s.n >= 2 && !testable[k])
      verdict = fmt::format("no test: the same value in all {} seeds", s.n);
    else if (std::isnan(p_holm[k]))
      verdict = "undetermined (no test)";
    else if (p_holm[k] < alpha)
      verdict = (s.mean - t.level) * t.sign > 0 ? "agree" : "disagree";
    else
      verdict = "undetermined";
    const double effect = testable[k] ? (s.mean - t.level) / s.sd : kNaN;
    json r = summary_json(s);
    r["statement"] = t.statement;
    r["measure"] = t.measure;
    r["test"] = t.test;
    r["fluid"] = t.fluid;
    r["level"] = t.level;
    r["paper_sign"] = t.sign;
    r["p"] = finite(p[k]);
    r["p_holm"] = finite(p_holm[k]);
    r["verdict"] = verdict;
    // ensemble.json's convention (seeds_for_power_80*): null no test, 0 no effect, -1 > 100 000
    r["seeds_to_decide"] =
        testable[k] ? json(stats::seeds_for_power(effect, alpha / std::max(1, m), power)) : json(nullptr);
    r["values"] = t.values;
    if (t.fluids) {
      r["newtonian"] = summary_json(t.fluids->first);
      r["carreau_yasuda"] = summary_json(t.fluids->second);
    }
    out_rows.push_back(std::move(r));
  }
  return {
      {"alpha", alpha},
      {"power", power},
      {"n_newtonian", newtonian.size()},
      {"n_carreau_yasuda", carreau_yasuda.size()},
      {"tests_in_family", m},
      {"method", fmt::format("one-fluid statements: one-sample t-test against the stated level; "
                             "shear-thinning statements: paired t-test of C-Y - N over the seeds of both; "
                             "two-sided, Holm over the rows; seeds to decide: prospective power {:g} at "
                             "alpha / tests_in_family, noncentral t",
                             power)},
      {"rows", out_rows}};
}

std::string statements_markdown(const json& table) {
  const auto cell = [](const json& s) -> std::string {
    const int n = s.value("n", 0);
    if (n == 0 || !s["mean"].is_number()) return "n/a";
    if (n < 2 || !s["ci95"][0].is_number()) return fmt::format("{:.3g} (n {})", s["mean"].get<double>(), n);
    return fmt::format("{:.3g} [{:.3g}, {:.3g}] (n {})", s["mean"].get<double>(), s["ci95"][0].get<double>(),
                       s["ci95"][1].get<double>(), n);
  };
  std::string md = fmt::format("seeds with an analysis: N {}, C-Y {}; tests in the Holm family: {}\n\n",
                               table["n_newtonian"].get<int>(), table["n_carreau_yasuda"].get<int>(),
                               table["tests_in_family"].get<int>());
  md += "| # | measure (test) | N | C-Y | C-Y − N | p (Holm) | verdict | seeds to decide |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : table["rows"]) {
    const std::string fluid = r["fluid"].get<std::string>();
    std::string n, c, d;
    if (r.contains("newtonian"))
      n = cell(r["newtonian"]), c = cell(r["carreau_yasuda"]), d = cell(r);
    else
      (fluid == "N" ? n : c) = cell(r);
    const std::string p =
        r["p"].is_number() ? fmt::format("{:.2g} ({:.2g})", r["p"].get<double>(), r["p_holm"].get<double>())
                           : "–";
    const std::string verdict = r["verdict"] == "agree" || r["verdict"] == "disagree"
                                    ? "**" + r["verdict"].get<std::string>() + "**"
                                    : r["verdict"].get<std::string>();
    const json& k = r["seeds_to_decide"];
    const std::string need = k.is_null()         ? "–"
                             : k.get<int>() < 0  ? "> 100 000"
                             : k.get<int>() == 0 ? "– (mean at the level)"
                                                 : std::to_string(k.get<int>());
    const std::string measure =
        escape_bars(r["measure"].get<std::string>() + (r.contains("newtonian") ? "" : " (" + fluid + ")"));
    md += fmt::format("| {} | {}; {} | {} | {} | {} | {} | {} | {} |\n", r["statement"].get<std::string>(),
                      measure, r["test"].get<std::string>(), n, c, d, p, verdict, need);
  }
  md += paired_values_markdown(table);
  return md;
}

}  // namespace moldfill::analysis::statements
