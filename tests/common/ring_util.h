// Rings of collocation points built by hand for the tests of the rigid-ring rows and lubrication.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "stokes/RigidRings.h"

namespace moldfill::test {

/// One ring of m points at radius R about (x, y); prescribed velocity (U, V, ω) unless free.
inline void add_ring(stokes::RigidRings& rr, double x, double y, double R, int m, bool free,
                     std::array<double, 3> velocity = {0, 0, 0}) {
  constexpr double pi = std::numbers::pi;
  stokes::Ring r;
  r.id = static_cast<int>(rr.rings.size());
  r.free = free;
  if (!free) r.velocity = velocity;
  r.first_point = static_cast<int>(rr.points.size());
  r.n_points = m;
  r.shape = particles::Circle{R};
  for (int k = 0; k < m; ++k) {
    stokes::RingPoint p;
    p.rx = R * std::cos(2 * pi * k / m), p.ry = R * std::sin(2 * pi * k / m);
    p.x = x + p.rx, p.y = y + p.ry;
    p.particle = r.id;
    rr.points.push_back(p);
  }
  rr.rings.push_back(r);
}

}  // namespace moldfill::test
