// Bound-preserving scaling limiter for the Q1disc concentration (docs/limiter.md).
//
// X. Zhang, C.-W. Shu, "On maximum-principle-satisfying high order schemes for scalar conservation
// laws", J. Comput. Phys. 229 (2010) 3091–3120, eq. (2.8): on each element K with mean φ̄ ∈ [lo, hi],
//
//   φ ← φ̄ + θ (φ − φ̄),   θ = min(1, (hi − φ̄) / (max_K φ − φ̄), (φ̄ − lo) / (φ̄ − min_K φ)),
//
// the terms present only where the bound is crossed. A bilinear φ takes its extrema over K at the 4
// vertices, so the nodal values bound every quadrature point, edge trace and output node.
// θ ∈ [0, 1] keeps the mean (up to the round-off of φ̄ + θ(φ_k − φ̄) summed over the 4 nodes);
// it changes nothing where the nodal values are already inside the bounds, which is the usual case
// for smooth data away from the bounds (Zhang & Shu, §2.3: the accuracy is kept).
#pragma once

#include <span>

namespace moldfill::concentration {

/// The interval φ is kept in (the filling problem: [0, 1]).
struct Bounds {
  double lo = 0, hi = 1;
};

/// Scales, element by element, the deviation of φ from its cell mean so that the 4 nodal values lie
/// in [b.lo, b.hi]. A mean on a bound or outside it by round-off gives θ = 0 (the element becomes
/// its own mean, never NaN), see docs/limiter.md §4.
/// @param[in,out] phi  4 values per element, phi[4e + k]
/// @return the number of elements whose deviation was scaled
int scale_to_bounds(std::span<double> phi, Bounds b);

}  // namespace moldfill::concentration
