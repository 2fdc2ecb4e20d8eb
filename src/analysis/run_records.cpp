#include "analysis/run_records.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "io/checkpoint.h"

namespace moldfill::analysis::ensemble {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// summary[/a/b/...] when it is a finite number, else null.
json number_at(const json& summary, const std::string& pointer) {
  const json::json_pointer p(pointer);
  if (!summary.contains(p) || !summary.at(p).is_number()) return json();
  return std::isfinite(summary.at(p).get<double>()) ? summary.at(p) : json();
}

double as_double(const json& v) { return v.get<double>(); }

/// The ratio of two numbers when both are and the denominator is positive, else null.
json ratio(const json& a, const json& b) {
  return a.is_number() && b.is_number() && as_double(b) > 0 ? json(as_double(a) / as_double(b)) : json();
}

std::string fmt_or(const json& v, const char* f) {
  return v.is_number() ? fmt::format(fmt::runtime(f), as_double(v)) : "n/a";
}

std::string int_or(const json& v) {
  if (!v.is_number()) return "n/a";
  const double d = as_double(v);
  return std::abs(d) < 1e15 ? fmt::format("{}", static_cast<long long>(std::llround(d)))
                            : fmt::format("{:.3g}", d);
}

std::string phi_range(const json& lo, const json& hi) {
  if (!lo.is_number() || !hi.is_number()) return "n/a";
  const double h = as_double(hi);
  const std::string top = h > 1 ? fmt::format("1 + {:.1e}", h - 1) : fmt::format("{:.6g}", h);
  return fmt::format("[{:.1e}, {}]", as_double(lo), top);
}

}  // namespace

json run_record(const std::string& seed, const json& summary, const std::string& left_out) {
  json r;
  r["seed"] = seed;
  r["finished"] = true;
  r["left_out"] = left_out.empty() ? json() : json(left_out);
  r["steps"] = number_at(summary, "/steps");
  r["resumed_at_step"] = number_at(summary, "/resumed_at_step");
  r["simulated_time"] = number_at(summary, "/simulated_time");
  r["wall_time_s"] = number_at(summary, "/wall_time");
  r["median_s_per_step"] = number_at(summary, "/seconds_per_step/median");
  r["picard_iterations_per_step"] =
      ratio(number_at(summary, "/solver/picard_iterations_total"), number_at(summary, "/steps"));
  r["threads"] = number_at(summary, "/threads");
  const json mem = number_at(summary, "/peak_memory_bytes");
  r["peak_memory_mb"] = mem.is_number() ? json(as_double(mem) / 1e6) : json();
  r["particles"] = number_at(summary, "/n_particles");
  r["overlaps"] = number_at(summary, "/overlaps");
  r["wall_penetrations"] = number_at(summary, "/wall_penetrations");
  r["worst_wall_penetration_depth"] = number_at(summary, "/worst_wall_penetration_depth");
  r["radius"] = number_at(summary, "/resolved_case/particles/radius");
  r["worst_wall_penetration_by_radius"] = ratio(r["worst_wall_penetration_depth"], r["radius"]);
  r["dropped_points"] = number_at(summary, "/dropped_points");
  r["dropped_points_max_per_step"] = number_at(summary, "/dropped_points_max_per_step");
  r["phi_min"] = number_at(summary, "/phi_min");
  r["phi_max"] = number_at(summary, "/phi_max");
  r["program"] =
      summary.contains("git_commit") && summary["git_commit"].is_string() ? summary["git_commit"] : json();
  return r;
}

json unfinished_run_record(const std::string& seed, const std::string& reason,
                           std::optional<int> checkpoint_step) {
  json r;
  r["seed"] = seed;
  r["finished"] = false;
  r["reason"] = reason;
  r["checkpoint_step"] = checkpoint_step ? json(*checkpoint_step) : json();
  return r;
}

std::optional<int> newest_checkpoint_step(const std::string& run_dir) {
  const auto files = io::list_checkpoints((fs::path(run_dir) / "checkpoints").string());  // sorted by step
  return files.empty() ? std::nullopt : std::optional<int>(files.back().step);
}

std::string runs_markdown(const std::string& case_name, const std::vector<json>& records) {
  std::string md = fmt::format(
      "# The runs of the ensemble {}\n\nWritten by `moldfill analyze --ensemble` from each seed's "
      "summary.json. "
      "Wall penetrations: particle-steps in which a particle crosses a wall (its wall gap below 0); the "
      "worst depth also as a fraction of the case's particle radius R. Of a resumed run: the wall time is "
      "its last segment's plus the step seconds of the earlier steps (log.csv), the median s/step is over "
      "all steps, 'resumed at' is its last segment's first step, and threads, peak memory and program are "
      "its last segment's.\n\n",
      case_name.empty() ? "(unnamed)" : case_name);
  md +=
      "| seed | steps | resumed at | wall time (s) | median s/step | Picard its a step | threads | peak "
      "memory "
      "(MB) | particles | overlaps | wall penetrations | worst penetration | dropped points (most a step) | "
      "φ range | program |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int finished = 0;
  for (const auto& r : records) {
    if (!r.value("finished", false)) continue;
    ++finished;
    const json& depth = r["worst_wall_penetration_depth"];
    const json& by_r = r["worst_wall_penetration_by_radius"];
    const std::string worst = depth.is_number() && as_double(depth) != 0 && by_r.is_number()
                                  ? fmt::format("{:.2g} ({:.2g} R)", as_double(depth), as_double(by_r))
                                  : fmt_or(depth, "{:.2g}");
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} ({}) | {} | {} |\n",
                      r["seed"].get<std::string>(), int_or(r["steps"]),
                      r["resumed_at_step"].is_number() ? int_or(r["resumed_at_step"]) : "–",
                      fmt_or(r["wall_time_s"], "{:.0f}"), fmt_or(r["median_s_per_step"], "{:.2f}"),
                      fmt_or(r["picard_iterations_per_step"], "{:.1f}"), int_or(r["threads"]),
                      fmt_or(r["peak_memory_mb"], "{:.0f}"), int_or(r["particles"]), int_or(r["overlaps"]),
                      int_or(r["wall_penetrations"]), worst, int_or(r["dropped_points"]),
                      int_or(r["dropped_points_max_per_step"]), phi_range(r["phi_min"], r["phi_max"]),
                      r["program"].is_string() ? r["program"].get<std::string>() : "n/a");
  }
  if (finished == 0) md += "| (no seed has finished) |||||||||||||||\n";
  std::string not_finished, left_out;
  for (const auto& r : records) {
    const std::string seed = r["seed"].get<std::string>();
    if (!r.value("finished", false)) {
      not_finished += fmt::format("- {}: {}", seed, r["reason"].get<std::string>());
      not_finished += r["checkpoint_step"].is_number()
                          ? fmt::format(
                                "; the next workflow run continues it from its newest checkpoint, "
                                "step {}",
                                r["checkpoint_step"].get<int>())
                          : std::string("; no checkpoint yet: the next workflow run starts it from step 0");
      not_finished += "\n";
    } else if (r["left_out"].is_string()) {
      left_out += fmt::format("- {}: {}\n", seed, r["left_out"].get<std::string>());
    }
  }
  if (!not_finished.empty()) md += "\nNot finished:\n\n" + not_finished;
  if (!left_out.empty()) md += "\nFinished, but left out of the findings:\n\n" + left_out;
  return md;
}

}  // namespace moldfill::analysis::ensemble
