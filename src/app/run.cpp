// `moldfill run`: builds the simulation of a resolved case, wires the output writer, the
// checkpoint writer and the progress line as observers, and fills the summary with the run's
// totals. A restart (--restart) checks the checkpoint against the case, cuts the tables back to
// the checkpoint's time and continues in the checkpoint's run directory. SIGINT/SIGTERM stop the
// run between steps with a checkpoint (exit 130/143).
#include "app/run.h"

#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "figures/run_figures.h"
#include "io/case_file.h"
#include "io/checkpoint.h"
#include "io/output_dir.h"
#include "io/output_writer.h"
#include "io/vtk.h"
#include "linalg/DirectSolver.h"
#include "sim/Simulation.h"

namespace moldfill::app {

namespace {

/// The resolved case as JSON (summary.json): numbers and booleans by their text, except the case's
/// name, always a string (`--set name=true` is the name "true").
nlohmann::json to_json(const YAML::Node& n, bool top = false) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      auto j = nlohmann::json::object();
      for (const auto& kv : n) {
        const std::string key = kv.first.as<std::string>();
        j[key] = top && key == "name" && kv.second.IsScalar() ? nlohmann::json(kv.second.Scalar())
                                                              : to_json(kv.second);
      }
      return j;
    }
    case YAML::NodeType::Sequence: {
      auto j = nlohmann::json::array();
      for (const auto& v : n) j.push_back(to_json(v));
      return j;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = n.Scalar();
      if (s == "true") return true;
      if (s == "false") return false;
      try {
        std::size_t pos = 0;
        const long long i = std::stoll(s, &pos);
        if (pos == s.size()) return i;
        const double d = std::stod(s, &pos);
        if (pos == s.size()) return d;
      } catch (const std::exception&) {
      }
      return s;
    }
    default:
      return nullptr;
  }
}

/// One line on the terminal, rewritten in place: step, t, particles, Picard iterations, s/step, ETA.
class Progress final : public sim::Observer {
 public:
  Progress(int n_steps, bool enabled) : n_steps_(n_steps), enabled_(enabled) {}
  void on_step(const sim::StepStats& st) override {
    if (!enabled_) return;
    sum_ += st.seconds;
    ++count_;
    const double per = sum_ / count_;
    const double eta = per * std::max(0, n_steps_ - st.step);
    std::fprintf(
        stderr,
        "\rstep %d/%d  t = %.6g  particles %d  overlaps %d  dropped %d  picard %d  %.3f s/step  ETA %s   ",
        st.step, n_steps_, st.t, st.n_particles, st.overlaps, st.dropped_points, st.picard_iterations, per,
        format_time(eta).c_str());
    std::fflush(stderr);
  }
  void on_finish(const sim::State&, const std::vector<sim::StepStats>&) override {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  static std::string format_time(double s) {
    char buf[32];
    const long t = std::lround(s);
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    return buf;
  }
  int n_steps_;
  bool enabled_;
  double sum_ = 0;
  int count_ = 0;
};

/// Fills the writer's summary from the simulation's totals just before the writer finishes.
class SummaryFiller final : public sim::Observer {
 public:
  SummaryFiller(const sim::Simulation& s, io::OutputWriter& w) : sim_(s), writer_(w) {}
  void on_finish(const sim::State& st, const std::vector<sim::StepStats>& steps) override {
    auto& d = writer_.summary();
    const auto& tot = sim_.totals();
    d.final_fluid_volume = st.front.fluid_volume;
    d.expected_fluid_volume = st.initial_volume + sim_.flow_rate() * st.t;
    d.fluid_lost = st.fluid_lost;
    d.phi_min = tot.phi_min;
    d.phi_max = tot.phi_max;
    d.factorizations = tot.factorizations;
    d.extra["volume_identity_error"] =
        st.front.fluid_volume - (st.initial_volume + sim_.flow_rate() * st.t - st.fluid_lost);
    d.extra["initial_fluid_volume"] = st.initial_volume;
    d.extra["max_concentration_substeps"] = tot.max_concentration_substeps;
    // The RK3 substeps taken, those the linear-stability bound alone would take, and the elements
    // the φ limiter scaled (all stages), over the steps this process ran (docs/limiter.md).
    long substeps = 0, substeps_cfl = 0, limited = 0;
    for (const auto& s : steps) {
      substeps += s.concentration_substeps;
      substeps_cfl += s.concentration_substeps_cfl;
      limited += s.limited_elements;
    }
    d.extra["concentration_substeps"] = {
        {"total", substeps}, {"linear_bound_only", substeps_cfl}, {"limited_elements", limited}};
    d.extra["symbolic_analyses"] = tot.analyses;
    d.extra["threads"] = threads_;
    d.extra["particles_removed_at_outlet"] = tot.particles_removed;
    d.extra["worst_overlap_depth"] = tot.worst_overlap;
    d.extra["worst_wall_penetration_depth"] = tot.worst_penetration;
    d.extra["dropped_points_max_per_step"] = tot.dropped_points_max;
    d.skipped_injections = tot.skipped_injections;  // the sets at t = 0 included
    if (sim_.config().thermal) {
      // ∫c*θ now = initial + advected + diffused + heating + capacity (docs/method.md §7); a steady
      // solve reports the rates of its steady state (their sum ~ 0)
      const auto& E = st.energy;
      const double now = sim_.energy_now();
      const bool steady = sim_.n_steps() == 0;
      const double error = steady
                               ? E.advected + E.diffused + E.heating + E.capacity
                               : now - (st.initial_energy + E.advected + E.diffused + E.heating + E.capacity);
      nlohmann::json sides = nlohmann::json::object();
      const char* names[4] = {"bottom", "right", "top", "left"};
      for (int s = 0; s < 4; ++s) sides[names[s]] = E.diffused_side[s];
      d.extra["energy"] = {{"steady", steady},
                           {"initial", st.initial_energy},
                           {"final", now},
                           {"advected", E.advected},
                           {"diffused", E.diffused},
                           {"diffused_per_side", sides},
                           {"viscous_heating", E.heating},
                           {"capacity_change", E.capacity},
                           {"identity_error", error}};
      if (const auto* op = sim_.energy_operator())
        d.extra["energy_solver"] = {
            {"cg_solves", op->cg_solves()},
            {"cg_iterations_mean",
             op->cg_solves() > 0 ? static_cast<double>(op->cg_iterations()) / op->cg_solves() : 0.0},
            {"cg_budget", op->cg_budget()},
            {"direct_solves", op->direct_solves()},
            {"factorizations", op->factorizations()}};
      double lo = 0, hi = 0;
      if (!st.theta.empty()) {
        const auto [a, b] = std::minmax_element(st.theta.begin(), st.theta.end());
        lo = *a, hi = *b;
      }
      d.extra["theta_min"] = lo;
      d.extra["theta_max"] = hi;
    }
    if (sim_.config().filling && !st.particles.x.empty()) {
      double area = 0;
      for (double r : st.particles.radius) area += M_PI * r * r;
      d.area_fraction = area / st.front.fluid_volume;
    }
  }
  int threads_ = 1;

 private:
  const sim::Simulation& sim_;
  io::OutputWriter& writer_;
};

// --- restart --------------------------------------------------------------------------------

/// Keys that may change on a restart: the end time and the output settings.
bool may_change_on_restart(const std::string& key) {
  return key == "time.end" || key == "output" || key.starts_with("output.") || key.starts_with("output[");
}

/// The value of key in the resolved case `yaml` once key is removed: its default there (nullopt when
/// the case needs the key, or key is a list element).
std::optional<std::string> default_value(const std::string& yaml, const std::string& key) {
  try {
    const auto flat = io::flat_keys(io::dump_case(io::parse_case(yaml, "checkpoint", {key + "=null"})));
    const auto it = flat.find(key);
    return it == flat.end() ? std::nullopt : std::optional<std::string>(it->second);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

/// Refuses a checkpoint of another case, naming the first keys that differ. What the user set is
/// compared: a key left at its default now whose checkpoint value is the default of the checkpoint's
/// case too stays a default, re-resolved (particles.injection.until follows a new time.end).
void check_same_case(const std::string& checkpoint, const std::string& saved_yaml, const sim::Case& now,
                     const std::string& now_yaml) {
  const auto before = io::flat_keys(saved_yaml), after = io::flat_keys(now_yaml);
  std::vector<std::string> keys;
  for (const auto& [k, v] : before) keys.push_back(k);
  for (const auto& [k, v] : after)
    if (!before.count(k)) keys.push_back(k);
  std::string diffs;
  int n = 0;
  for (const auto& k : keys) {
    const auto b = before.find(k), a = after.find(k);
    const std::string vb = b == before.end() ? "absent" : b->second;
    const std::string va = a == after.end() ? "absent" : a->second;
    if (vb == va || may_change_on_restart(k)) continue;
    if (!now.given_keys.count(k) && b != before.end() && default_value(saved_yaml, k) == vb) continue;
    if (n++ < 5)
      diffs +=
          std::string(diffs.empty() ? "" : "; ") + k + " is " + vb + " in the checkpoint, " + va + " now";
  }
  if (n > 0)
    throw std::invalid_argument("--restart: checkpoint '" + checkpoint + "' is of a different case: " +
                                diffs + (n > 5 ? " (and " + std::to_string(n - 5) + " more)" : "") +
                                ". Only time.end and output.* may change on a restart");
}

/// Whether the checkpoint's resolved case comes from a version before solver.energy (its solver
/// section has no energy key): its θ steps were solved by the factorization, i.e. solver.energy: direct.
bool predates_energy_solver(const std::string& saved_yaml) {
  const YAML::Node solver = YAML::Load(saved_yaml)["solver"];
  return solver.IsDefined() && !solver["energy"].IsDefined();
}

/// Whether the checkpoint's resolved case comes from a version before
/// particles.collocation_retraction (its particles section neither sets nor comments the key): its
/// rings had their points at R, α = 0.
bool predates_retraction(const std::string& saved_yaml) {
  return saved_yaml.find("collocation_retraction") == std::string::npos &&
         YAML::Load(saved_yaml)["particles"].IsDefined();
}

/// The run directory of a checkpoint: the parent of its checkpoints/ folder.
std::filesystem::path run_directory_of(const std::string& checkpoint) {
  namespace fs = std::filesystem;
  fs::path dir = fs::absolute(checkpoint).parent_path();
  if (dir.filename() == "checkpoints") dir = dir.parent_path();
  return dir;
}

// The run directory a --restart argument names, if it names an existing directory (the run's
// directory, its checkpoints/ or <dir>/latest); empty for a checkpoint file or a missing path.
std::string restart_directory_of_argument(const std::string& arg) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(arg);
  if (!fs::exists(p, ec) && p.filename() == "latest") p = p.parent_path();
  if (!fs::exists(p, ec) && p.filename() == "checkpoints") p = p.parent_path();  // none written yet
  if (!fs::is_directory(p, ec)) return {};
  p = fs::absolute(p).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // a trailing slash
  if (p.filename() == "checkpoints") p = p.parent_path();
  return p.string();
}

// --- signals ------------------------------------------------------------------------------------

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) { stop_signal.store(sig); }

/// SIGINT and SIGTERM set stop_signal while a run is in progress (a second one kills at once:
/// SA_RESETHAND); the previous handlers come back at the end.
class StopSignals {
 public:
  StopSignals() {
    stop_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ = {};
  struct sigaction old_term_ = {};
};

}  // namespace

std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s[0] != '=' &&
      s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./-=+:,") ==
          std::string::npos)
    return s;
  std::string r = "'";
  for (char ch : s) r += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return r + "'";
}

int run_case(sim::Case c, const RunOptions& options) {
  namespace fs = std::filesystem;
  const linalg::ScopedParallelism parallelism({options.threads});
  std::string resolved = io::dump_case(c);
  std::string outdir;
  // the lock on the run directory outlives the simulation (whose solver may fork a worker)
  std::unique_ptr<io::OutputDirLock> lock;
  std::unique_ptr<sim::Simulation> sim;
  if (options.restart) {
    // continue a run in its own directory: check the checkpoint against this case, cut the tables
    // back to its time (the rows from t_checkpoint on are redone), append
    // lock the run directory before looking for its checkpoints: the run holding it may not have
    // written one yet, and its holder is what the user needs to hear about (a directory without
    // a run gets a lock file only once a checkpoint is found in it)
    const std::string named_dir = restart_directory_of_argument(*options.restart);
    if (!named_dir.empty() && io::holds_run(named_dir)) lock = std::make_unique<io::OutputDirLock>(named_dir);
    const std::string path = io::resolve_checkpoint_path(*options.restart);
    if (!lock || !std::filesystem::equivalent(named_dir, run_directory_of(path)))
      lock = std::make_unique<io::OutputDirLock>(run_directory_of(path).string());
    io::CheckpointData ck = io::read_checkpoint(path);
    // A checkpoint from a version before a key: compared as if it had the value that version
    // used, and continued with it unless the key is set now (set_old puts it into c).
    auto continue_as_before = [&](const std::string& key, const std::string& old_value,
                                  const std::function<void(sim::Case&)>& set_old, const char* what,
                                  bool say) {
      ck.case_yaml = io::dump_case(io::parse_case(ck.case_yaml, "checkpoint", {key + "=" + old_value}));
      if (c.given_keys.count(key)) return;
      set_old(c);
      resolved = io::dump_case(c);
      if (!options.quiet && say)
        std::fprintf(stderr,
                     "note: checkpoint '%s' is from a version without %s: the run continues with %s, as it "
                     "began (%s: %s)\n",
                     path.c_str(), key.c_str(), what, key.c_str(), old_value.c_str());
    };
    if (predates_retraction(ck.case_yaml))  // its rings had α = 0
      continue_as_before(
          "particles.collocation_retraction", "0",
          [](sim::Case& k) { k.particles.collocation_retraction = 0.0; }, "the collocation points at R",
          true);
    if (predates_energy_solver(ck.case_yaml))  // its θ was solved by the factorization
      continue_as_before(
          "solver.energy", "direct", [](sim::Case& k) { k.solver.energy_cg = false; },
          "the factorization for θ", c.thermal.has_value());
    check_same_case(path, ck.case_yaml, c, resolved);
    const double t = ck.state.t;
    if (c.time.end < t * (1 - 1e-9))
      throw std::invalid_argument(
          fmt::format("--restart: time.end = {} is before the checkpoint's time t = {} ('{}'); extend it "
                      "with --set time.end=...",
                      c.time.end, t, path));
    const fs::path dir = run_directory_of(path);
    std::error_code ec;
    if (!options.outdir.empty() && !fs::equivalent(options.outdir, dir, ec))
      throw std::invalid_argument("--restart continues a run in its own directory '" + dir.string() +
                                  "', not in '" + options.outdir + "' (omit -o or give -o " + dir.string() +
                                  ")");
    outdir = options.outdir.empty() ? dir.string() : options.outdir;
    if (ck.threads != options.threads && !options.quiet)
      std::fprintf(stderr,
                   "warning: checkpoint '%s' was written with --threads %d, this run has --threads %d: the "
                   "continuation may differ from an uninterrupted run in the last bits\n",
                   path.c_str(), ck.threads, options.threads);
    const double cut = t - 1e-9 * std::max(1.0, std::abs(t));
    for (const char* table : {"particles.csv", "front.csv", "probes.csv", "wall_contacts.csv", "frozen.csv"})
      io::drop_csv_rows_from((fs::path(outdir) / table).string(), 0, cut);
    io::drop_csv_rows_from((fs::path(outdir) / "log.csv").string(), 1, cut);  // step,t,...
    for (const char* series : {"fields.pvd", "particles.pvd"})                // and their files from t on
      io::PvdCollection((fs::path(outdir) / series).string(), true).drop_from(cut);
    sim = std::make_unique<sim::Simulation>(c, std::move(ck.state));
  } else {
    outdir = options.outdir.empty() ? "out/" + c.name : options.outdir;
    sim = std::make_unique<sim::Simulation>(c);  // a case that cannot start touches no directory
    lock = std::make_unique<io::OutputDirLock>(outdir);
    io::prepare_output_dir(outdir, options.overwrite);
  }
  // from here on every file written into outdir is listed in its manifest (io/output_dir.h)
  const io::ManifestScope manifest(outdir);
  const std::string case_file = (fs::path(outdir) / "case.yaml").string();
  io::write_file_atomically(case_file, resolved);
  io::OutputWriter writer(c, sim->grid(), outdir, to_json(YAML::Load(resolved), true),
                          options.restart.has_value());
  io::CheckpointWriter checkpoints(outdir, resolved, options.threads);
  figures::FiguresAtFinish figures(c, outdir);  // after the writer: drawn from its files
  SummaryFiller filler(*sim, writer);
  filler.threads_ = options.threads;
  const bool progress_line = !options.quiet && isatty(STDERR_FILENO);
  Progress progress(sim->n_steps(), progress_line);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    StopSignals signals;
    sim->set_stop_request([] { return stop_signal.load() != 0; });
    sim->run({&progress, &checkpoints, &filler, &writer, &figures});
  } catch (const std::exception& e) {
    // a failed step (a full disk, a file-size limit, a solve that fails): say where to go on from
    const auto list = io::list_checkpoints((fs::path(outdir) / "checkpoints").string());
    if (list.empty()) throw;
    throw std::runtime_error(std::string(e.what()) + "\nthe last checkpoint: " + list.back().path +
                             "\ncontinue (once the cause is fixed) with:\n  moldfill run " +
                             shell_quoted(case_file) + " --restart " + shell_quoted(list.back().path) +
                             " --threads " + std::to_string(options.threads));
  }
  if (sim->stopped()) {
    const int sig = stop_signal.load();
    const auto& st = sim->state();
    // the CSV files are flushed at every step and output; the writer closes them on return
    std::fprintf(stderr,
                 "%s%s: stopped by %s at step %d of %d (t = %.10g), before that step's solve\n"
                 "checkpoint: %s\ncontinue with:\n  moldfill run %s -o %s --restart %s --threads %d\n",
                 progress_line ? "\n" : "", c.name.c_str(), sig == SIGTERM ? "SIGTERM" : "SIGINT", st.step,
                 sim->n_steps(), st.t, checkpoints.last_path().c_str(), shell_quoted(case_file).c_str(),
                 shell_quoted(outdir).c_str(), shell_quoted(checkpoints.last_path()).c_str(),
                 options.threads);
    return 128 + sig;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!options.quiet)
    std::printf("%s: %d steps to t = %g in %.2f s; outputs in %s\n", c.name.c_str(), sim->n_steps(),
                sim->state().t, wall, outdir.c_str());
  return 0;
}

}  // namespace moldfill::app
