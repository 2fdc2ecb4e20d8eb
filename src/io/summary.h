// summary.json (docs/method.md §5): what a finished run was and what it cost.
//
// Layout (keys; null where a value is unknown or does not apply, e.g. fluid volume without
// filling):
//   program, version, git_commit, case_name, resolved_case{...},
//   steps, simulated_time, wall_time,
//   seconds_per_step{median, max, median_stages{assembly, analysis, factorization, solve,
//                    concentration, particles, output, thermal}, stage_steps},
//   resumed_at_step (null unless the run was restarted),
//   peak_memory_bytes,
//   final_fluid_volume, expected_fluid_volume, fluid_lost, phi_min, phi_max,
//   n_particles, area_fraction, overlaps, wall_penetrations, points_outside, dropped_points,
//   skipped_injections,
//   energy{...} (thermal runs: the energy identity, docs/method.md §7),
//   solver{picard_iterations_total, picard_iterations_max, factorizations, krylov_iterations},
//   plus the members of `extra` (an object) at the top level.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/State.h"

namespace moldfill::io {

struct StageSeconds {
  double assembly = 0, analysis = 0, factorization = 0, solve = 0, concentration = 0, particles = 0,
         output = 0, thermal = 0;
};

struct SummaryData {
  std::string case_name;
  nlohmann::json resolved_case = nlohmann::json::object();
  // --- from the step statistics (summarize_steps) ------------------------------------------
  int steps = 0;
  double simulated_time = 0;
  std::optional<double> wall_time;  // seconds; OutputWriter measures it if left unset
  double seconds_per_step_median = 0, seconds_per_step_max = 0;
  StageSeconds median_stages;          // the median of each stage separately, over the timed steps
  int stage_steps = 0;                 // steps with a stage breakdown (a restart's earlier steps have none)
  std::optional<int> resumed_at_step;  // first step of the last restart
  // --- the process ----------------------------------------------------------------------
  std::optional<std::int64_t> peak_memory_bytes;  // VmHWM; filled by write_summary if unset
  // --- filled by the caller ---------------------------------------------------------------
  std::optional<double> final_fluid_volume, expected_fluid_volume, fluid_lost, phi_min, phi_max;
  int n_particles = 0;  // summarize_steps: the last step's count
  std::optional<double> area_fraction;
  // summarize_steps: sums over the steps of the per-step counts of StepStats (OutputWriter keeps a
  // larger skipped_injections filled by the caller: the run's total, the sets at t = 0 included)
  long overlaps = 0, wall_penetrations = 0, points_outside = 0, dropped_points = 0, skipped_injections = 0;
  // summarize_steps fills the Picard numbers; the caller the linear-solver ones
  long picard_iterations_total = 0;
  int picard_iterations_max = 0;
  long factorizations = 0;
  long krylov_iterations = 0;
  /// Anything else, merged at the top level (must be an object).
  nlohmann::json extra = nlohmann::json::object();
};

/// Median of values (mean of the two middle ones for an even count; 0 when empty).
double median(std::vector<double> values);

/// Fills steps, simulated_time (last t), per-step timing, Picard totals, n_particles and the
/// diagnostic counts of d from the step statistics. The stage medians are over the steps with
/// stages_timed only.
void summarize_steps(SummaryData& d, const std::vector<sim::StepStats>& steps);

/// Peak resident memory (VmHWM of /proc/self/status, plus that of the solver worker process when
/// the two-subdomain solver runs) in bytes; nullopt where unavailable.
std::optional<std::int64_t> peak_memory_bytes();

/// The summary as JSON (the layout above).
nlohmann::json summary_json(const SummaryData& d);

/// Writes summary_json(d) to path, indented, through a temporary file renamed into place.
void write_summary(const std::string& path, const SummaryData& d);

}  // namespace moldfill::io
