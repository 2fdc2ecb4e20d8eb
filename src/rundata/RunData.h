// A finished (or running) run read back from its output directory as typed data, for `moldfill
// figures` and `moldfill analyze` and the figures drawn at the end of a run:
//   particles.csv                  positions and sets at every output time (or particles.csv.gz:
//                                  a committed run's compressed copy, read the same)
//   front.csv                      the front diagnostics
//   figures/front_contours.csv     the φ = 0.5 contour segments at every output time (io/front_contour.h)
//   figures/last_state.bin         the nodal fields and particles of the last output (io/last_state.h)
//   wall_contacts.csv              each particle's first step at each wall and contact level (absent
//                                  in runs of older versions: the analysis falls back to output times)
//   summary.json (resolved_case)   L, H, U, d, the injection interval, the particle radius (only
//                                  without a Case: the end of a run passes its own)
// Reading only: the files are written by io::OutputWriter. Folder order: sim → io → rundata →
// analysis → figures → app.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/front_contour.h"
#include "io/last_state.h"
#include "sim/Case.h"

namespace moldfill::rundata {

using io::Disc;
using io::FieldSnapshot;
using io::Segment;

/// What the readers of a run need to know about its case.
struct RunInfo {
  std::string name = "run";   ///< case name
  std::string label = "run";  ///< legend label, e.g. "paper-newtonian (newtonian)"
  double length = 1, height = 1;
  bool filling = false;
  double inlet_velocity = 0;  ///< U (0 without filling)
  double buffer_length = 0;   ///< d (0 without filling)
  std::optional<double> injection_interval;
  double particle_radius = 0.025;  ///< for particles that are not in the last state
  /// c of the contact level (particles/wall_contacts.h): the lubrication cutoff, 0.5 without lubrication
  double contact_fraction = 0.5;
  double dt = 0;                              ///< time.dt (0: unknown)
  std::optional<double> no_flow_temperature;  ///< θ_nf of a thermal run with a frozen layer
};

/// One row of particles.csv (the columns the readers use).
struct ParticleRow {
  double t = 0;
  int id = 0, set = 0;
  double x = 0, y = 0;
};

/// One row of wall_contacts.csv: a particle's first step at a wall ("bottom", "top") and a level
/// ("contact": gap < c R; "near": gap <= R).
struct WallContactRow {
  double t = 0;
  int step = 0, id = 0, set = 0;
  std::string wall, level;
  double threshold = 0, x = 0, y = 0, gap = 0;
};

/// The φ = 0.5 contour at one output time.
struct FrontContour {
  double t = 0;
  std::vector<Segment> segments;
};

/// One row of front.csv.
struct FrontRow {
  double t = 0, fluid_volume = 0, front_x_center = 0, front_x_wall = 0;
};

/// One row of frozen.csv (thermal runs; thermal/frozen_layer.h).
struct FrozenRow {
  double t = 0, x = 0, frozen_bottom = 0, frozen_top = 0, bulk_temperature = 0;
  double wall_heat_flux_bottom = 0, wall_heat_flux_top = 0;
};

/// Everything read from one run's directory.
struct RunData {
  RunInfo info;
  std::vector<ParticleRow> particles;  ///< particles.csv in file order
  std::vector<FrontContour> contours;  ///< by time
  std::vector<FrontRow> front;
  std::vector<FrozenRow> frozen;  ///< frozen.csv (thermal runs; empty otherwise)
  std::optional<FieldSnapshot> last;
  /// wall_contacts.csv (events detected at every step); empty optional: the run has no such file
  std::optional<std::vector<WallContactRow>> wall_contacts;
  /// What was left out of incomplete data (load_run), each naming the file and line: empty for a
  /// finished run's whole files.
  std::vector<std::string> warnings;
};

/// The same output time (1e-9 relative): times read back from the CSV tables.
bool same_time(double a, double b);

/// The info of a case (U, d, interval, radius, label).
RunInfo run_info(const sim::Case& c);
/// The same from summary.json's resolved_case (the case dumped as JSON).
RunInfo run_info(const nlohmann::json& resolved_case);

/// Reads the data of a run in outdir (summary.json needed unless info is given), complete output
/// times only (docs/decisions.md, "Incomplete run data"): an output time is complete when log.csv
/// has its step (written after the step's outputs) with as many particles as particles.csv has
/// rows then, and front.csv has its row. From the first incomplete one on (a table cut in a row or
/// short of rows at its end, a run killed while writing an output) the rows of every table are left
/// out, and so is what lies past summary.json's end (a continuation, --restart to a later end, that
/// did not finish; checked only without info), and a last state after the data kept; each with a
/// warning in RunData::warnings.
/// @throws std::invalid_argument when outdir holds no run (neither summary.json nor particles.csv
///         nor front.csv), or without info and summary.json; when a table is damaged before its end
///         (a row that is not a row of numbers, or an incomplete output time followed by complete
///         ones), naming the file and line.
RunData load_run(const std::string& outdir, std::optional<RunInfo> info = std::nullopt);

/// Prints d.warnings to stderr, "warning: <each>".
void print_warnings(const RunData& d);

}  // namespace moldfill::rundata
