// The paper's findings in numbers (`moldfill analyze OUTDIR [--compare OTHER]`, docs/method.md),
// computed from the files of a finished filling run (rundata::load_run: particles.csv, front.csv,
// figures/last_state.bin, summary.json) so that users get the same numbers for their own runs.
// analyze() returns them typed (RunAnalysis); analysis.json (analysis_json) and the figures
// (figures/analysis_figures.h) are both made from that.
//
// Definitions (D = 2R the particle diameter, H the gap height, d the buffer length):
//   near the front     a first-set particle with x ≥ front_x_center(t) − H (one gap height behind
//                      the centre-line front, front.csv) at the output time t.
//   near a wall        the particle's centre within one diameter of the wall: min(y, H − y) ≤ D.
//   wall order         Spearman's rank correlation of x against the set number over the particles
//                      near each wall past the buffer zone (x ≥ d, where the walls are the mold's)
//                      at the analysis time, leaving out the particles that were near a wall from
//                      their first output on (injected there: they creep along the wall from the
//                      gate without passing the front). +1: every older set nearer the gate, the
//                      paper's "chronological order" of fountain-flow deposits. Each set's band
//                      along each wall: x from the 10th to the 90th percentile, its width, min, max.
//   newer in the core  Spearman's correlation of |y − H/2| against the set number in cross-sections
//                      of width `slice_width` (negative: newer sets nearer the centre line); the
//                      particle-count-weighted mean over the sections with ≥ 5 particles.
//   profiles           the gap-wise area fraction of particles with centres in x ± window/2, from
//                      the exact area of each disc in each of `profile_bins` strips across the gap.
//   wall arrival       the first output time at which a particle is near a wall; particles near a
//                      wall from their first output on are flagged started_near_wall.
//   shear rate         the nodal γ̇ of the last state (figures/last_state.bin) over the fluid
//                      (φ ≥ 0.5) outside the particles (distance to every centre > R) and past the
//                      buffer zone (x ≥ d): mean, percentiles and a histogram of log10 γ̇.
//   maxima around particles   for each particle at least 3R from the walls, the buffer zone and
//                      the air, whose ring at 3R has a mean γ̇ below the fluid median (a low-shear
//                      region): the local maxima of γ̇ on the ring r = 1.5R (72 points, bilinear in
//                      the lattice, low-passed to Fourier modes 0–4), as angles from the flow direction +x;
//                      their distance to the nearest of ±45°, ±135° (uniform angles: mean 22.5°, 1/3 within
//                      15°).
//                      The same for the particles in sheared regions (ring mean ≥ the median).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/measures.h"
#include "rundata/RunData.h"

namespace moldfill::analysis {

using rundata::FieldSnapshot;
using rundata::RunData;
using rundata::RunInfo;

struct Options {
  std::optional<double> at;                  ///< analysis time (default: the last output time)
  std::string write_to;                      ///< where the results go (default: OUTDIR itself)
  std::vector<double> front_times{3, 4, 7};  ///< times of the first-set-near-front counts
  std::vector<double> profile_x;             ///< default: 2, 4, 6, 8 where the fluid is at `at`
  double profile_window = 1.0;
  int profile_bins = 10;
  double slice_width = 1.0;
};

/// Spearman's rank correlation (average ranks for ties); NaN with fewer than 3 pairs or when one
/// variable is constant.
double spearman(const std::vector<double>& a, const std::vector<double>& b);

/// The q-quantile (0 ≤ q ≤ 1) of v by linear interpolation between order statistics; NaN if empty.
double quantile(std::vector<double> v, double q);

/// Area of the disc of radius r centred at yc between the lines y = a and y = b (a ≤ b).
double disc_area_between(double yc, double r, double a, double b);

struct NearFront {
  double t = 0, front_x_center = 0;
  int n_first_set = 0, n_near = 0;
  double fraction = 0;
  /// The same restricted to the core |y − H/2| < H/4 (the fountain's inflow, away from both walls):
  /// n_near_core of the n_first_set (fraction_core = n_near_core / n_first_set).
  int n_near_core = 0;
  double fraction_core = 0;
};
/// At every output time of the run that has both a front row and particle rows.
std::vector<NearFront> first_set_near_front(const RunData& d);

struct WallBand {
  int set = 0;
  std::string wall;  ///< "bottom" or "top"
  int n = 0;
  double x_min = 0, x_p10 = 0, x_median = 0, x_p90 = 0, x_max = 0;
  double width() const { return x_p90 - x_p10; }
};
struct WallOrder {
  double t = 0;
  int n_bottom = 0, n_top = 0;
  int n_started_near_wall = 0;  ///< near a wall at t but left out (injected there)
  double rank_corr_bottom = 0, rank_corr_top = 0, rank_corr_both = 0;
  std::vector<WallBand> bands;  ///< by wall, then set
  /// Fraction of pairs of near-wall particles (same wall, different sets) whose x order is against
  /// the set order (0: perfectly chronological, older nearer the gate; 0.5: no order).
  double discordant_pairs = 0;
  /// Mean band width() along each wall over the sets with at least 3 near-wall particles (NaN: none).
  double mean_band_width_bottom = 0, mean_band_width_top = 0;
};
WallOrder wall_order(const RunData& d, double t);

struct CoreSlice {
  double x0 = 0, x1 = 0;
  int n = 0;
  double rank_corr = 0;  ///< NaN with fewer than 5 particles or one set only
};
struct CoreOrder {
  double t = 0;
  std::vector<CoreSlice> slices;
  double mean_rank_corr = 0;  ///< count-weighted over slices with a correlation
  int n_slices_used = 0, n_slices_negative = 0;
};
CoreOrder newer_in_core(const RunData& d, double t, double slice_width);

struct Profile {
  double x = 0, window = 0;
  int n_particles = 0;
  std::vector<double> y, area_fraction;  ///< strip centres and fractions
};
Profile concentration_profile(const RunData& d, double t, double x, double window, int bins);

struct Arrival {
  int id = 0, set = 0;
  double t_first = 0;  ///< first output time of the particle
  double t = 0, x = 0, y = 0;
  std::string wall;
  bool started_near_wall = false;
};
/// Every particle that comes near a wall, in the order of arrival (t, then id).
std::vector<Arrival> wall_arrivals(const RunData& d);

struct ShearStats {
  double t = 0;
  int n_points = 0;
  double mean = 0, p10 = 0, p50 = 0, p90 = 0, p99 = 0, max = 0;
  std::vector<double> log10_edges, fraction;  ///< histogram of log10 γ̇ (fractions of the fluid area)
};
/// γ̇ over the lattice points in the fluid (φ ≥ 0.5, outside particles, past the buffer), the points
/// counted alike. On graded rows the lattice is first resampled on uniform rows as fine as its finest
/// spacing (linear in y between its rows), so that the statistics are those of the area;
/// area_weighted = false counts the graded lattice's own points alike (for tests: that
/// over-represents the walls).
ShearStats shear_stats(const FieldSnapshot& s, const RunInfo& info, bool area_weighted = true);

struct RingMaxima {
  int n_particles_used = 0, n_maxima = 0;
  double ring_radius = 0;
  double mean_distance_to_diagonal = 0;  ///< degrees, uniform: 22.5
  double fraction_within_15 = 0;         ///< uniform: 1/3
  std::vector<double> angles;            ///< degrees in [0, 360)
  /// Counts of angles in the 36 bins [10 k, 10 (k + 1)) degrees.
  std::vector<double> angle_histogram_10deg() const;
};
/// @param median     the fluid's median γ̇ (ShearStats::p50): the low-shear threshold
/// @param low_shear  particles whose 3R ring mean is below the median (true, the issue's
///                   "low-shear regions") or at or above it (false: sheared particles, as in the
///                   paper's "like the suspended particle subject to the simple shear flow")
RingMaxima shear_maxima_around_particles(const FieldSnapshot& s, const RunInfo& info, double median,
                                         bool low_shear = true);

/// The raw γ̇ samples (72, from θ = 0) on the ring r = 1.5R of each particle that
/// shear_maxima_around_particles selects with the same arguments (its 3R ring in the fluid, clear
/// of walls, buffer and outlet; mean below / at or above the median).
std::vector<std::vector<double>> ring_samples(const FieldSnapshot& s, const RunInfo& info, double median,
                                              bool low_shear = true);

/// Bilinear interpolation of a lattice field of s at (x, y) (clamped to the domain).
double lattice_value(const FieldSnapshot& s, const std::vector<double>& f, double x, double y);

/// first_set_near_front at one of Options::front_times; value empty when the run has no output then.
struct NearFrontAt {
  double t = 0;
  std::optional<NearFront> value;
};

struct SetArrivals {
  int set = 0;
  int n_particles = 0, n_arrived = 0, n_started_near_wall = 0;  ///< arrived: not counting those started there
  double median_time_after_injection = 0, first_time_after_injection = 0, median_x = 0;  ///< NaN: none
};

/// The wall arrivals up to the analysis time.
struct ArrivalSummary {
  double up_to_t = 0;
  int n_events = 0;
  std::vector<SetArrivals> per_set;
};

/// The findings about the particles at the analysis time.
struct ParticleFindings {
  double analysis_time = 0, last_output_time = 0;
  std::vector<NearFrontAt> near_front_at;  ///< at Options::front_times
  std::vector<NearFront> near_front;       ///< at every output time
  WallOrder wall_order;
  CoreOrder core;
  double slice_width = 0;
  std::vector<Profile> profiles;
  ArrivalSummary arrivals;
};

/// The shear rate of the last state and its maxima around the particles.
struct ShearFindings {
  ShearStats stats;
  RingMaxima low_shear, high_shear;  ///< particles whose 3R ring mean is below / at or above the median
  RingPhase low_shear_phase, high_shear_phase;  ///< the 4th-mode phase on the same rings (measures.h)
};

// --- thermal runs with a frozen layer (analysis/thermal_analysis.cpp) ---------------------------
//   skin thickness     frozen.csv's frozen_bottom / frozen_top at its stations; along the mold at
//                      time t piecewise linear in x through 0 at the buffer zone's end d, the stations
//                      with a value, and 0 at the wetted front front_x_wall(t) (a fresh contact has
//                      no skin yet)
//   against the skin   the particles' distance to the wall replaced by their distance to the skin's
//                      edge: y − δ_bottom(x, t) in the lower half, H − δ_top(x, t) − y in the upper;
//                      the wall arrivals and the wall order of the isothermal analysis recomputed
//                      with it (near the skin: within D of its edge)
//   in contact         at the last state: the gap from a particle's surface to the θ = θ_nf contour
//                      of the melt (the skin's edge, found along the particle's vertical line in the
//                      lattice from each wall) below R

/// The frozen thickness at one station over time (frozen.csv; NaN where the melt had not come).
struct SkinSeries {
  double x = 0;
  std::vector<double> t, bottom, top;
};
struct SkinContact {
  int id = 0, set = 0;
  double x = 0, y = 0;
  std::string wall;
  double skin = 0;  ///< the skin's thickness at x
  double gap = 0;   ///< surface to the skin's edge (negative: the disk reaches into the skin)
};
struct ThermalFindings {
  double no_flow_temperature = 0;
  std::vector<SkinSeries> stations;
  double max_thickness = 0, max_thickness_t = 0, max_thickness_x = 0;  ///< over the stations and times
  // at the last state
  double contact_t = 0;
  int n_particles = 0;
  std::vector<SkinContact> in_contact;  ///< gap below R
  // the isothermal wall findings restated against the skin (at the analysis time)
  WallOrder wall_order_skin;
  ArrivalSummary arrivals_skin;
  int n_arrivals_wall = 0,
      n_arrivals_skin = 0;          ///< wall arrivals to the analysis time: to the wall / to the skin
  double median_arrival_shift = 0;  ///< median over the particles of both of t(wall) − t(skin) (≥ 0: earlier)
};
/// The skin's thickness δ at (x, t) at one wall (above), from the frozen.csv rows of time t.
double skin_thickness(const RunData& d, double t, double x, bool bottom);
/// The thermal findings (empty without frozen.csv or without a frozen layer).
std::optional<ThermalFindings> thermal_findings(const RunData& d, double analysis_time);

/// Everything above for one run.
struct RunAnalysis {
  std::string case_name, label;
  double particle_radius = 0;
  std::optional<ParticleFindings> particles;  ///< empty for a run without particles
  std::optional<ShearFindings> shear;         ///< empty without a last state
  std::optional<ThermalFindings> thermal;     ///< thermal runs with a frozen layer
  std::vector<std::string> data_warnings;     ///< RunData::warnings: what incomplete data left out
  std::optional<Measures> measures;           ///< the threshold-free measures (with particles)
  std::optional<PairedDisplacement> paired;   ///< with a compare run of the same particles (analyze_pair)
  bool has_particles() const { return particles.has_value(); }
};

/// The analysis of one run.
/// @throws std::invalid_argument when opt.at is not an output time of the run.
RunAnalysis analyze(const RunData& d, const Options& opt);

/// analysis.json's "frozen_layer" (thermal runs with a frozen layer).
nlohmann::json thermal_json(const ThermalFindings& f);

/// The per-set summary of arrivals up to t (wall_arrivals of d, the particles of d).
ArrivalSummary summarize_arrivals(const RunData& d, const std::vector<Arrival>& events, double t);

/// The options an analysis was made with (all but write_to), as analysis.json's
/// "analysis_options": a re-analysis is due when they differ from the ones asked for.
nlohmann::json options_json(const Options& opt);

/// analysis.json: runs[0]'s results with "run": dirs[0]; with a second run, its results under
/// "compare" and the ratios of the shear-rate mean and median.
nlohmann::json analysis_json(const std::vector<RunAnalysis>& runs, const std::vector<std::string>& dirs);

/// analysis.json's paired_displacement_to_compare (also each seed's entry of an ensemble's
/// paired_particles).
nlohmann::json paired_json(const PairedDisplacement& p);

/// One run's results as analysis.json holds them.
nlohmann::json to_json(const RunAnalysis& a);

/// wall_arrivals.csv: every event of wall_arrivals(d).
void write_wall_arrivals_csv(const std::string& path, const std::vector<Arrival>& arrivals);

}  // namespace moldfill::analysis
