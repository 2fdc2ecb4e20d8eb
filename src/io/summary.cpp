#include "io/summary.h"

#include <moldfill/version.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "io/vtk.h"
#include "linalg/DirectSolver.h"

namespace moldfill::io {

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const std::size_t n = values.size(), m = n / 2;
  std::nth_element(values.begin(), values.begin() + m, values.end());
  const double hi = values[m];
  if (n % 2) return hi;
  const double lo = *std::max_element(values.begin(), values.begin() + m);
  return 0.5 * (lo + hi);
}

void summarize_steps(SummaryData& d, const std::vector<sim::StepStats>& steps) {
  d.steps = static_cast<int>(steps.size());
  if (steps.empty()) return;
  d.simulated_time = steps.back().t;
  d.n_particles = steps.back().n_particles;
  auto med = [&](double sim::StepStats::*m, bool timed_only = true) {
    std::vector<double> v;
    v.reserve(steps.size());
    for (const auto& s : steps)
      if (s.stages_timed || !timed_only) v.push_back(s.*m);
    return median(std::move(v));
  };
  d.stage_steps = static_cast<int>(
      std::count_if(steps.begin(), steps.end(), [](const auto& s) { return s.stages_timed; }));
  d.seconds_per_step_median = med(&sim::StepStats::seconds, false);
  d.seconds_per_step_max = 0;
  d.median_stages = {med(&sim::StepStats::t_assembly),      med(&sim::StepStats::t_analysis),
                     med(&sim::StepStats::t_factorization), med(&sim::StepStats::t_solve),
                     med(&sim::StepStats::t_concentration), med(&sim::StepStats::t_particles),
                     med(&sim::StepStats::t_output),        med(&sim::StepStats::t_thermal)};
  d.picard_iterations_total = d.picard_iterations_max = 0;
  d.overlaps = d.wall_penetrations = d.points_outside = d.dropped_points = d.skipped_injections = 0;
  for (const auto& s : steps) {
    d.seconds_per_step_max = std::max(d.seconds_per_step_max, s.seconds);
    d.picard_iterations_total += s.picard_iterations;
    d.picard_iterations_max = std::max(d.picard_iterations_max, s.picard_iterations);
    d.overlaps += s.overlaps;
    d.wall_penetrations += s.wall_penetrations;
    d.points_outside += s.points_outside;
    d.dropped_points += s.dropped_points;
    d.skipped_injections += s.skipped_injections;
  }
}

namespace {
std::optional<std::int64_t> vm_hwm(const std::string& status_path) {
  std::ifstream in(status_path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream is(line.substr(6));
      std::int64_t kb = 0;
      std::string unit;
      if (is >> kb >> unit && unit == "kB") return kb * 1024;
      return std::nullopt;
    }
  }
  return std::nullopt;
}
}  // namespace

std::optional<std::int64_t> peak_memory_bytes() {
  auto total = vm_hwm("/proc/self/status");
  if (!total) return std::nullopt;
  *total += linalg::solver_workers_peak_memory_bytes();
  return total;
}

namespace {
template <class T>
nlohmann::json opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json summary_json(const SummaryData& d) {
  nlohmann::json j;
  j["program"] = "moldfill";
  j["version"] = moldfill::version;
  j["git_commit"] = moldfill::git_commit;
  j["case_name"] = d.case_name;
  j["resolved_case"] = d.resolved_case;
  j["steps"] = d.steps;
  j["simulated_time"] = d.simulated_time;
  j["wall_time"] = opt(d.wall_time);
  const auto& m = d.median_stages;
  j["seconds_per_step"] = {{"median", d.seconds_per_step_median},
                           {"max", d.seconds_per_step_max},
                           {"median_stages",
                            {{"assembly", m.assembly},
                             {"analysis", m.analysis},
                             {"factorization", m.factorization},
                             {"solve", m.solve},
                             {"concentration", m.concentration},
                             {"particles", m.particles},
                             {"output", m.output},
                             {"thermal", m.thermal}}},
                           {"stage_steps", d.stage_steps}};
  j["resumed_at_step"] = opt(d.resumed_at_step);
  j["peak_memory_bytes"] = opt(d.peak_memory_bytes ? d.peak_memory_bytes : peak_memory_bytes());
  j["final_fluid_volume"] = opt(d.final_fluid_volume);
  j["expected_fluid_volume"] = opt(d.expected_fluid_volume);
  j["fluid_lost"] = opt(d.fluid_lost);
  j["phi_min"] = opt(d.phi_min);
  j["phi_max"] = opt(d.phi_max);
  j["n_particles"] = d.n_particles;
  j["area_fraction"] = opt(d.area_fraction);
  j["overlaps"] = d.overlaps;
  j["wall_penetrations"] = d.wall_penetrations;
  j["points_outside"] = d.points_outside;
  j["dropped_points"] = d.dropped_points;
  j["skipped_injections"] = d.skipped_injections;
  j["solver"] = {{"picard_iterations_total", d.picard_iterations_total},
                 {"picard_iterations_max", d.picard_iterations_max},
                 {"factorizations", d.factorizations},
                 {"krylov_iterations", d.krylov_iterations}};
  if (!d.extra.is_null()) {
    if (!d.extra.is_object()) throw std::invalid_argument("summary: extra must be a JSON object");
    for (const auto& [k, v] : d.extra.items()) j[k] = v;
  }
  return j;
}

void write_summary(const std::string& path, const SummaryData& d) {
  write_file_atomically(path,
                        summary_json(d).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace moldfill::io
