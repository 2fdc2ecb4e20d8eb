// Transport of a scalar field f by the frozen Q2 velocity of the step (the pseudo-concentration φ
// of docs/method.md; any other transported field, e.g. a temperature, uses the same operator):
//
//   ∂f/∂t + ∇·(u f) = 0        f: Q1disc per element, u: the frozen Q2 velocity of the step.
//
// Discontinuous Galerkin, conservative form, upwind flux. On each element K and test w ∈ Q1(K):
//
//   ∫_K w ∂f/∂t = ∫_K f u·∇w − ∮_∂K F̂ w,    F̂ = (u·n) f↑,  f↑ = f_K if u·n > 0 else f_neighbour,
//
// with f_neighbour = f_ext(side, s) on an inflow boundary, given per field by the caller (for φ: 1
// on the inlet, 0 elsewhere). Summed over all elements with w = 1 the interior fluxes
// cancel, so d/dt ∫f = −∮_∂Ω F̂ exactly: the field's total changes only by the boundary fluxes,
// whatever ∇·u_h.
//
// Quadrature (Gauss 3 per direction, volume and edges): the volume integrand f u ∂w/∂x has degree
// 1+2+0 = 3 in x and 1+2+1 = 4 in y, the edge integrand (u·n) f w degree 2+1+1 = 4; 3-point Gauss is
// exact to degree 5, so every integral is exact and the discrete operator is the exact Galerkin one.
// (The upwind switch is applied per edge quadrature point, the only non-polynomial ingredient.)
//
// Since u is frozen, L(f) = M⁻¹ r(f) is affine in f: set_velocity() builds, once per step, the 4×4
// volume matrix of each element and the 2×2 upwind matrices of each edge, shared by every field;
// inflow_flux() turns one field's inflow values into the constant part (an InflowFlux), and the
// three RK stages then apply both. The element mass matrix is the same on every element of a row
// (hy the row's height on graded rows) and inverted in closed form:
// M = (hx hy/36) A⊗A with A = [[2,1],[1,2]]  ⇒  M⁻¹ = 4/(hx hy) B⊗B with B = [[2,−1],[−1,2]].
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "mesh/Grid.h"

namespace moldfill::concentration {

/// A field's value outside the domain on the inflow parts of the boundary: f_ext = value(side, s),
/// s the side's coordinate (x on bottom/top, y on left/right). Left/right are never asked with
/// periodic_x.
struct BoundaryInflow {
  std::function<double(mesh::Side side, double s)> value;
};
/// f_ext = value on every boundary.
BoundaryInflow uniform_inflow(double value);
/// f_ext = per_side[side] (indexed by mesh::Side), constant along each side.
BoundaryInflow side_inflow(std::array<double, 4> per_side);

/// The inflow part of one field for the velocity frozen by DgAdvection::set_velocity: the
/// ∫ (u·n)^± ℓa f_ext of every boundary edge (DgAdvection::inflow_flux). Valid until the next
/// set_velocity; rhs() refuses a stale one.
struct InflowFlux {
  std::vector<std::array<double, 2>> edge;  // per boundary edge, in DgAdvection's order
  long velocity_version = -1;
};

/// Boundary fluxes of a field per side (indexed by mesh::Side): in = ∫ f_ext |u·n| where u·n < 0
/// (outward n), out = ∫ f u·n where u·n > 0. Rates in rhs(), time integrals in a StepResult.
struct SideFluxes {
  std::array<double, 4> in{}, out{};
  double net_in() const { return in[0] + in[1] + in[2] + in[3] - out[0] - out[1] - out[2] - out[3]; }
  /// Σ out over every side but `skip` (for φ with skip = the inlet: the step's fluid_lost).
  double out_except(std::optional<mesh::Side> skip) const {
    double sum = 0;
    for (int s = 0; s < 4; ++s)
      if (!skip || s != static_cast<int>(*skip)) sum += out[s];
    return sum;
  }
};

class DgAdvection {
 public:
  /// Weak form of the zero-mean test functions (docs/limiter.md §3). `conservative`: every test
  /// function w takes ∫ f u·∇w − ∮ F̂ w (the scheme above). `mean_conservative`: the constant test
  /// function keeps it (so ∫f is exact), the zero-mean ones w − w̄ take the advective form, i.e. add
  /// ∫_K (w − w̄) f ∇·u_h: a constant f then stays constant wherever ∫_K ∇·u_h = 0.
  enum class Form { conservative, mean_conservative };

  /// CFL factor C in Δt ≤ C / ((2p+1) max(|u|/hx + |v|/hy)), p = 1. Measured stability limit of
  /// Q1disc + upwind + SSP-RK3 (3000-step runs from random data, and the spectrum): C = 1.23 for a
  /// translation along a grid line (the 1D P1 value, CFL 0.409), 1.31–1.94 for diagonal, channel,
  /// cellular and rotating flows (tests/unit/concentration_test.cpp). 1.0 leaves a 19 % margin.
  static constexpr double cfl_factor = 1.0;

  explicit DgAdvection(const mesh::Grid& grid, Form form = Form::conservative);

  /// Freeze u for the step: velocity at all quadrature points → element and edge matrices.
  /// @param velocity  the Q2 velocity, u at node n at [2n], v at [2n + 1] (n a Grid Q2 node index)
  void set_velocity(std::span<const double> velocity);
  /// One field's inflow data for the frozen velocity (call after set_velocity).
  InflowFlux inflow_flux(const BoundaryInflow& inflow) const;
  /// df/dt = L(f) for the frozen velocity and the field's inflow. Adds the boundary flux rates to
  /// *flux when given.
  /// @param[in] f    4 values per element, f[4e + k] (k as in fe::Q1)
  /// @param[out] L   same layout
  void rhs(std::span<const double> f, const InflowFlux& inflow, std::span<double> L,
           SideFluxes* flux = nullptr) const;

  /// max over the quadrature points of |u|/hx + |v|/hy (hy of the point's row; on a horizontal edge
  /// the smaller of its two rows).
  double cfl_rate() const { return cfl_rate_; }
  /// C / (3 cfl_rate) with C = cfl_factor (infinite for u = 0).
  double stable_dt() const;
  /// max over the elements K of max|u| on K's vertical edges / hx + max|v| on its horizontal edges
  /// / hy (K's row height), at the edge quadrature points (the points the fluxes use).
  double bound_rate() const { return bound_rate_; }
  /// 1 / (2 bound_rate): the forward-Euler (RK stage) step under which the cell means of the next
  /// stage are convex combinations of traces and inflow values (docs/limiter.md §2), infinite for
  /// u = 0.
  double bound_dt() const;
  Form form() const { return form_; }
  const mesh::Grid& grid() const { return grid_; }
  int n_dofs() const { return 4 * grid_.n_elements(); }

  /// RK3 stage storage, sized once (no allocation in the time loop), shared by the fields that are
  /// advanced one after the other with this velocity.
  std::vector<double> stage1, stage2, k;

 private:
  static constexpr int n_edge_points = 3;  // Gauss points per edge
  // Edge with normal n = +x (vertical) or +y (horizontal), from element m to element p; −1 marks
  // the outside. lm/lp: the local Q1 nodes of m/p on the edge, ordered along the edge.
  struct Edge {
    int m = -1, p = -1;
    std::array<int, 2> lm{}, lp{};
    bool vertical = true;
    int boundary = -1;                  // index into boundary_ on the domain boundary
    double P[2][2] = {}, N[2][2] = {};  // ∫ (u·n)⁺ ℓa ℓb, ∫ (u·n)⁻ ℓa ℓb
  };
  // A boundary edge's inflow quadrature: f_ext is asked at (side, s[q]); w[q][a] is the weight of
  // f_ext(s[q]) in ∫ (u·n)^± ℓa f_ext, the sign part of the missing (outside) neighbour.
  struct BoundaryEdge {
    mesh::Side side{};
    double s[n_edge_points] = {};
    double w[n_edge_points][2] = {};
  };
  mesh::Grid grid_;
  std::vector<std::array<double, 16>> Minv_;  // per row kind (mesh::Grid::row_kind)
  std::vector<std::array<double, 16>> V_;     // ∫_K f_l u·∇w_k, V[4k + l]
  std::vector<Edge> edges_;
  std::vector<BoundaryEdge> boundary_;
  double cfl_rate_ = 0, bound_rate_ = 0;
  std::vector<double> edge_u_, edge_v_;  // per element: max|u| on vertical, |v| on horizontal edges
  Form form_;
  long velocity_version_ = -1;  // counts set_velocity calls (-1: none yet)
};

}  // namespace moldfill::concentration
