// The paper's pictures (SPEC §3, §5 figures/*.png) drawn with cairo, from plain data.
//
//   particles_by_set.png   particles coloured by set with the flow front φ = 0.5, one panel per
//                          injection time (paper Fig. 5)
//   trajectories_set1.png  paths of the first set (Fig. 6); compare_trajectories_set1.png overlays
//                          two runs (first run red, second green, as the paper's Newtonian and
//                          shear-thinning runs)
//   shear_rate.png         γ̇ at the last output time with perturbed-velocity (u − U, v) arrows,
//                          particles as circles, air (φ < 0.5) white (Figs. 7–8)
//   front.png              front_x_center, front_x_wall and ∫φ against t with initial + Q t
//
// Where the data comes from. Both the end of a run (OutputWriter::on_finish) and `moldfill
// figures OUTDIR` draw from the files of the output directory, so the two give the same pictures:
//   particles.csv                  positions and sets at every output time
//   front.csv                      the front diagnostics
//   figures/front_contours.csv     `t,x0,y0,x1,y1`: the segments of the φ = 0.5 contour (marching
//                                  squares on the nodal φ of the .vtu lattice) at every output time
//   figures/last_state.bin         the nodal u, v, γ̇, φ on the Q2 lattice and the particles (with
//                                  radii) of the last output time, overwritten at every output
//   summary.json (resolved_case)   L, H, U, d, the injection interval, the particle radius (only
//                                  for `moldfill figures`; the run itself has its Case)
// The two figures/ data files are written by OutputWriter at every output time whatever
// output.figures says (small next to the .vtu), so a run drawn without figures can be drawn later.
//
// last_state.bin layout (host byte order): "MFSTATE1", int32 step, n_cols, n_rows, n_particles,
// float64 t, length, height, inlet_velocity; float64 u, v, shear_rate, phi [n_cols·n_rows each,
// point I + n_cols·J at (I·L/(n_cols−1), J·H/(n_rows−1))]; int32 id, set [n_particles];
// float64 x, y, radius [n_particles].
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/vtk.h"
#include "mesh/Grid.h"
#include "particles/ParticleSet.h"
#include "sim/Case.h"

namespace moldfill::io {

// --- plain data ------------------------------------------------------------------------------

/// What the figures need to know about a run.
struct FigureRunInfo {
  std::string name = "run";   ///< case name
  std::string label = "run";  ///< legend label, e.g. "paper-newtonian (newtonian)"
  double length = 1, height = 1;
  bool filling = false;
  double inlet_velocity = 0;  ///< U (0 without filling)
  double buffer_length = 0;   ///< d (0 without filling)
  std::optional<double> injection_interval;
  double particle_radius = 0.025;  ///< for particles that are not in the last state
};

/// One row of particles.csv (the columns the figures use).
struct ParticleRow {
  double t = 0;
  int id = 0, set = 0;
  double x = 0, y = 0;
};

struct Disc {
  int id = 0, set = 0;
  double x = 0, y = 0, r = 0;
};

struct Segment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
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

/// Nodal fields on the regular lattice of n_cols × n_rows points covering [0, L] × [0, H].
struct FieldSnapshot {
  double t = 0;
  int step = 0;
  double length = 1, height = 1, inlet_velocity = 0;
  int n_cols = 0, n_rows = 0;
  std::vector<double> u, v, shear_rate, phi;  ///< phi ≡ 1 without filling
  std::vector<Disc> particles;
  int n_points() const { return n_cols * n_rows; }
};

/// Everything the figures of one run are drawn from.
struct RunData {
  FigureRunInfo info;
  std::vector<ParticleRow> particles;  ///< particles.csv in file order
  std::vector<FrontContour> contours;  ///< by time
  std::vector<FrontRow> front;
  std::optional<FieldSnapshot> last;
};

/// One panel of particles_by_set.png.
struct ParticlePanel {
  double t = 0;
  std::vector<Disc> discs;
  std::vector<Segment> front;
};

/// Trajectories of one run: one polyline per particle (points in time order).
struct TrajectorySet {
  std::string label;
  std::array<double, 3> colour{0.85, 0.1, 0.1};
  double radius = 0.025;
  std::vector<std::vector<std::array<double, 2>>> paths;
};

// --- from the solver's data ------------------------------------------------------------------

/// The info of a case (U, d, interval, radius, label) as the figures use it.
FigureRunInfo figure_run_info(const sim::Case& c);
/// The same from summary.json's resolved_case (the case dumped as JSON).
FigureRunInfo figure_run_info(const nlohmann::json& resolved_case);

/// Segments of the level contour of the lattice field f (n_cols × n_rows, point I + n_cols·J,
/// spacing dx, dy) by marching squares; saddles resolved by the cell mean.
std::vector<Segment> level_contour(const std::vector<double>& f, int n_cols, int n_rows, double dx, double dy,
                                   double level = 0.5);

/// The snapshot of nodal fields (from nodal_fields) and particles at one output time.
FieldSnapshot field_snapshot(const NodalFields& f, double t, int step, double length, double height,
                             double inlet_velocity, const particles::ParticleSet& p);

void write_field_snapshot(const std::string& path, const FieldSnapshot& s);
/// @throws std::runtime_error for a missing, truncated or foreign file.
FieldSnapshot read_field_snapshot(const std::string& path);

// --- the figures -----------------------------------------------------------------------------

/// The panels of particles_by_set.png: the output times that are multiples of the injection
/// interval (every output time without injection), at most max_panels of them (evenly thinned,
/// first and last kept), particles from particles.csv with the radii of the last state.
std::vector<ParticlePanel> particle_panels(const RunData& d, int max_panels = 9);
/// First-set paths (set == 1, by id, in time order; split where a periodic wrap jumps).
TrajectorySet first_set_trajectories(const RunData& d, std::array<double, 3> colour);

/// The colour of set s in every picture (SPEC §4: 1 red, 2 green, 3 blue, then a fixed palette).
std::array<double, 3> set_colour(int set);

/// Pixel position of the data point (x, y) in panel k of particles_by_set.png with n panels.
std::array<double, 2> particles_by_set_pixel(const FigureRunInfo& info, int n_panels, int k, double x,
                                             double y);

/// Writers: each draws one PNG; throws std::runtime_error when cairo fails to write it.
void draw_particles_by_set(const std::string& png, const FigureRunInfo& info,
                           const std::vector<ParticlePanel>& panels);
void draw_trajectories(const std::string& png, const FigureRunInfo& info,
                       const std::vector<TrajectorySet>& runs, const std::string& title);
/// @param[in] percentile  the colour bar is clipped at this percentile of γ̇ over the fluid
void draw_shear_rate(const std::string& png, const FigureRunInfo& info, const FieldSnapshot& s,
                     double percentile = 99);
/// One or more runs' front.csv (the expected-volume line V(0) + Q t of each run that fills).
void draw_front(const std::string& png, const std::vector<FigureRunInfo>& infos,
                const std::vector<std::vector<FrontRow>>& fronts);

/// Reads the data of a finished run in outdir (summary.json needed unless info is given).
/// @throws std::invalid_argument when outdir holds no run (neither summary.json nor particles.csv
///         nor front.csv), or without info and summary.json.
RunData load_run(const std::string& outdir, std::optional<FigureRunInfo> info = std::nullopt);

/// Draws every figure of d into figdir (created); returns the paths written. A figure whose data
/// is missing (no particles, no last state) is skipped.
std::vector<std::string> draw_run_figures(const RunData& d, const std::string& figdir);

/// `moldfill figures OUTDIR [--compare OTHER]`: redraws OUTDIR/figures/*.png; with compare, also
/// OUTDIR/figures/compare_trajectories_set1.png and compare_front.png (OUTDIR's run red, OTHER's
/// green). Prints the files written; returns 0.
/// @throws std::invalid_argument when OUTDIR (or OTHER) holds no finished run.
int figures_command(const std::string& outdir, const std::optional<std::string>& compare);

}  // namespace moldfill::io
