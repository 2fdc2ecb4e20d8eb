// The paper's pictures (docs/method.md, the outputs' figures/*.png) drawn with cairo from a run's
// data (rundata::RunData):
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
// Both the end of a run (FiguresAtFinish) and `moldfill figures OUTDIR` draw from the files of the
// output directory (rundata::load_run), so the two give the same pictures. The figures' data files
// (figures/front_contours.csv, figures/last_state.bin) are written by io::OutputWriter at every
// output time whatever output.figures says, so a run drawn without figures can be drawn later.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rundata/RunData.h"
#include "sim/Case.h"
#include "sim/State.h"

namespace moldfill::figures {

using rundata::Disc;
using rundata::FieldSnapshot;
using rundata::FrontRow;
using rundata::RunData;
using rundata::RunInfo;
using rundata::Segment;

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

/// The panels of particles_by_set.png: the output times that are multiples of the injection
/// interval (every output time without injection), at most max_panels of them (evenly thinned,
/// first and last kept), particles from particles.csv with the radii of the last state.
std::vector<ParticlePanel> particle_panels(const RunData& d, int max_panels = 9);
/// First-set paths (set == 1, by id, in time order; split where a periodic wrap jumps).
TrajectorySet first_set_trajectories(const RunData& d, std::array<double, 3> colour);

/// The colour of set s in every picture (1 red, 2 green, 3 blue, then a fixed palette).
std::array<double, 3> set_colour(int set);

/// Pixel position of the data point (x, y) in panel k of particles_by_set.png with n panels.
std::array<double, 2> particles_by_set_pixel(const RunInfo& info, int n_panels, int k, double x, double y);

/// Writers: each draws one PNG; throws std::runtime_error when cairo fails to write it.
void draw_particles_by_set(const std::string& png, const RunInfo& info,
                           const std::vector<ParticlePanel>& panels);
void draw_trajectories(const std::string& png, const RunInfo& info, const std::vector<TrajectorySet>& runs,
                       const std::string& title);
/// @param[in] percentile  the colour bar is clipped at this percentile of γ̇ over the fluid
void draw_shear_rate(const std::string& png, const RunInfo& info, const FieldSnapshot& s,
                     double percentile = 99);
/// θ at the last output time (thermal runs: figures/temperature.png; temperature_figure.cpp).
void draw_temperature(const std::string& png, const RunInfo& info, const FieldSnapshot& s);
/// One or more runs' front.csv (the expected-volume line V(0) + Q t of each run that fills).
void draw_front(const std::string& png, const std::vector<RunInfo>& infos,
                const std::vector<std::vector<FrontRow>>& fronts);

/// Draws every figure of d into figdir (created); returns the paths written. A figure whose data
/// is missing (no particles, no last state) is skipped.
std::vector<std::string> draw_run_figures(const RunData& d, const std::string& figdir);

/// Draws outdir/figures/*.png from the run's files when the run finishes and output.figures is
/// true; list it after the io::OutputWriter of outdir among the observers. A failure is a warning:
/// it must not fail a finished run.
class FiguresAtFinish final : public sim::Observer {
 public:
  FiguresAtFinish(const sim::Case& c, std::string outdir);
  void on_finish(const sim::State& s, const std::vector<sim::StepStats>& steps) override;

 private:
  RunInfo info_;
  bool enabled_;
  std::string outdir_;
};

/// `moldfill figures OUTDIR [--compare OTHER]`: redraws OUTDIR/figures/*.png; with compare, also
/// OUTDIR/figures/compare_trajectories_set1.png and compare_front.png (OUTDIR's run red, OTHER's
/// green). Prints the files written; returns 0.
/// @throws std::invalid_argument when OUTDIR (or OTHER) holds no finished run.
int figures_command(const std::string& outdir, const std::optional<std::string>& compare);

}  // namespace moldfill::figures
