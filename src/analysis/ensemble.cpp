#include "analysis/ensemble.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "analysis/statistics.h"

namespace moldfill::analysis::ensemble {

namespace {

using nlohmann::json;

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

bool is_key_field(const std::string& k) {
  return std::find(element_key_fields.begin(), element_key_fields.end(), k) != element_key_fields.end();
}

std::string scalar_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return fmt::format("{:g}", v.get<double>());
  return v.dump();
}

/// The name of array element i: [set=2,wall=bottom] from its key fields, or [i].
std::string element_name(const json& e, std::size_t i) {
  std::string name;
  if (e.is_object())
    for (const auto& k : element_key_fields) {
      const auto it = e.find(k);
      if (it == e.end() || !(it->is_number() || it->is_string())) continue;
      name += fmt::format("{}{}={}", name.empty() ? "" : ",", k, scalar_text(*it));
    }
  return name.empty() ? fmt::format("[{}]", i) : fmt::format("[{}]", name);
}

void collect(const json& j, const std::string& path, bool in_keyed_element,
             std::vector<std::pair<std::string, double>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k == "id" || (in_keyed_element && is_key_field(k))) continue;  // labels
      collect(it.value(), path.empty() ? k : fmt::format("{}.{}", path, k), false, out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string name = element_name(j[i], i);
      collect(j[i], path + name, name.find('=') != std::string::npos, out);
    }
  } else if (j.is_number()) {
    const double v = j.get<double>();
    if (std::isfinite(v)) out.emplace_back(path, v);
  }
}

using Values = std::map<std::string, std::vector<std::pair<std::string, double>>>;  // path -> (seed, v)

/// The findings by path in first-seen order, and their values by seed.
void by_path(const std::vector<Seed>& seeds, std::vector<std::string>& order, Values& values) {
  std::set<std::string> seen;
  for (const auto& s : seeds) {
    if (!s.finished) continue;
    for (const auto& [p, v] : s.findings) {
      if (seen.insert(p).second) order.push_back(p);
      values[p].emplace_back(s.name, v);
    }
  }
}

/// seeds_for_power at the observed mean / SD (null when that is no test: fewer than 2 values, or
/// all the same up to rounding, stats::kRoundingSpread).
json seeds_needed(bool testable, double mean, double sd, double alpha) {
  if (!testable || !std::isfinite(mean) || !(sd > 0)) return nullptr;
  return stats::seeds_for_power(mean / sd, alpha);
}

json findings_json(const std::vector<std::string>& order, const Values& values) {
  json f = json::object();
  for (const auto& p : order) {
    std::vector<double> x;
    json per_seed = json::object();
    for (const auto& [seed, v] : values.at(p)) x.push_back(v), per_seed[seed] = v;
    const stats::Summary s = stats::summarize(x);
    const bool varies = stats::one_sample_t_test(x).testable;  // the test seeds_for_power_80_vs_zero plans
    f[p] = {{"n", s.n},
            {"mean", num_or_null(s.mean)},
            {"sd", num_or_null(s.sd)},
            {"ci95", {num_or_null(s.ci_low), num_or_null(s.ci_high)}},
            {"seeds_for_power_80_vs_zero", seeds_needed(varies, s.mean, s.sd, 0.05)},
            {"values", per_seed}};
  }
  return f;
}

json seeds_json(const std::vector<Seed>& seeds, json& unfinished) {
  json used = json::array();
  unfinished = json::array();
  for (const auto& s : seeds) {
    if (s.finished)
      used.push_back(s.name);
    else
      unfinished.push_back({{"seed", s.name}, {"reason", s.reason}});
  }
  return used;
}

/// Holm's correction over each family of tests (fams[i] the family of tests[i]): the corrected p of
/// each, NaN where untestable; family_size[i] the number of tested findings in test i's family.
std::vector<double> holm_by_family(const std::vector<std::string>& fams,
                                   const std::vector<stats::PairedTest>& tests,
                                   std::vector<int>& family_size) {
  std::map<std::string, std::vector<std::size_t>> families;
  for (std::size_t i = 0; i < fams.size(); ++i) families[fams[i]].push_back(i);
  std::vector<double> p_holm(tests.size(), NAN);
  family_size.assign(tests.size(), 0);
  for (const auto& [name, idx] : families) {
    std::vector<double> p;
    for (auto i : idx) p.push_back(tests[i].p);
    const auto h = stats::holm(p);
    int m = 0;
    for (std::size_t j = 0; j < idx.size(); ++j) p_holm[idx[j]] = h[j], m += std::isnan(p[j]) ? 0 : 1;
    for (auto i : idx) family_size[i] = m;
  }
  return p_holm;
}

json test_json(const stats::PairedTest& t, double p_holm, const std::string& family, int family_size) {
  return {{"n", t.n},
          {"mean_difference", num_or_null(t.mean_difference)},
          {"sd_difference", num_or_null(t.sd_difference)},
          {"ci95", {num_or_null(t.ci_low), num_or_null(t.ci_high)}},
          {"t", num_or_null(t.t)},
          {"p", num_or_null(t.p)},
          {"p_holm", num_or_null(p_holm)},
          {"family", family},
          {"family_size", family_size},
          {"seeds_for_power_80", seeds_needed(t.testable, t.mean_difference, t.sd_difference, 0.05)},
          {"seeds_for_power_80_holm",
           seeds_needed(t.testable, t.mean_difference, t.sd_difference, 0.05 / std::max(1, family_size))}};
}

}  // namespace

std::vector<std::pair<std::string, double>> numeric_findings(const json& analysis) {
  std::vector<std::pair<std::string, double>> out;
  if (!analysis.is_object()) return out;
  for (auto it = analysis.begin(); it != analysis.end(); ++it) {
    if (it.key() == "compare" || it.key() == "shear_rate_ratio_to_compare") continue;  // another run's
    if (it.key() == "analysis_options") continue;  // how it was made, not what it found
    collect(it.value(), it.key(), false, out);
  }
  return out;
}

std::string family_of(const std::string& path) {
  std::string f;
  bool in_array = false;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '[') {
      const auto close = path.find(']', i);
      f += "[*]";
      in_array = true;
      i = close == std::string::npos ? path.size() : close;
    } else {
      f += path[i];
    }
  }
  return in_array ? f : "scalars";
}

json aggregate(const std::string& dir, const std::vector<Seed>& seeds, const std::string& other_dir,
               const std::vector<Seed>* other) {
  json out;
  out["ensemble"] = dir;
  json unfinished;
  out["seeds"] = seeds_json(seeds, unfinished);
  out["seeds_not_finished"] = unfinished;
  out["interval"] = "95 % Student t: mean -+ t(0.975, n - 1) sd / sqrt(n), sd with divisor n - 1";
  out["seeds_for_power"] =
      "seeds_for_power_80*: the smallest number of seeds at which the two-sided t-test (one-sample "
      "of a zero mean; paired: of the differences) has power 0.8 if the true mean and SD are the "
      "observed ones (noncentral t); at level 0.05, *_holm at 0.05 / family_size (Holm's first "
      "step); 0: a zero mean, -1: more than 100000, null: no SD to judge by";
  std::vector<std::string> order;
  Values values;
  by_path(seeds, order, values);
  out["findings"] = findings_json(order, values);
  if (!other) return out;

  json c;
  c["ensemble"] = other_dir;
  json unfinished_other;
  c["seeds"] = seeds_json(*other, unfinished_other);
  c["seeds_not_finished"] = unfinished_other;
  std::vector<std::string> order_b;
  Values values_b;
  by_path(*other, order_b, values_b);
  c["findings"] = findings_json(order_b, values_b);
  out["compare"] = c;

  // pairs: the seeds finished in both
  std::map<std::string, std::pair<bool, bool>> done;  // seed -> finished in this, in the other
  for (const auto& s : seeds) done[s.name].first = s.finished;
  for (const auto& s : *other) done[s.name].second = s.finished;
  json unpaired = json::array();
  for (const auto& [name, f] : done)
    if (!(f.first && f.second)) unpaired.push_back(name);

  struct Row {
    std::string path, family;
    stats::PairedTest test;
    json a, b;
  };
  std::vector<Row> rows;
  for (const auto& p : order) {
    const auto ib = values_b.find(p);
    if (ib == values_b.end()) continue;
    std::map<std::string, double> vb(ib->second.begin(), ib->second.end());
    std::vector<double> xa, xb;
    Row r;
    r.path = p;
    r.family = family_of(p);
    r.a = json::array();
    r.b = json::array();
    for (const auto& [seed, v] : values.at(p)) {
      const auto jt = vb.find(seed);
      if (jt == vb.end()) continue;
      xa.push_back(v), xb.push_back(jt->second);
    }
    if (xa.empty()) continue;
    r.test = stats::paired_t_test(xa, xb);
    rows.push_back(std::move(r));
  }
  std::vector<std::string> fams;
  std::vector<stats::PairedTest> tests;
  for (const auto& r : rows) fams.push_back(r.family), tests.push_back(r.test);
  std::vector<int> family_size;
  const std::vector<double> p_holm = holm_by_family(fams, tests, family_size);
  json paired = json::object();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& t = rows[i].test;
    paired[rows[i].path] = test_json(t, p_holm[i], rows[i].family, family_size[i]);
  }
  out["paired"] = {
      {"difference", "this ensemble minus the compared one, seed by seed (the seeds finished in both)"},
      {"test",
       "paired t-test, two-sided: t = mean / (sd / sqrt(n)), p = 2 (1 - F_t(|t|; n - 1)); untestable "
       "(p null) when n < 2 or every difference is equal"},
      {"correction",
       "Holm step-down over each family: the findings outside arrays are one family (scalars), each "
       "array's elements another (its path with [*])"},
      {"seeds_unpaired", unpaired},
      {"findings", paired}};
  return out;
}

json paired_particles(const std::vector<Seed>& per_seed) {
  std::vector<std::string> order;
  Values values;
  by_path(per_seed, order, values);
  // the signed differences are tested against a zero mean; counts, times and distances (|Δ|, ≥ 0)
  // are summarised only
  const auto signed_difference = [](const std::string& path) {
    const std::string last = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
    return last == "dx_mean" || last == "dx_median" || last == "dy_mean" || last == "d_centre_distance_mean";
  };
  std::vector<std::string> fams;
  std::vector<stats::PairedTest> tests;
  std::vector<std::size_t> tested;  // indices into order
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (!signed_difference(order[i])) continue;
    std::vector<double> d;
    for (const auto& sv : values.at(order[i])) d.push_back(sv.second);
    fams.push_back(family_of(order[i]));
    tests.push_back(stats::one_sample_t_test(d));
    tested.push_back(i);
  }
  std::vector<int> family_size;
  const std::vector<double> p_holm = holm_by_family(fams, tests, family_size);
  json f = findings_json(order, values);
  for (std::size_t k = 0; k < tested.size(); ++k) {
    json& e = f[order[tested[k]]];
    const json t = test_json(tests[k], p_holm[k], fams[k], family_size[k]);
    for (const char* key :
         {"t", "p", "p_holm", "family", "family_size", "seeds_for_power_80", "seeds_for_power_80_holm"})
      e[key] = t[key];
  }
  json unfinished;
  const json seeds = seeds_json(per_seed, unfinished);
  return {{"pairing",
           "per seed finished in both, the particles of the two fluids paired by (set, slot in the "
           "injection pattern), the slot named by the particle's injection row (the same seed draws the "
           "same pattern in both), never by id; each value is that seed's paired_displacement_to_compare "
           "(this ensemble minus the compared one) at this ensemble's analysis time"},
          {"test",
           "the signed differences (dx mean and median, dy mean, |y - H/2| mean): one-sample t-test of a "
           "zero mean over the "
           "seeds, two-sided, Holm over each family as under \"paired\"; counts and distances are "
           "summarised only"},
          {"seeds", seeds},
          {"seeds_left_out", unfinished},
          {"findings", f}};
}

}  // namespace moldfill::analysis::ensemble
