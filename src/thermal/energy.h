// The energy equation of docs/method.md §7 in time and at steady state:
//
//   c* (∂θ/∂t + u·∇θ) = (1/Pe) ∇·(k* ∇θ) + (Br/Pe) (1 − χ) η* γ̇²        (χ = 1 inside the disks)
//
// One step tⁿ → tⁿ⁺¹ is a Lie splitting (first order in Δt):
//   1. θ* from θⁿ by the transport operator of φ (DgAdvection with uⁿ frozen, in its mean-conservative
//      form so that a constant θ stays constant) and the same TVD-RK3 stages with the limiter
//      (θ ≥ 0, and θ ≤ 1 without viscous heating);
//   2. θⁿ⁺¹ from θ* by backward Euler on the diffusion and the heating (EnergyOperator: SIPG, implicit,
//      with c*, k* of tⁿ⁺¹), then the limiter once more (SIPG undershoots next to a cold wall; the cell
//      means are kept, so a mean below 0 stays: reported as theta_min).
// With constant coefficients the two parts commute and the splitting adds no error; backward Euler
// makes the step first order (measured: tests/verification/thermal_test.cpp).
//
// The energy identity of the step, exact to round-off by construction of each part:
//   ∫c*ⁿ⁺¹θⁿ⁺¹ − ∫c*ⁿθⁿ = advected (∫θ* − ∫θⁿ: the upwind boundary fluxes of θ)
//                        + diffused (Δt × the boundary heat inflow of the implicit step)
//                        + heating  (Δt × ∫ (Br/Pe)(1 − χ) η* γ̇²)
//                        + capacity (∫(c*ⁿ⁺¹ − 1)θ* − ∫(c*ⁿ − 1)θⁿ + ∫(c*ⁿ⁺¹ − 1)Δθ_limiter:
//                                    zero where c* ≡ 1)
// The capacity term holds ∫(c*ⁿ⁺¹ − c*ⁿ)θ (air and particles moving) and the transport of θ where
// c* ≠ 1 (the advection moves θ, not c*θ); it is reported apart (docs/decisions.md).
#pragma once

#include <span>
#include <vector>

#include "concentration/DgAdvection.h"
#include "concentration/concentration.h"
#include "thermal/EnergyOperator.h"
#include "thermal/Materials.h"
#include "thermal/ThermalSpec.h"

namespace moldfill::thermal {

/// The terms of the energy identity, time-integrated (over a step, or summed over a run).
struct EnergyBudget {
  double advected = 0, diffused = 0, heating = 0, capacity = 0;
  std::array<double, 4> diffused_side{};  ///< diffused per side (mesh::Side)
  EnergyBudget& operator+=(const EnergyBudget& o);
};

struct EnergyStep {
  EnergyBudget budget;
  concentration::StepResult transport;
};

/// ∫ c* θ with the materials mat (3 × 3 Gauss).
double capacity_integral(const Materials& mat, std::span<const double> theta);

/// The heating density (1 − χ) η* γ̇² at the 3 × 3 Gauss points (fe::gauss_square(3) order) from
/// η* γ̇² there: zero inside the disks.
std::vector<double> heating_density(const Materials& mat, std::span<const double> dissipation_q);

/// The limiter's interval for θ: [0, 1], or [0, ∞) with viscous heating.
concentration::Bounds theta_bounds(const ThermalSpec& spec);

/// θ initially: 1 in the fill (the Q1disc φ₀ of the filling, empty: all melt), air.initial elsewhere,
/// i.e. θ₀ = φ₀ + (1 − φ₀) air.initial.
std::vector<double> initial_theta(const mesh::Grid& grid, std::span<const double> phi0,
                                  const ThermalSpec& spec);

/// The mean of θ over the disk of radius R at (x, y) (particles.csv `temperature`): equal-area
/// midpoint rings (8) × 16 angles; x wrapped with periodic_x, y clamped into the channel.
double disk_mean(const mesh::Grid& grid, std::span<const double> theta, double x, double y, double R);

/// One step of size dt (above). op: the velocity uⁿ frozen; inflow: θ's inflow values for it.
/// mat_old: the materials of tⁿ (for the identity); mat_new: those of tⁿ⁺¹ (for the implicit step).
/// dissipation_q: η* γ̇² of uⁿ at the 3 × 3 Gauss points (empty: no heating).
EnergyStep advance_energy(concentration::DgAdvection& op, const concentration::InflowFlux& inflow,
                          EnergyOperator& diffusion, const Materials& mat_old, const Materials& mat_new,
                          const WallCondition& wall, const ThermalSpec& spec,
                          std::span<const double> dissipation_q, std::span<double> theta, double dt);

/// The steady energy equation with the velocity frozen in op (its inflow values), solved at once:
/// (a/Pe − M_c B) θ = M_c g + g_D/Pe + heating, with L(θ) = B θ + g the transport operator (assembled by
/// probing it on a 3 × 3 colouring of the elements), a sparse LU (Eigen).
/// @return the budget of the steady state (rates: advected + diffused + heating = 0 up to round-off)
EnergyBudget solve_steady_energy(concentration::DgAdvection& op, const concentration::InflowFlux& inflow,
                                 EnergyOperator& diffusion, const Materials& mat, const WallCondition& wall,
                                 const ThermalSpec& spec, std::span<const double> dissipation_q,
                                 std::span<double> theta);

}  // namespace moldfill::thermal
