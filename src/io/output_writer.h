// The run's output directory (docs/method.md §5) as a sim::Observer: probes.csv and fields.pvd +
// fields/*.vtu at output times, log.csv at every step, summary.json at the end.
//
//   auto dir = prepare_output_dir(outdir, overwrite);
//   io::OutputWriter out(c, grid, outdir, resolved_case_json);
//   ... run with &out as an observer; before on_finish the simulation fills
//   out.summary().final_fluid_volume etc.
#pragma once

#include <array>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv.h"
#include "io/output_dir.h"  // prepare_output_dir
#include "io/summary.h"
#include "io/vtk.h"
#include "mesh/Grid.h"
#include "particles/wall_contacts.h"
#include "sim/Case.h"
#include "sim/State.h"

namespace moldfill::io {

/// The flow and mixture quantities at one point.
struct PointSample {
  double u = 0, v = 0, p = 0, phi = 1, shear_rate = 0, viscosity = 0;
  double temperature = 1;  ///< θ (1 without thermal)
};

/// Samples the state at (x, y). u, v from the element Grid::locate finds (continuous anyway);
/// p, φ, γ̇ and η* (discontinuous) are the means of the traces of every element whose closed
/// rectangle holds the point (1, 2 or 4, across the periodic seam too), as in the .vtu.
/// η* = mixture(η_f(γ̇_e), η_air, φ_e) per element, then averaged; φ = 1 without State::phi.
/// @throws std::out_of_range for a point outside the domain.
PointSample sample_point(const sim::Case& c, const mesh::Grid& grid, const sim::State& s, double x, double y);

/// The probe points of a case in probes.csv order: "p0", "p1", … then "l<k>:<m>" for point m of
/// line k (n equally spaced points from `from` to `to` inclusive).
struct ProbePoint {
  std::string name;
  double x = 0, y = 0;
};
std::vector<ProbePoint> probe_points(const sim::OutputSpec& out);

class OutputWriter : public sim::Observer {
 public:
  static constexpr const char* probe_columns = "t,probe,x,y,u,v,p,phi,shear_rate,viscosity";
  /// probes.csv and particles.csv with thermal: one more column at the end
  static constexpr const char* temperature_column = "temperature";
  static constexpr const char* front_columns = "t,fluid_volume,front_x_center,front_x_wall";
  /// thermal runs: per output time and station (thermal/frozen_layer.h)
  static constexpr const char* frozen_columns =
      "t,x,frozen_bottom,frozen_top,bulk_temperature,wall_heat_flux_bottom,wall_heat_flux_top";
  static constexpr const char* log_columns =
      "step,t,seconds,picard_iterations,n_particles,overlaps,wall_penetrations,points_outside,"
      "dropped_points,skipped_injections";
  /// wall_contacts.csv: each particle's first step at each wall and level (particles/wall_contacts.h)
  static constexpr const char* wall_contact_columns = "t,step,id,set,wall,level,threshold,x,y,gap";

  /// Opens (truncating, or appending when append is true: a restart) probes.csv and log.csv in
  /// outdir, creating outdir and outdir/fields as needed. Call prepare_output_dir first for a
  /// new run; for a restart, trim the tables (drop_csv_rows_from) before constructing.
  OutputWriter(const sim::Case& c, const mesh::Grid& grid, std::string outdir, nlohmann::json resolved_case,
               bool append = false);

  void on_solve(const sim::State& s) override;
  void on_output(const sim::State& s) override;
  void on_step(const sim::StepStats& st) override;
  void on_finish(const sim::State& s, const std::vector<sim::StepStats>& steps) override;

  /// The summary written by on_finish; fill the caller's numbers (volumes, φ range, area
  /// fraction, linear-solver statistics, ...) before. on_finish fills steps, timing, Picard and
  /// diagnostic counts from the step statistics, and wall_time if unset.
  SummaryData& summary() { return summary_; }
  const std::string& outdir() const { return outdir_; }

 private:
  sim::Case case_;
  mesh::Grid grid_;
  std::string outdir_;
  std::vector<ProbePoint> probes_;
  CsvWriter probes_csv_, log_csv_, front_csv_;
  std::optional<CsvWriter> frozen_csv_;  // thermal runs
  PvdCollection fields_pvd_;
  SummaryData summary_;
  std::vector<sim::StepStats> previous_steps_;  // a restart: the steps before it, from log.csv
  std::chrono::steady_clock::time_point started_;

  // --- particles and the figures' data (io/particles_output.h, io/front_contour.h, io/last_state.h)
  // particles.csv at every output; particles.pvd + particles/*.vtp with output.fields when the
  // case has particles; figures/front_contours.csv and figures/last_state.bin at every output
  // (figures/*.png are drawn from them at the end by figures::FiguresAtFinish).
  void write_particles_and_figure_data(const sim::State& s);
  bool append_ = false;
  CsvWriter particles_csv_;
  PvdCollection particles_pvd_;
  std::optional<CsvWriter> contours_csv_;  // opened at the first output (trimmed on a restart)
  // wall_contacts.csv at every step (a restart: trimmed by the caller, its events remembered here;
  // none for the restart of a run whose steps before the checkpoint wrote none: an older version)
  particles::FirstWallContacts wall_contacts_;
  std::optional<CsvWriter> wall_contacts_csv_;
};

}  // namespace moldfill::io
