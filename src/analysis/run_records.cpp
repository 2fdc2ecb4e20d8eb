#include "analysis/run_records.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

namespace moldfill::analysis::ensemble {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// summary[/a/b/...] when it is a number, else null.
json number_at(const json& summary, const std::string& pointer) {
  const json::json_pointer p(pointer);
  return summary.contains(p) && summary.at(p).is_number() ? summary.at(p) : json();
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
  return v.is_number() ? fmt::format("{}", static_cast<long long>(std::llround(as_double(v)))) : "n/a";
}

std::string phi_range(const json& lo, const json& hi) {
  if (!lo.is_number() || !hi.is_number()) return "n/a";
  const double h = as_double(hi);
  const std::string top = h > 1 ? fmt::format("1 + {:.1e}", h - 1) : fmt::format("{:.6g}", h);
  return fmt::format("[{:.1e}, {}]", as_double(lo), top);
}

}  // namespace

json run_record(const std::string& seed, const json& summary) {
  json r;
  r["seed"] = seed;
  r["finished"] = true;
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
                           std::optional<long> checkpoint_step) {
  json r;
  r["seed"] = seed;
  r["finished"] = false;
  r["reason"] = reason;
  r["checkpoint_step"] = checkpoint_step ? json(*checkpoint_step) : json();
  return r;
}

std::optional<long> newest_checkpoint_step(const std::string& run_dir) {
  std::optional<long> newest;
  std::error_code ec;
  const fs::path dir = fs::path(run_dir) / "checkpoints";
  if (!fs::is_directory(dir, ec)) return newest;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    const std::string head = "checkpoint_", tail = ".h5";
    if (!f.starts_with(head) || !f.ends_with(tail) || f.size() <= head.size() + tail.size()) continue;
    const std::string digits = f.substr(head.size(), f.size() - head.size() - tail.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 12) continue;
    const long step = std::stol(digits);
    if (!newest || step > *newest) newest = step;
  }
  return newest;
}

std::string runs_markdown(const std::string& case_name, const std::vector<json>& records) {
  std::string md = fmt::format(
      "# The runs of the ensemble {}\n\nFrom each seed's summary.json (written by `moldfill analyze "
      "--ensemble`). Wall penetrations are particle-steps in which a particle crosses a wall (its wall gap "
      "below 0); "
      "the worst depth also as a fraction of the radius R. Wall time and median s/step: over all of a "
      "run's steps, a resumed run's earlier segments included.\n\n",
      case_name.empty() ? "(unnamed)" : case_name);
  md +=
      "| seed | steps | resumed at | wall time | median s/step | Picard its a step | threads | peak memory | "
      "particles | overlaps | wall penetrations | worst penetration | dropped points (most a step) | φ range "
      "| program |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int finished = 0;
  for (const auto& r : records) {
    if (!r.value("finished", false)) continue;
    ++finished;
    const json& depth = r["worst_wall_penetration_depth"];
    const std::string worst = !depth.is_number() || as_double(depth) == 0
                                  ? fmt_or(depth, "{:.2g}")
                                  : fmt::format("{:.2g} ({} R)", as_double(depth),
                                                fmt_or(r["worst_wall_penetration_by_radius"], "{:.2g}"));
    md += fmt::format(
        "| {} | {} | {} | {} s | {} | {} | {} | {} MB | {} | {} | {} | {} | {} ({}) | {} | {} |\n",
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
  bool header = false;
  for (const auto& r : records) {
    if (r.value("finished", false)) continue;
    if (!header) md += "\nNot finished:\n\n", header = true;
    md += fmt::format("- {}: {}", r["seed"].get<std::string>(), r["reason"].get<std::string>());
    if (r["checkpoint_step"].is_number())
      md += fmt::format("; its newest checkpoint is at step {}", r["checkpoint_step"].get<long>());
    md += "\n";
  }
  return md;
}

}  // namespace moldfill::analysis::ensemble
