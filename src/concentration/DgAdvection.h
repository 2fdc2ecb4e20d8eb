// Pseudo-concentration transport, SPEC §1–2:
//
//   ∂φ/∂t + ∇·(u φ) = 0        φ: Q1disc per element, u: the frozen Q2 velocity of the step.
//
// Discontinuous Galerkin, conservative form, upwind flux. On each element K and test w ∈ Q1(K):
//
//   ∫_K w ∂φ/∂t = ∫_K φ u·∇w − ∮_∂K F̂ w,    F̂ = (u·n) φ↑,  φ↑ = φ_K if u·n > 0 else φ_neighbour,
//
// with φ_neighbour = φ_ext(side, s) on an inflow boundary (1 on the inlet, 0 elsewhere: SPEC §1).
// Summed over all elements with w = 1 the interior fluxes cancel, so d/dt ∫φ = −∮_∂Ω F̂ exactly:
// the fluid volume changes only by the boundary fluxes, whatever ∇·u_h.
//
// Quadrature (Gauss 3 per direction, volume and edges): the volume integrand φ u ∂w/∂x has degree
// 1+2+0 = 3 in x and 1+2+1 = 4 in y, the edge integrand (u·n) φ w degree 2+1+1 = 4; 3-point Gauss is
// exact to degree 5, so every integral is exact and the discrete operator is the exact Galerkin one.
// (The upwind switch is applied per edge quadrature point, the only non-polynomial ingredient.)
//
// Since u is frozen, L(φ) = M⁻¹ r(φ) is linear in φ: set_velocity() builds, once per step, the 4×4
// volume matrix of each element and the 2×2 upwind matrices of each edge, which the three RK stages
// then apply. The element mass matrix is the same on the regular grid and inverted in closed form:
// M = (hx hy/36) A⊗A with A = [[2,1],[1,2]]  ⇒  M⁻¹ = 4/(hx hy) B⊗B with B = [[2,−1],[−1,2]].
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "mesh/Grid.h"
#include "stokes/Solution.h"

namespace moldfill::concentration {

/// φ on the inflow parts of the domain boundary. s is the side's coordinate (x on bottom/top, y on
/// left/right). `inlet` is the side whose flux is the filling flow rate: it is left out of
/// fluid_lost (SPEC §1). Left/right are never asked with periodic_x.
struct BoundaryInflow {
  std::function<double(mesh::Side side, double s)> phi_ext;
  std::optional<mesh::Side> inlet;
};
/// The filling problem: φ_ext = 1 on the inlet x = 0, 0 on any other inflow boundary.
BoundaryInflow filling_inflow();
/// φ_ext = value on every boundary, no inlet.
BoundaryInflow uniform_inflow(double value);

/// Boundary fluxes per side (indexed by mesh::Side): in = ∫ φ_ext |u·n| where u·n < 0 (outward n),
/// out = ∫ φ u·n where u·n > 0. Rates in rhs(), time integrals in a StepResult.
struct SideFluxes {
  std::array<double, 4> in{}, out{};
  double net_in() const { return in[0] + in[1] + in[2] + in[3] - out[0] - out[1] - out[2] - out[3]; }
};

class DgAdvection {
 public:
  /// CFL factor C in Δt ≤ C / ((2p+1) max(|u|/hx + |v|/hy)), p = 1. Measured stability limit of
  /// Q1disc + upwind + SSP-RK3 (3000-step runs from random data, and the spectrum): C = 1.23 for a
  /// translation along a grid line (the 1D P1 value, CFL 0.409), 1.31–1.94 for diagonal, channel,
  /// cellular and rotating flows (tests/unit/concentration_test.cpp). 1.0 leaves a 19 % margin.
  static constexpr double cfl_factor = 1.0;

  explicit DgAdvection(const mesh::Grid& grid);

  /// Freeze u for the step: velocity at all quadrature points → element and edge matrices.
  void set_velocity(const stokes::FlowSolution& flow, const BoundaryInflow& inflow);
  /// dφ/dt = L(φ) for the frozen velocity. Adds the boundary flux rates to *flux when given.
  /// @param[in] phi  4 values per element, phi[4e + k] (k as in fe::Q1)
  /// @param[out] L   same layout
  void rhs(std::span<const double> phi, std::span<double> L, SideFluxes* flux = nullptr) const;

  /// max over the quadrature points of |u|/hx + |v|/hy.
  double cfl_rate() const { return cfl_rate_; }
  /// C / (3 cfl_rate) with C = cfl_factor (infinite for u = 0).
  double stable_dt() const;
  const mesh::Grid& grid() const { return grid_; }
  std::optional<mesh::Side> inlet() const { return inlet_; }
  int n_dofs() const { return 4 * grid_.n_elements(); }

  /// RK3 stage storage, sized once (no allocation in the time loop).
  std::vector<double> phi1, phi2, k;

 private:
  // Edge with normal n = +x (vertical) or +y (horizontal), from element m to element p; −1 marks
  // the outside. lm/lp: the local Q1 nodes of m/p on the edge, ordered along the edge.
  struct Edge {
    int m = -1, p = -1;
    std::array<int, 2> lm{}, lp{};
    bool vertical = true;
    double P[2][2] = {}, N[2][2] = {};  // ∫ (u·n)⁺ ℓa ℓb, ∫ (u·n)⁻ ℓa ℓb
    double ext[2] = {};                 // boundary: ∫ (u·n)^± ℓa φ_ext of the missing side
  };
  mesh::Grid grid_;
  std::array<double, 16> Minv_{};
  std::vector<std::array<double, 16>> V_;  // ∫_K φ_l u·∇w_k, V[4k + l]
  std::vector<Edge> edges_;
  double cfl_rate_ = 0;
  std::optional<mesh::Side> inlet_;
};

}  // namespace moldfill::concentration
