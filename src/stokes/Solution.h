// The discrete flow: Q2 velocity at the grid's Q2 nodes and P1disc pressure per element, plus the
// pointwise quantities derived from it (velocity gradient, shear rate γ̇ = (2 D:D)^½).
#pragma once

#include <array>
#include <vector>

#include "fe/Elements.h"
#include "mesh/Grid.h"

namespace moldfill::stokes {

struct FlowSolution {
  /// u at node n is velocity[2n], v is velocity[2n + 1] (n a Grid Q2 node index).
  std::vector<double> velocity;
  /// Pressure dofs, 3 per element e: pressure[3e + k], k as in fe::P1disc.
  std::vector<double> pressure;
};

/// Velocity, its gradient and pressure at a point.
struct PointValue {
  double u = 0, v = 0, p = 0;
  double dudx = 0, dudy = 0, dvdx = 0, dvdy = 0;
  /// γ̇ = (2 D:D)^½ = sqrt(2 ux² + 2 vy² + (uy + vx)²)
  double shear_rate() const;
};

/// Evaluate the solution inside element (i, j) at reference point (xi, eta).
PointValue evaluate(const mesh::Grid& grid, const FlowSolution& s, int i, int j, double xi, double eta);
/// Evaluate at a physical point (located with Grid::locate, i.e. upper/right element on edges).
PointValue evaluate(const mesh::Grid& grid, const FlowSolution& s, double x, double y);

/// ∫ γ̇² dx = ∫ 2 D(u):D(u) dx over the grid (3 × 3 Gauss points per element, exact for the Q2
/// velocity on the grid's rectangles): the rate of work per unit viscosity of a Newtonian flow.
double strain_rate_energy(const mesh::Grid& grid, const FlowSolution& s);

}  // namespace moldfill::stokes
