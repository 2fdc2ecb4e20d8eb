// Time stepping of a transported field f (φ in step 2 of docs/method.md, and any other field
// advected by the same velocity) and the flow-front diagnostics of φ (front.csv).
//
// SSP/TVD-RK3 of Shu & Osher (1988) on df/dt = L(f), L from DgAdvection (u frozen) with the
// field's own InflowFlux:
//
//   f¹     = fⁿ + Δt L(fⁿ)
//   f²     = 3/4 fⁿ + 1/4 (f¹ + Δt L(f¹))
//   fⁿ⁺¹   = 1/3 fⁿ + 2/3 (f² + Δt L(f²))
//
// i.e. the Butcher tableau  c = (0, 1, 1/2),  a21 = 1, a31 = a32 = 1/4,  b = (1/6, 1/6, 2/3).
// Boundary fluxes are integrated with the same b, so, L being affine and conservative,
// ∫fⁿ⁺¹ − ∫fⁿ = Σ_sides (in − out) holds to round-off. What the fluxes mean (φ's fluid_lost: the
// outflow of every side but the inlet, SideFluxes::out_except) is the caller's bookkeeping.
//
// With bounds (docs/limiter.md), each stage is followed by the scaling limiter Λ of limiter.h
// (Zhang & Shu 2010), which keeps the cell means and so the identity above:
//
//   f¹ = Λ(fⁿ + Δt L(fⁿ)),  f² = Λ(3/4 fⁿ + 1/4 (f¹ + Δt L(f¹))),  fⁿ⁺¹ = Λ(1/3 fⁿ + 2/3 (f² + Δt L(f²))),
//
// fⁿ itself limited first (it changes nothing for a limited fⁿ), and Δt also ≤ DgAdvection::bound_dt
// so that every stage's means stay in the bounds (the field's inflow values must lie in them too).
#pragma once

#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "concentration/DgAdvection.h"
#include "concentration/limiter.h"

namespace moldfill::concentration {

struct StepResult {
  int n_substeps = 1;
  int n_substeps_cfl = 1;  ///< the substeps the linear-stability bound alone asks for
  double dt_stable = 0;    ///< the Δt bound used: the CFL one, and with bounds also bound_dt()
  long n_limited = 0;      ///< elements scaled by the limiter, summed over the stages
  SideFluxes flux;         ///< time integrals over the step, per side
};

/// One TVD-RK3 step of size dt, no CFL check; adds the time-integrated fluxes to *flux. Uses op's
/// stage storage (fields sharing op are advanced one after the other). With bounds, the limiter
/// after each stage (f is assumed limited on entry).
/// @return the number of elements the limiter scaled, summed over the three stages
long rk3_step(DgAdvection& op, const InflowFlux& inflow, std::span<double> f, double dt,
              SideFluxes* flux = nullptr, std::optional<Bounds> bounds = std::nullopt);

/// Advance a field by dt with the velocity frozen in op and its inflow data:
/// n_sub = ⌈dt / dt_stable⌉ equal RK3 substeps, dt_stable = stable_dt(), and with bounds
/// min(stable_dt(), bound_dt()).
/// @param[in,out] f    4 values per element
/// @param[in] bounds   the limiter's interval; none: the unlimited scheme
StepResult advance_field(DgAdvection& op, const InflowFlux& inflow, std::span<double> f, double dt,
                         std::optional<Bounds> bounds = std::nullopt);

/// φ = 1 for x < fill_length, 0 elsewhere, L2-projected on Q1disc (exact in uncut elements).
/// @note In the element cut at x = c, t = (c − x₀)/hx, the projection is φ = 4t − 3t² on its left
///       and 3t² − 2t on its right nodes: ∫φ = fill_length·H exactly (the reason to project rather
///       than interpolate), at the price of an over/undershoot up to 1.25/−0.25 at t = 1/2. The
///       reference cases cut on element edges, where the result is the exact 0/1 step.
std::vector<double> project_initial_fill(const mesh::Grid& grid, double fill_length);

/// ∫_Ω φ.
double fluid_volume(const mesh::Grid& grid, std::span<const double> phi);
/// {min, max} of the nodal values.
std::pair<double, double> phi_range(std::span<const double> phi);

/// The largest x where φ on the centre line y = H/2 crosses 0.5. Along the line φ is sampled at the
/// ends of every element (its own traces: φ is linear in x inside an element, and a jump between
/// elements is a crossing at the edge); on an element edge y = H/2 the mean of the two traces.
/// Returns L when φ ≥ 0.5 at the right end of the line, 0 when φ < 0.5 everywhere.
double front_x_center(const mesh::Grid& grid, std::span<const double> phi);

/// φ at every Q2 node (Grid index): the mean of the traces of the elements that share the node
/// (the wetting rule of docs/method.md §1), the Q1 traces evaluated at corners, mid-edges and centres.
std::vector<double> nodal_mean_phi_q2(const mesh::Grid& grid, std::span<const double> phi);

}  // namespace moldfill::concentration
