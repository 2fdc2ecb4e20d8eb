// Lubrication for unresolved gaps (docs/method.md "Unresolved gaps"): the 2D Stokes lubrication
// resistance between a ring and a plane wall and between two rings, added to the rigid-ring rows of
// the Stokes system below a gap of cutoff × R, where the grid's rows do not resolve the gap.
//
// Per unit length, for two cylinders of radii a₁, a₂ (a wall: a₂ → ∞) at surface gap δ ≪ a*, with
// a* = a₁a₂/(a₁ + a₂) (a for a wall), viscosity μ, n the unit vector from 1 to 2 and t = (n_y, −n_x),
// the classical lubrication asymptotics (Reynolds' thin-gap equation with the gap
// h(s) = δ + s²/(2a*); Jeffrey & Onishi 1981, Q. J. Mech. Appl. Math. 34, 129, for the
// cylinder–plane case, whose leading terms these are; Kim & Karrila 1991, "Microhydrodynamics",
// ch. 9, for the method) give, for the relative motion of the surfaces at the gap,
//
//   squeeze      g_n = (U₂ − U₁)·n                                r_n = 3√2 π μ (a*/δ)^{3/2}
//   shear        g_t = (U₁ − U₂)·t − a₁ω₁ − a₂ω₂                  r_t = √2 π μ (a*/δ)^{1/2}
//   rolling      g_r = (α − κ)(U₁ − U₂)·t − a₁ω₁ + a₂ω₂           r_r = √2 π μ (a*/δ)^{1/2}
//
// with α = a₁/(a₁ + a₂), κ = a₂/(a₁ + a₂) (a wall: α − κ = −1, a₂ω₂ = 0), and the loads on the
// bodies −Gᵀ diag(r_n, r_t, r_r) G v, G the 3 × 6 map of v = (U₁, V₁, ω₁, U₂, V₂, ω₂) to
// (g_n, g_t, g_r) (for a pair with the lever arms a₁ + δ/2, a₂ + δ/2 to the gap's midpoint in
// place of a₁, a₂ in g_t, g_r and α, κ: the same at the leading order, and exactly zero on the
// pair's rigid rotations). (g_t² + g_r² = 2[(αΔU − a₁ω₁)² + (κΔU − a₂ω₂)²] with ΔU = (U₁ − U₂)·t, the
// dissipation of the thin-gap flow; for a wall that is a force −2√2πμ(a/δ)^{1/2}(U − U_wall)·t and
// a torque −2√2πμa²(a/δ)^{1/2}ω, uncoupled at this order.) G vanishes on the rigid motions of the
// pair, so the matrix is symmetric positive semi-definite and conserves momentum. Below the cutoff
// each r is replaced by r(δ) − r(δ_c), δ_c = cutoff × min(a₁, a₂) (continuous there, positive
// below), and δ by max(δ, min_gap_fraction × min(a₁, a₂)) (the resistance of an overlap stays
// finite). The derivation and the check against body-fitted resistances: docs/method.md,
// tests/verification/lubrication_test.cpp.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "mesh/Grid.h"
#include "stokes/BoundaryConditions.h"

namespace moldfill::stokes {

struct RigidRings;

/// particles.lubrication
struct LubricationSpec {
  bool enabled = false;
  double cutoff = 0.5;  ///< on below a gap of cutoff × R (R the smaller radius; a wall: the ring's)
};

/// The smallest gap the resistances see, as a fraction of the smaller radius.
inline constexpr double lubrication_min_gap_fraction = 1e-3;

/// The three resistances (r_n, r_t, r_r) per unit length and unit viscosity at gap delta, radii a1
/// and a2 (a2 <= 0: a plane wall), unshifted (no cutoff).
std::array<double, 3> lubrication_resistance(double a1, double a2, double delta);

/// The same shifted by the cutoff: r(max(δ, δ_min)) − r(δ_c) per mode, 0 where that is not positive
/// (δ ≥ δ_c); delta_c = cutoff × min(a1, a2) (a wall: cutoff × a1).
std::array<double, 3> lubrication_resistance_below(double a1, double a2, double delta, double cutoff);

/// One lubricated gap: ring a and ring b, or ring a and a wall (b = −1).
struct LubricationLink {
  int a = 0, b = -1;
  double gap = 0;        ///< surface gap δ (before the clamp)
  double viscosity = 0;  ///< η* at the gap's midpoint
  /// G (3 × 6, rows g_n, g_t, g_r over (U_a, V_a, ω_a, U_b, V_b, ω_b)) and the resistances times the
  /// viscosity; for a wall the last three columns act on its velocity (U_w, V_w, 0).
  std::array<std::array<double, 6>, 3> G{};
  std::array<double, 3> r{};
  std::array<double, 3> wall_velocity{0, 0, 0};
  /// K = Gᵀ diag(r) G (6 × 6, row-major): the loads on a and b are −K v.
  std::array<double, 36> matrix() const;
};

/// The links of the rings' gaps below the cutoff: pairs (x wrapped with periodic_x) and the walls
/// y = 0 and y = H where the wall node nearest the gap holds both velocity components (no-slip or a
/// given velocity: none on dry walls), relative to that node's velocity. The viscosity is the mean
/// of eta_q (η* at the quadrature points, StokesSystem::solve's) over the element holding the gap's
/// midpoint. Rings whose centres lie outside the domain are skipped.
std::vector<LubricationLink> lubrication_links(const mesh::Grid& grid, const VelocityConstraints& bc,
                                               const RigidRings& rr, double cutoff,
                                               std::span<const double> eta_q);

/// The lubrication load on every ring (fx, fy, torque), −K v summed over the links, with the rings'
/// velocities as they are in rr (solved or prescribed).
std::vector<std::array<double, 3>> lubrication_loads(const RigidRings& rr);

}  // namespace moldfill::stokes
