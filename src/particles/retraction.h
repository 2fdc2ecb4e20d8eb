// The collocation ring's retraction (particles.collocation_retraction, docs/method.md): a ring of M
// collocation points at radius r acts on the flow as a disk slightly larger than r, by a part of
// an element in each direction; the points are therefore drawn in by α h_x along x and α h_y along y
// (h_y of the row a point lies in), α chosen so that the ring's hydrodynamic radius is R.
#pragma once

#include <optional>

namespace moldfill::particles {

/// The default α for a ring of radius R with M points on a mesh of element width h_x, as a function
/// of R / h_x and M.
double default_collocation_retraction(double radius_over_hx, int m);

/// The α of a ring: the given one or the default.
inline double collocation_alpha(std::optional<double> alpha, double radius, double hx, int m) {
  return alpha.value_or(default_collocation_retraction(radius / hx, m));
}

/// The inset α h_x of a ring's points along x (along y it is α h_y of the row each point lies in:
/// stokes::ring_offsets), with α the given one or the default.
inline double collocation_inset(std::optional<double> alpha, double radius, double hx, int m) {
  return collocation_alpha(alpha, radius, hx, m) * hx;
}

}  // namespace moldfill::particles
