// The collocation ring's retraction (particles.collocation_retraction, docs/method.md): a ring of M
// collocation points at radius r acts on the flow as a disk slightly larger than r, by a part of
// an element; the points are therefore placed at R − α h_x, α chosen so that the ring's
// hydrodynamic radius is R.
#pragma once

#include <optional>

namespace moldfill::particles {

/// The default α for a ring of radius R with M points on a mesh of element width h_x, as a function
/// of R / h_x and M.
double default_collocation_retraction(double radius_over_hx, int m);

/// The inset R − (radius of the points) = α h_x of a ring, with α the given one or the default.
inline double collocation_inset(std::optional<double> alpha, double radius, double hx, int m) {
  return alpha.value_or(default_collocation_retraction(radius / hx, m)) * hx;
}

}  // namespace moldfill::particles
