// η* at the quadrature points of the momentum equation, from the problem's fluid law, air
// viscosity and φ, and the shear rate of a flow: what StokesSystem assembles with.
#pragma once

#include <vector>

#include "mesh/Grid.h"
#include "stokes/FlowProblem.h"
#include "stokes/Solution.h"

namespace moldfill::stokes {

/// Quadrature of the momentum equation: 3 × 3 Gauss, exact for the Q2×Q2 stiffness at constant η
/// (degree 4 per direction) and for the Q2×P1 divergence terms.
inline constexpr int n_quad_1d = 3;
inline constexpr int n_quad = n_quad_1d * n_quad_1d;

/// η* at the quadrature points of every element (eta[n_quad·e + q]): the fluid law at the shear
/// rate of `flow` (empty velocity: γ̇ = 0) mixed with the air viscosity by φ (empty: all fluid).
std::vector<double> quadrature_viscosity(const mesh::Grid& grid, const FlowProblem& problem,
                                         const FlowSolution& flow);

/// η* γ̇² at the same points (the viscous dissipation of `flow`, docs/method.md §7).
std::vector<double> quadrature_dissipation(const mesh::Grid& grid, const FlowProblem& problem,
                                           const FlowSolution& flow);

}  // namespace moldfill::stokes
