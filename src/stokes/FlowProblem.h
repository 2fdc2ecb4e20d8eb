// What one flow solve is given: the fluid law, the fields the viscosity depends on, the loads, the
// velocity constraints and the particles' rings. StokesSystem::solve, quadrature_viscosity and
// solve_flow (Picard.h) take it whole. A new property the flow depends on (a temperature field
// for a temperature-dependent viscosity, docs/method.md) is one more field here, read where η* is
// evaluated (QuadratureViscosity.cpp).
#pragma once

#include <array>
#include <functional>
#include <span>

#include "rheology/Viscosity.h"
#include "stokes/BoundaryConditions.h"
#include "stokes/RigidRings.h"
#include "thermal/ThermalSpec.h"

namespace moldfill::stokes {

/// Load per unit volume: a uniform part plus an optional field f(x, y) (manufactured solutions).
struct BodyForce {
  std::array<double, 2> uniform{0, 0};
  std::function<std::array<double, 2>(double, double)> field;
  bool empty() const { return uniform[0] == 0 && uniform[1] == 0 && !field; }
};

struct FlowProblem {
  rheology::FluidModel fluid = rheology::Newtonian{1.0};
  double air_viscosity = 1e-3;  ///< η of the air (φ = 0)
  /// Fluid fraction φ, Q1disc (4 per element; a view, kept alive by the caller); empty: all fluid.
  std::span<const double> phi{};
  VelocityConstraints bc{};
  BodyForce body_force{};  // after bc: GCC 12 warns (maybe-uninitialized) on the other order
  /// The particles' rings (may be null): read, and given back with the free rings' velocities and
  /// every ring's load. solve_flow applies the rank rule (drop_redundant_points) to them first.
  RigidRings* rings = nullptr;
  /// Lubrication of the rings' unresolved gaps (Lubrication.h): solve_flow finds the gaps below the
  /// cutoff with η* of its first iterate and puts them into rings->lubrication.
  LubricationSpec lubrication{};
  /// θ, Q1disc (4 per element; a view); empty: isothermal. The melt's viscosity is
  /// no_flow(θ) a_T η_f(a_T γ̇) with a_T = shift(θ), before the blend with air (docs/method.md §7).
  std::span<const double> theta{};
  thermal::Shift shift{};
  /// The frozen layer's factor on the melt's η (after the shift, before the air blend).
  thermal::NoFlow no_flow{};
};

}  // namespace moldfill::stokes
