// The nonlinear loop of a flow solve: η* depends on γ̇ for a shear-thinning law, so the Stokes
// system is solved in a Picard iteration on η*(γ̇); one solve for a Newtonian fluid.
#pragma once

#include "stokes/FlowProblem.h"
#include "stokes/Solution.h"
#include "stokes/StokesSystem.h"

namespace moldfill::stokes {

/// Options of the nonlinear (Picard) loop.
struct PicardOptions {
  double tol = 1e-6;
  int max_iter = 50;
  bool reuse = true;  ///< false: a factorization per iteration (the plain pipeline)
};

struct FlowResult {
  FlowSolution flow;
  SolveTimes times;  ///< of this solve, with its Picard iterations
};

/// Solve the flow of `problem`, iterating on η*(γ̇) from `initial` for a shear-thinning law.
/// Applies the rank rule to problem.rings first. Throws std::runtime_error when the iteration does
/// not converge.
FlowResult solve_flow(StokesSystem& system, const FlowProblem& problem, const FlowSolution& initial,
                      const PicardOptions& options);

}  // namespace moldfill::stokes
