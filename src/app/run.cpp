// `moldfill run`: builds the simulation of a resolved case, wires the output writer and the
// progress line as observers, and fills the summary with the run's totals.
#include "app/run.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "io/case_file.h"
#include "io/output_writer.h"
#include "linalg/DirectSolver.h"
#include "sim/Simulation.h"

namespace moldfill::app {

namespace {

nlohmann::json to_json(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      auto j = nlohmann::json::object();
      for (const auto& kv : n) j[kv.first.as<std::string>()] = to_json(kv.second);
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
    std::fprintf(stderr, "\rstep %d/%d  t = %.4f  particles %d  picard %d  %.3f s/step  ETA %s   ", st.step,
                 n_steps_, st.t, st.n_particles, st.picard_iterations, per, format_time(eta).c_str());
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
  void on_finish(const sim::State& st, const std::vector<sim::StepStats>&) override {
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
    d.extra["symbolic_analyses"] = tot.analyses;
    d.extra["threads"] = threads_;
  }
  int threads_ = 1;

 private:
  const sim::Simulation& sim_;
  io::OutputWriter& writer_;
};

}  // namespace

int run_case(const sim::Case& c, const RunOptions& options) {
  if (options.restart) throw std::invalid_argument("--restart: checkpoints are not available yet");
  linalg::set_thread_count(options.threads);
  const std::string outdir = options.outdir.empty() ? "out/" + c.name : options.outdir;
  io::prepare_output_dir(outdir, options.overwrite);
  const std::string resolved = io::dump_case(c);
  {
    std::ofstream f(std::filesystem::path(outdir) / "case.yaml");
    f << resolved;
  }
  sim::Simulation sim(c);
  io::OutputWriter writer(c, sim.grid(), outdir, to_json(YAML::Load(resolved)));
  SummaryFiller filler(sim, writer);
  filler.threads_ = options.threads;
  Progress progress(sim.n_steps(), !options.quiet && isatty(STDERR_FILENO));
  const auto t0 = std::chrono::steady_clock::now();
  sim.run({&progress, &filler, &writer});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!options.quiet)
    std::printf("%s: %d steps to t = %g in %.2f s; outputs in %s\n", c.name.c_str(), sim.n_steps(),
                sim.state().t, wall, outdir.c_str());
  return 0;
}

}  // namespace moldfill::app
