// Rigid circular particles (docs/method.md §1): centre X_i, radius R_i, angle Θ_i, velocity U_i, ω_i.
// A free particle is force- and torque-free (U_i, ω_i unknowns of the flow solve); a prescribed
// one has given U_i, ω_i and carries the hydrodynamic load (fx, fy, torque) reported by the solve.
// Structure of arrays; particle i is index i, its stable identity is id[i].
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mesh/Grid.h"
#include "particles/geometry.h"

namespace moldfill::particles {

enum class Motion { free, prescribed };

struct ParticleSet {
  std::vector<int> id, set;
  std::vector<double> x, y, radius, theta;
  std::vector<double> u, v, omega;                 // U^n, ω^n from the last solve (or prescribed)
  std::vector<double> u_prev, v_prev, omega_prev;  // U^{n−1}, ω^{n−1} for AB2
  std::vector<char> has_history;                   // 0: first step (forward Euler)
  std::vector<Motion> motion;
  std::vector<int> n_points;           // collocation points M_i
  std::vector<double> fx, fy, torque;  // load of the fluid on the ring (prescribed)

  int size() const { return static_cast<int>(x.size()); }
  /// The shape of particle i (every particle is a Circle today), for every geometric question.
  Circle shape(int i) const { return Circle{radius[i]}; }
  std::array<double, 2> centre(int i) const { return {x[i], y[i]}; }
  /// Appends a particle; returns its index.
  int add(int id_, int set_, double x_, double y_, double r, int m, Motion mo = Motion::free,
          std::array<double, 2> vel = {0, 0}, double om = 0);
  /// Removes particle i (order of the others kept).
  void remove(int i);
};

/// The period of the x direction for the geometry's wrap: the grid's length when it is periodic, else 0.
inline double x_period(const mesh::Grid& grid) { return grid.periodic_x() ? grid.length() : 0.0; }

/// Default number of collocation points: M = ⌈8 R / h_e⌉ (about one per element crossed), h_e the
/// smaller element side, at least 4. On graded rows hy is the largest row (so h_e = h_x unless every
/// row is finer than h_x), not the wall row.
int default_collocation_points(double radius, double hx, double hy);

/// X^{n+1} = X^n + Δt (3/2 U^n − 1/2 U^{n−1}) (AB2), forward Euler on a particle's first step;
/// the same for θ with ω. Prescribed particles move with their velocity too. Then shifts U^n into
/// the history. With periodic_x the centres are wrapped into [0, L).
void advance_positions(ParticleSet& p, double dt, const mesh::Grid& grid);

/// Overlap and wall-penetration diagnostics of one configuration.
struct ContactReport {
  int overlaps = 0;           // pairs with |X_i − X_j| < R_i + R_j
  double worst_overlap = 0;   // max of R_i + R_j − |X_i − X_j|
  int wall_penetrations = 0;  // particles with y − R < 0 or y + R > H
  double worst_penetration = 0;
  std::vector<std::array<int, 2>> overlapping_pairs;  // ids
};
/// O(N) with a cell list; periodic in x when the grid is.
ContactReport detect_contacts(const ParticleSet& p, const mesh::Grid& grid);

}  // namespace moldfill::particles
