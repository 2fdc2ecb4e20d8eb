// Particle geometry, written once: a particle's shape and the distances between shapes and to the
// walls y = 0 and y = H, with the periodic wrap in x. Every place that asks "how far apart", "does it
// fit" or "where is its boundary" (the rings' collocation points, the contact diagnostics, the
// placement and injection, the repulsion, the case validation, the particle outputs) asks here.
//
// Today every particle is a Circle. Another shape (an ellipse) is one more type with the same
// members (boundary_point, outline_point, contains, half_extent, wall_gaps) and the pair functions
// gap / closer_than for it; ParticleSet::shape(i) then returns it.
#pragma once

#include <array>
#include <cmath>

namespace moldfill::particles {

/// dx brought to the nearest periodic image, dx − L round(dx / L), for a period L > 0; dx itself for
/// period 0 (not periodic).
inline double wrap_dx(double dx, double period) {
  return period > 0 ? dx - period * std::round(dx / period) : dx;
}

/// From centre a to centre b: b − a with x wrapped to the nearest image, and its length.
struct Separation {
  double dx = 0, dy = 0, distance = 0;
};
inline Separation separation(std::array<double, 2> a, std::array<double, 2> b, double period = 0) {
  const double dx = wrap_dx(b[0] - a[0], period), dy = b[1] - a[1];
  return {dx, dy, std::hypot(dx, dy)};
}

/// Gaps of a shape to the walls y = 0 (bottom) and y = H (top); negative: through the wall by that much.
struct WallGaps {
  double bottom = 0, top = 0;
};

/// A rigid disk of radius R (docs/method.md: the particles), centred at the particle's X.
struct Circle {
  double radius = 0;
  bool operator==(const Circle&) const = default;

  /// Collocation point k of m (offset from the centre), at the fixed angle 2πk/m: the points do not
  /// turn with θ (the rigid-body constraint does not need them to). `inset` moves them inwards, to
  /// the radius R − inset (particles.collocation_retraction: a ring of points acts as a slightly
  /// larger disk, docs/method.md).
  std::array<double, 2> boundary_point(int m, int k, double inset = 0) const {
    return boundary_point(m, k, inset, inset);
  }
  /// The same drawn in by inset_x along x and inset_y along y.
  std::array<double, 2> boundary_point(int m, int k, double inset_x, double inset_y) const {
    const double a = 2 * 3.14159265358979323846 * k / m;
    return {(radius - inset_x) * std::cos(a), (radius - inset_y) * std::sin(a)};
  }
  /// Vertex k of the outline polygon with n sides turned by θ (offset from the centre), for outputs.
  std::array<double, 2> outline_point(double theta, int n, int k) const {
    const double a = theta + 2 * 3.14159265358979323846 * k / n;
    return {radius * std::cos(a), radius * std::sin(a)};
  }
  /// Whether the point at offset (dx, dy) from the centre lies strictly inside.
  bool contains(double dx, double dy) const { return std::hypot(dx, dy) < radius; }
  /// Half width and half height of the bounding box around the centre.
  std::array<double, 2> half_extent() const { return {radius, radius}; }
  /// Gaps to the walls of a channel of height H with the centre at height y.
  WallGaps wall_gaps(double y, double height) const { return {y - radius, height - (y + radius)}; }
};

/// Gap between the boundaries of a and b whose centres are s apart; negative: the overlap depth.
inline double gap(const Circle& a, const Circle& b, const Separation& s) {
  return s.distance - (a.radius + b.radius);
}
/// Whether a and b, centres s apart, are closer than min_gap (the placement rule; min_gap 0: overlap).
/// Written as distance < R_a + R_b + min_gap, not gap < min_gap, so that ties fall as they always did.
inline bool closer_than(const Circle& a, const Circle& b, const Separation& s, double min_gap) {
  return s.distance < a.radius + b.radius + min_gap;
}

}  // namespace moldfill::particles
