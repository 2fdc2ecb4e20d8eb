// figures/last_state.bin: the nodal fields and the particles of the last output time, written by
// OutputWriter at every output (overwritten) and read back by rundata::load_run (the shear-rate
// figure and the shear statistics of `moldfill analyze`). One format, its writer and its reader.
//
// Layout (host byte order): "MFSTATE1", int32 step, n_cols, n_rows, n_particles, float64 t,
// length, height, inlet_velocity; float64 u, v, shear_rate, phi [n_cols·n_rows each, point
// I + n_cols·J at (I·L/(n_cols−1), J·H/(n_rows−1))]; int32 id, set [n_particles]; float64 x, y,
// radius [n_particles]; thermal runs append "MFTEMP01" and float64 θ [n_cols·n_rows] (older readers
// stop before it; isothermal files are as before). On graded rows (mesh.wall_cell) "MFSTATE2": the same with
// float64 y [n_rows] (the lattice rows' true y) after inlet_velocity; point I + n_cols·J at (I·L/(n_cols−1),
// y_J).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/vtk.h"
#include "particles/ParticleSet.h"

namespace moldfill::io {

/// A particle as the pictures see it.
struct Disc {
  int id = 0, set = 0;
  double x = 0, y = 0, r = 0;
};

/// Nodal fields on the lattice of n_cols × n_rows points covering [0, L] × [0, H]: uniform columns,
/// rows uniform or (graded rows) at ys.
struct FieldSnapshot {
  double t = 0;
  int step = 0;
  double length = 1, height = 1, inlet_velocity = 0;
  int n_cols = 0, n_rows = 0;
  std::vector<double> u, v, shear_rate, phi;  ///< phi ≡ 1 without filling
  std::vector<double> temperature;            ///< θ (thermal runs); empty: isothermal
  std::vector<Disc> particles;
  /// The rows' y on graded rows (n_rows increasing values from 0 to H); empty: J·H/(n_rows−1).
  std::vector<double> ys;
  int n_points() const { return n_cols * n_rows; }
  /// y of lattice row J.
  double row_y(int J) const { return ys.empty() ? J * (height / (n_rows - 1)) : ys[J]; }
  /// The lattice row J ≤ n_rows − 2 at or below y and the fraction of the way to row J + 1, y clamped
  /// into [0, H] (the bilinear interpolation's row and weight).
  std::pair<int, double> row_at(double y) const;
};

/// s resampled on uniform rows as fine as its finest row spacing (at most 8 n_rows rows, so that very
/// thin wall rows, of little area, do not make it huge), each column linearly interpolated in y (the
/// lattice's own interpolant): its points count alike for the area again (statistics of the area
/// on graded rows: `analyze`, the shear-rate figure's colour scale). s must have rows at ys.
FieldSnapshot on_uniform_rows(const FieldSnapshot& s);

/// The snapshot of nodal fields (from nodal_fields) and particles at one output time.
FieldSnapshot field_snapshot(const NodalFields& f, double t, int step, double length, double height,
                             double inlet_velocity, const particles::ParticleSet& p);

/// Writes s to path (write_file_atomically).
/// @throws std::invalid_argument when a field does not have n_cols·n_rows values.
void write_field_snapshot(const std::string& path, const FieldSnapshot& s);
/// @throws std::runtime_error for a missing, truncated or foreign file.
FieldSnapshot read_field_snapshot(const std::string& path);

}  // namespace moldfill::io
