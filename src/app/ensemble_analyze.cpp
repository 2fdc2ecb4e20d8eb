#include "app/ensemble_analyze.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "analysis/ensemble.h"
#include "analysis/run_records.h"
#include "analysis/statements.h"
#include "app/analyze.h"
#include "app/ensemble.h"
#include "figures/ensemble_figures.h"
#include "io/case_file.h"
#include "io/output_dir.h"
#include "io/vtk.h"
#include "rundata/RunData.h"

namespace moldfill::app {

namespace {

namespace fs = std::filesystem;
using analysis::ensemble::Seed;
using nlohmann::json;

/// The seed names of an ensemble directory: its case files cases/seed-XXXX.yaml, sorted.
std::vector<std::string> seed_names(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw std::invalid_argument("analyze --ensemble: '" + dir + "' does not exist");
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument("analyze --ensemble: '" + dir + "' is a file, not an ensemble directory");
  const fs::path cases = fs::path(dir) / "cases";
  if (fs::is_directory(cases, ec))
    for (const auto& e : fs::directory_iterator(cases, ec)) {
      const std::string f = e.path().filename().string();
      if (f.starts_with("seed-") && f.ends_with(".yaml") && f.size() > 10 &&
          f.substr(5, f.size() - 10).find_first_not_of("0123456789") == std::string::npos)
        names.push_back(f.substr(0, f.size() - 5));
    }
  std::sort(names.begin(), names.end());
  if (names.empty())
    throw std::invalid_argument(
        "analyze --ensemble: '" + dir +
        "' holds no cases/seed-XXXX.yaml: not an ensemble directory (moldfill ensemble "
        "CASE --seeds N -o DIR makes one)");
  return names;
}

/// Why a seed's finished run is not the ensemble's member (empty when it is): its summary.json must
/// be a run's, of the seed's case file (a seed directory copied, swapped or of another ensemble is
/// not). Both cases are read by this program, so keys added since the run compare as defaults.
std::string not_a_member(const std::string& dir, const std::string& name) {
  const fs::path run = fs::path(dir) / name, case_file = fs::path(dir) / "cases" / (name + ".yaml");
  json summary;
  try {
    summary = json::parse(io::read_file((run / "summary.json").string()));
  } catch (const std::exception& e) {
    return std::string("its summary.json cannot be read (") + e.what() +
           "); the workflow takes the seed as finished while that file exists: remove it to run the seed "
           "again";
  }
  if (!summary.is_object() || !summary.contains("resolved_case") || !summary["resolved_case"].is_object())
    return "its summary.json is not a run's summary (no resolved_case); remove it to run the seed again";
  try {
    const std::string diff = differing_keys(
        io::dump_case(io::parse_case(io::read_file(case_file.string()), case_file.string())),
        io::dump_case(io::parse_case(summary["resolved_case"].dump(), (run / "summary.json").string())), {},
        "in " + case_file.string(), "in the run");
    if (!diff.empty()) return "its run is not of its case file (" + diff + ")";
  } catch (const std::exception& e) {
    return std::string("its case cannot be compared with its run's: ") + e.what();
  }
  return "";
}

/// A seed's analysis.json when it can be reused (empty when it is to be made again): not when it
/// is missing, of another summary.json (its summary_crc32; one from before that key: older than
/// summary.json), not an analysis (unreadable, no analysis_time), one with a compare run (`moldfill
/// analyze SEED --compare X`: its paired findings are not the seed's) or made with other analysis
/// options than `want` (one from before the options were recorded was made with the defaults).
std::optional<json> reusable_analysis(const fs::path& run, const json& want) {
  const fs::path aj = run / "analysis.json";
  std::error_code ec;
  if (!fs::exists(aj, ec)) return std::nullopt;
  try {
    json a = json::parse(io::read_file(aj.string()));
    if (!a.is_object() || !a.contains("analysis_time") || !a["analysis_time"].is_number())
      return std::nullopt;
    if (a.contains("compare")) return std::nullopt;
    if (a.contains("summary_crc32")
            ? a["summary_crc32"] != summary_crc32(run.string())
            : fs::last_write_time(aj, ec) < fs::last_write_time(run / "summary.json", ec))
      return std::nullopt;
    const json made =
        a.contains("analysis_options") ? a["analysis_options"] : analysis::options_json(analysis::Options{});
    if (made != want) return std::nullopt;
    return a;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

/// One seed: analysed (its analysis.json made or refreshed when stale) or not.
Seed load_seed(const std::string& dir, const std::string& name, const analysis::Options& opt) {
  Seed s;
  s.name = name;
  const fs::path run = fs::path(dir) / name;
  std::error_code ec;
  if (!fs::exists(run / "summary.json", ec)) {
    const bool started = fs::is_directory(run, ec);
    s.reason =
        !started ? "not started (no directory " + run.string() + ")" : "not finished (no summary.json)";
    return s;
  }
  if (s.reason = not_a_member(dir, name); !s.reason.empty()) return s;
  try {
    analysis::Options o = opt;
    o.write_to.clear();
    std::optional<json> a = reusable_analysis(run, analysis::options_json(o));
    if (!a) {
      std::printf("%s: analysing\n", run.string().c_str());
      std::fflush(stdout);
      const io::OutputDirLock reading(run.string(), /*shared=*/true);
      const io::ManifestScope manifest(run.string(), /*create=*/true);
      analyze_command(run.string(), std::nullopt, o);
      a = json::parse(io::read_file((run / "analysis.json").string()));
    }
    s.findings = analysis::ensemble::numeric_findings(*a);
    s.finished = true;
  } catch (const std::exception& e) {
    s.reason = std::string("its analysis failed: ") + e.what();
  }
  return s;
}

std::vector<Seed> load_seeds(const std::string& dir, const std::vector<std::string>& names,
                             const analysis::Options& opt) {
  std::vector<Seed> seeds;
  for (const auto& name : names) seeds.push_back(load_seed(dir, name, opt));
  return seeds;
}

/// particles.injection.seed and particles.random.seed of a seed's case file ("" when absent).
std::string case_seeds(const std::string& dir, const std::string& name) {
  const std::string file = (fs::path(dir) / "cases" / (name + ".yaml")).string();
  YAML::Node c;
  try {
    c = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("analyze --ensemble: cannot read '" + file + "': " + e.what());
  }
  std::string r;
  for (const char* part : {"injection", "random"})
    if (c["particles"] && c["particles"][part] && c["particles"][part]["seed"])
      r += std::string(part) + " " + c["particles"][part]["seed"].Scalar() + " ";
  return r;
}

std::string case_name(const std::string& dir) {
  try {
    const YAML::Node e = YAML::LoadFile((fs::path(dir) / "ensemble.yaml").string());
    return e["name"] ? e["name"].Scalar() : "";
  } catch (const YAML::Exception&) {
    return "";
  }
}

void report_unfinished(const std::string& dir, const std::vector<Seed>& seeds) {
  for (const auto& s : seeds)
    if (!s.finished)
      std::fprintf(stderr, "warning: %s/%s is left out: %s\n", dir.c_str(), s.name.c_str(), s.reason.c_str());
}

/// Each seed's run record (analysis/run_records.h), from its summary.json when it has one.
std::vector<json> run_records(const std::string& dir, const std::vector<Seed>& seeds) {
  std::vector<json> out;
  for (const auto& s : seeds) {
    const fs::path run = fs::path(dir) / s.name;
    std::error_code ec;
    if (!fs::exists(run / "summary.json", ec)) {
      out.push_back(analysis::ensemble::unfinished_run_record(
          s.name, s.reason, analysis::ensemble::newest_checkpoint_step(run.string())));
      continue;
    }
    try {
      const json summary = json::parse(io::read_file((run / "summary.json").string()));
      if (!summary.is_object()) throw std::runtime_error("not a JSON object");
      out.push_back(analysis::ensemble::run_record(s.name, summary, s.finished ? "" : s.reason));
    } catch (const std::exception& e) {
      out.push_back(analysis::ensemble::unfinished_run_record(
          s.name, !s.reason.empty() ? s.reason : std::string("its summary.json cannot be read: ") + e.what(),
          analysis::ensemble::newest_checkpoint_step(run.string())));
    }
  }
  return out;
}

std::string num(const json& v) { return v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : "n/a"; }

/// For each seed finished in both ensembles: its particles paired with the other fluid's by (set,
/// slot) at this seed's analysis time (analysis::paired_displacement), as the findings of a Seed
/// (not finished, with the reason, when that cannot be done); the input of paired_particles.
std::vector<Seed> paired_particle_seeds(const std::string& dir, const std::vector<Seed>& a,
                                        const std::string& other, const std::vector<Seed>& b) {
  std::vector<Seed> out;
  for (const auto& s : a) {
    if (!s.finished ||
        std::none_of(b.begin(), b.end(), [&](const Seed& t) { return t.finished && t.name == s.name; }))
      continue;
    Seed p;
    p.name = s.name;
    try {
      const fs::path ra = fs::path(dir) / s.name, rb = fs::path(other) / s.name;
      // the seed's analysis time, from the findings load_seed read from its analysis.json
      const auto at = std::find_if(s.findings.begin(), s.findings.end(),
                                   [](const auto& f) { return f.first == "analysis_time"; });
      if (at == s.findings.end())
        throw std::runtime_error((ra / "analysis.json").string() + " has no analysis_time");
      const double t = at->second;
      const auto pd =
          analysis::paired_displacement(rundata::load_run(ra.string()), rundata::load_run(rb.string()), t);
      if (pd.n_paired == 0)
        throw std::runtime_error(
            fmt::format("no particle of {} pairs with one of {} at t = {:g}", ra.string(), rb.string(), t));
      if (pd.n_first_row_not_at_injection > 0)
        std::fprintf(stderr,
                     "warning: %s: %d particles' first rows are not at their injection time (the output "
                     "times miss the injections): those slots may not pair (n_only_one_run %d)\n",
                     s.name.c_str(), pd.n_first_row_not_at_injection, pd.n_only_one_run);
      p.findings = analysis::ensemble::numeric_findings(analysis::paired_json(pd));
      p.finished = true;
    } catch (const std::exception& e) {
      p.reason = e.what();
      std::fprintf(stderr, "warning: %s is left out of paired_particles: %s\n", s.name.c_str(), e.what());
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::string fluid_model(const fs::path& file) {
  try {
    const YAML::Node n = YAML::LoadFile(file.string());
    return n["fluid"] && n["fluid"]["model"] ? n["fluid"]["model"].Scalar() : "";
  } catch (const YAML::Exception&) {
    return "";
  }
}

/// A --neat directory: a finished run's, of the Newtonian or the Carreau–Yasuda fluid (checked
/// before any seed is analysed).
struct NeatRun {
  std::string dir, model;
};

std::vector<NeatRun> check_neat_runs(const std::vector<std::string>& dirs) {
  std::vector<NeatRun> out;
  for (const auto& d : dirs) {
    std::error_code ec;
    for (const char* f : {"case.yaml", "summary.json"})
      if (!fs::exists(fs::path(d) / f, ec))
        throw std::invalid_argument("analyze --neat: '" + d +
                                    "' is not a finished run's output directory (no " + f + ")");
    const std::string m = fluid_model(fs::path(d) / "case.yaml");
    if (m != "newtonian" && m != "carreau-yasuda")
      throw std::invalid_argument("analyze --neat: '" + d + "' is a run of fluid model '" + m +
                                  "'; statement 8 takes a neat run of newtonian or carreau-yasuda");
    for (const auto& o : out)
      if (o.model == m)
        throw std::invalid_argument("analyze --neat: two neat runs of " + m + " given ('" + o.dir + "', '" +
                                    d + "'); give one per fluid");
    out.push_back({d, m});
  }
  return out;
}

std::vector<analysis::statements::SeedAnalysis> seed_analyses(const std::string& dir,
                                                              const std::vector<Seed>& seeds) {
  std::vector<analysis::statements::SeedAnalysis> out;
  for (const auto& s : seeds)
    if (s.finished)
      out.push_back(
          {s.name, json::parse(io::read_file((fs::path(dir) / s.name / "analysis.json").string()))});
  return out;
}

/// A neat run must be of the ensemble's case: every key but name, particles and output, both
/// resolved by this program (checked before any seed is analysed).
void check_neat_case(const std::string& neat, const std::string& ens_dir) {
  const std::string diff = differing_keys(
      io::dump_case(
          io::parse_case(io::read_file((fs::path(ens_dir) / "ensemble.yaml").string()), "ensemble.yaml")),
      io::dump_case(io::parse_case(io::read_file((fs::path(neat) / "case.yaml").string()), "case.yaml")),
      {"name", "particles", "output"}, "in the ensemble", "in the neat run");
  if (!diff.empty())
    throw std::invalid_argument(
        "analyze --neat: '" + neat + "' is a run of another case than the ensemble '" + ens_dir + "' (" +
        diff + "): statement 8 compares the shear rate with and without particles on one case");
}

/// Statement 8's level from a neat run: its γ̇ mean over the fluid at its last state, of a run
/// without particles of the ensemble's case (check_neat_case) at the seeds' analysis time.
double neat_level(const std::string& neat, double seeds_time) {
  const rundata::RunData d = rundata::load_run(neat);
  rundata::print_warnings(d);
  if (!d.particles.empty())
    throw std::invalid_argument("analyze --neat: '" + neat + "' has particles: a neat run has none");
  const analysis::RunAnalysis a = analysis::analyze(d, analysis::Options{});
  if (!a.shear)
    throw std::invalid_argument("analyze --neat: '" + neat + "' has no last state (figures/last_state.bin)");
  if (std::abs(a.shear->stats.t - seeds_time) > 1e-9)
    throw std::invalid_argument(
        fmt::format("analyze --neat: the last state of '{}' is at t = {:g}, the seeds' at "
                    "t = {:g}: statement 8 compares them at one time",
                    neat, a.shear->stats.t, seeds_time));
  return a.shear->stats.mean;
}

/// The time of the seeds' shear-rate findings (their last state): one for all the seeds that have
/// one (seeds without a last state are named and left out of statement 8); empty when none has.
std::optional<double> seeds_shear_time(const std::vector<analysis::statements::SeedAnalysis>& seeds,
                                       const std::string& dir) {
  const json::json_pointer tp("/shear_rate/t");
  std::optional<double> t;
  std::string first;
  for (const auto& s : seeds) {
    if (!s.analysis.contains(tp) || !s.analysis.at(tp).is_number()) {
      std::fprintf(stderr,
                   "warning: %s/%s has no shear-rate findings (no last state): left out of statement 8\n",
                   dir.c_str(), s.name.c_str());
      continue;
    }
    const double ts = s.analysis.at(tp).get<double>();
    if (t && std::abs(ts - *t) > 1e-9)
      throw std::invalid_argument(fmt::format(
          "analyze --neat: the seeds' last states are at different times ({} at t = {:g}, {} at t = {:g})",
          first, *t, s.name, ts));
    if (!t) t = ts, first = s.name;
  }
  return t;
}

/// Whether the two ensembles are the paper's pair: dir's fluid Newtonian and other's Carreau–Yasuda
/// (true), the other way round (false), or not the pair (empty, with why in `why`).
std::optional<bool> newtonian_first(const std::string& dir, const std::string& other, std::string& why) {
  const std::string ma = fluid_model(fs::path(dir) / "ensemble.yaml"),
                    mb = fluid_model(fs::path(other) / "ensemble.yaml");
  if (ma == "newtonian" && mb == "carreau-yasuda") return true;
  if (mb == "newtonian" && ma == "carreau-yasuda") return false;
  why = fmt::format(
      "the paper's statements compare a newtonian and a carreau-yasuda ensemble; '{}' is '{}' and '{}' is "
      "'{}'",
      dir, ma, other, mb);
  return std::nullopt;
}

/// The paper's statements over the two ensembles when they are the paper's pair (null otherwise,
/// with the reason printed).
json statements(const std::string& dir, const std::vector<Seed>& a, const std::string& other,
                const std::vector<Seed>& b, const std::vector<NeatRun>& neat) {
  std::string why;
  const std::optional<bool> pair = newtonian_first(dir, other, why);
  if (!pair) {
    std::printf("(no statements table: %s)\n", why.c_str());
    return nullptr;
  }
  const bool a_newtonian = *pair;
  const std::string& n_dir = a_newtonian ? dir : other;
  const std::string& c_dir = a_newtonian ? other : dir;
  const auto n = seed_analyses(n_dir, a_newtonian ? a : b), c = seed_analyses(c_dir, a_newtonian ? b : a);
  analysis::statements::NeatLevels levels;
  for (const auto& r : neat) {
    const bool newtonian = r.model == "newtonian";
    auto& seeds = newtonian ? n : c;
    const std::string& ens = newtonian ? n_dir : c_dir;
    const std::optional<double> t = seeds_shear_time(seeds, ens);
    if (!t) {
      std::fprintf(stderr, "warning: no seed of %s has shear-rate findings: statement 8 of %s is left out\n",
                   ens.c_str(), r.model.c_str());
      continue;
    }
    (newtonian ? levels.newtonian : levels.carreau_yasuda) = neat_level(r.dir, *t);
  }
  return analysis::statements::statements_table(n, c, levels);
}

/// --compare pairs the seeds of one case with another fluid: the two ensembles' cases may differ in
/// their name and fluid only, and the other ensemble is not this one.
void check_compare_case(const std::string& dir, const std::string& other) {
  std::error_code ec;
  if (fs::equivalent(dir, other, ec))
    throw std::invalid_argument("analyze --ensemble: --compare '" + other + "' is the ensemble '" + dir +
                                "' itself: give the ensemble of the other fluid");
  const fs::path ea = fs::path(dir) / "ensemble.yaml", eb = fs::path(other) / "ensemble.yaml";
  for (const auto& e : {ea, eb})
    if (!fs::is_regular_file(e, ec))
      throw std::invalid_argument("analyze --ensemble: no " + e.string() +
                                  ": --compare checks that both ensembles are of one case (moldfill ensemble "
                                  "writes it)");
  const std::string diff =
      differing_keys(io::dump_case(io::parse_case(io::read_file(ea.string()), ea.string())),
                     io::dump_case(io::parse_case(io::read_file(eb.string()), eb.string())),
                     {"name", "fluid"}, "in '" + dir + "'", "in '" + other + "'");
  if (!diff.empty())
    throw std::invalid_argument("analyze --ensemble: '" + dir + "' and --compare '" + other +
                                "' are ensembles of different cases (" + diff +
                                "): a paired comparison takes one case with two fluids (they may differ "
                                "in name and fluid only)");
}

/// The analysis time of a finished seed (from its analysis.json's findings); NaN if it has none.
double analysis_time_of(const Seed& s) {
  for (const auto& [k, v] : s.findings)
    if (k == "analysis_time") return v;
  return std::nan("");
}

/// Every finished seed (of both ensembles) analysed at one time: findings of different times are
/// not averaged or paired.
void check_one_analysis_time(const std::string& dir, const std::vector<Seed>& a, const std::string& other,
                             const std::vector<Seed>& b) {
  const Seed* first = nullptr;
  std::string first_dir;
  double t0 = 0;
  for (const auto* set : {&a, &b})
    for (const auto& s : *set) {
      const double t = s.finished ? analysis_time_of(s) : std::nan("");
      if (std::isnan(t)) continue;
      const std::string& d = set == &a ? dir : other;
      if (!first) {
        first = &s, first_dir = d, t0 = t;
        continue;
      }
      if (!(std::abs(t - t0) <= 1e-9 * std::max(1.0, std::abs(t0))))
        throw std::invalid_argument(fmt::format(
            "analyze --ensemble: the seeds' analyses are at different times ({}/{} at t = {:g}, {}/{} at "
            "t = {:g}): their runs end at different times; give --at T, an output time of every seed",
            first_dir, first->name, t0, d, s.name, t));
    }
}

}  // namespace

int ensemble_analyze_command(const std::string& dir, const std::optional<std::string>& compare,
                             const analysis::Options& opt, const std::vector<std::string>& neat) {
  if (!neat.empty() && !compare)
    throw std::invalid_argument(
        "analyze --neat: the neat runs are statement 8's levels in the table of the paper's statements, "
        "which needs both ensembles: add --compare OTHER_DIR");
  // everything that can refuse the command is checked before a seed is analysed (which writes)
  std::error_code ec;
  if (!opt.write_to.empty() && fs::exists(opt.write_to, ec) && !fs::is_directory(opt.write_to, ec))
    throw std::invalid_argument("analyze: -o '" + opt.write_to + "' is a file, not a directory");
  const std::vector<std::string> names = seed_names(dir),
                                 other_names = compare ? seed_names(*compare) : std::vector<std::string>{};
  if (compare) check_compare_case(dir, *compare);
  const std::vector<NeatRun> neat_runs = check_neat_runs(neat);
  if (std::string why; !neat.empty() && !newtonian_first(dir, *compare, why))
    throw std::invalid_argument("analyze --neat: " + why);
  for (const auto& r : neat_runs)
    check_neat_case(r.dir, (r.model == fluid_model(fs::path(dir) / "ensemble.yaml")) ? dir : *compare);
  if (compare) {
    for (const auto& s : names)
      if (std::find(other_names.begin(), other_names.end(), s) != other_names.end() &&
          case_seeds(dir, s) != case_seeds(*compare, s))
        throw std::invalid_argument(
            fmt::format("analyze --ensemble: {} has other seeds in '{}' ({}) than in '{}' ({}): a paired "
                        "comparison needs the same seeds (both ensembles made by moldfill ensemble)",
                        s, dir, case_seeds(dir, s), *compare, case_seeds(*compare, s)));
  }
  const std::vector<Seed> a = load_seeds(dir, names, opt);
  std::vector<Seed> b;
  if (compare) b = load_seeds(*compare, other_names, opt);
  report_unfinished(dir, a);
  if (compare) report_unfinished(*compare, b);
  const auto finished = [](const std::vector<Seed>& v) {
    return std::count_if(v.begin(), v.end(), [](const Seed& s) { return s.finished; });
  };
  if (finished(a) == 0)
    throw std::invalid_argument("analyze --ensemble: no seed of '" + dir +
                                "' has finished and been analysed (see the warnings)");
  if (compare && finished(b) == 0)
    std::fprintf(stderr, "warning: no seed of '%s' has finished and been analysed: nothing is paired\n",
                 compare->c_str());
  check_one_analysis_time(dir, a, compare.value_or(""), b);
  json out = analysis::ensemble::aggregate(dir, a, compare.value_or(""), compare ? &b : nullptr);
  out["case_name"] = case_name(dir);
  if (compare) {
    out["compare"]["case_name"] = case_name(*compare);
    out["paired_particles"] =
        analysis::ensemble::paired_particles(paired_particle_seeds(dir, a, *compare, b));
    out["statements"] = statements(dir, a, *compare, b, neat_runs);
  }
  const std::vector<json> runs = run_records(dir, a);
  out["runs"] = runs;
  const fs::path to(opt.write_to.empty() ? dir : opt.write_to);
  fs::create_directories(to);
  io::write_file_atomically((to / "runs.md").string(),
                            analysis::ensemble::runs_markdown(case_name(dir), runs));
  io::write_file_atomically((to / "ensemble.json").string(), out.dump(2) + "\n");
  const auto figs = figures::draw_ensemble_figures((to / "figures").string(), out);

  std::printf("%s: %ld of %zu seeds finished", dir.c_str(), static_cast<long>(finished(a)), a.size());
  if (compare) {
    long paired = 0;
    for (const auto& s : a)
      paired += s.finished && std::any_of(b.begin(), b.end(),
                                          [&](const Seed& t) { return t.finished && t.name == s.name; });
    std::printf("; %s: %ld of %zu; %ld seeds paired", compare->c_str(), static_cast<long>(finished(b)),
                b.size(), paired);
  }
  std::printf("\n");
  // the scalar findings that vary over the seeds
  for (const auto& [path, f] : out["findings"].items()) {
    if (path.find('[') != std::string::npos || !f["sd"].is_number() || f["sd"].get<double>() == 0) continue;
    std::string line = fmt::format("  {}: {} [{}, {}] (n {})", path, num(f["mean"]), num(f["ci95"][0]),
                                   num(f["ci95"][1]), f["n"].get<int>());
    if (compare && out["compare"]["findings"].contains(path)) {
      const auto& g = out["compare"]["findings"][path];
      line += fmt::format("; compare {} [{}, {}]", num(g["mean"]), num(g["ci95"][0]), num(g["ci95"][1]));
      if (out["paired"]["findings"].contains(path))
        line += fmt::format("; p {} (Holm {})", num(out["paired"]["findings"][path]["p"]),
                            num(out["paired"]["findings"][path]["p_holm"]));
    }
    std::printf("%s\n", line.c_str());
  }
  if (compare)
    for (const char* k : {"dx_mean", "dy_mean", "d_centre_distance_mean", "distance_mean"}) {
      const json& f = out["paired_particles"]["findings"];
      if (!f.contains(k)) continue;
      const std::string test =
          f[k].contains("p") ? fmt::format("; p {} (Holm {})", num(f[k]["p"]), num(f[k]["p_holm"])) : "";
      std::printf("  particles paired by (set, slot), %s: %s [%s, %s] (n %d%s)\n", k,
                  num(f[k]["mean"]).c_str(), num(f[k]["ci95"][0]).c_str(), num(f[k]["ci95"][1]).c_str(),
                  f[k]["n"].get<int>(), test.c_str());
    }
  if (out.contains("statements") && !out["statements"].is_null()) {
    const std::string md = analysis::statements::statements_markdown(out["statements"]);
    io::write_file_atomically((to / "statements.md").string(), md);
    std::printf("the paper's statements over the seeds:\n%s", md.c_str());
    std::printf("%s\n", (to / "statements.md").string().c_str());
  } else if (std::error_code ec; fs::exists(to / "statements.md", ec)) {
    // an earlier analysis's table would stand beside an ensemble.json without one
    if (!fs::remove(to / "statements.md", ec))
      throw std::runtime_error("analyze --ensemble: cannot remove the earlier " +
                               (to / "statements.md").string() + ": " + ec.message());
    std::printf(
        "%s removed: this analysis has no statements table (it needs --compare of the other "
        "fluid's ensemble)\n",
        (to / "statements.md").string().c_str());
  }
  std::printf("%s\n%s\n", (to / "ensemble.json").string().c_str(), (to / "runs.md").string().c_str());
  for (const auto& f : figs) std::printf("%s\n", f.c_str());
  return 0;
}

}  // namespace moldfill::app
