#include "stokes/Lubrication.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "stokes/QuadratureViscosity.h"
#include "stokes/RigidRings.h"

namespace moldfill::stokes {

namespace {

constexpr double sqrt2_pi = std::numbers::sqrt2 * std::numbers::pi;

/// a* = a1 a2 / (a1 + a2); a wall (a2 <= 0): a1.
double reduced_radius(double a1, double a2) { return a2 > 0 ? a1 * a2 / (a1 + a2) : a1; }
double smaller_radius(double a1, double a2) { return a2 > 0 ? std::min(a1, a2) : a1; }

/// The centre of ring i: its first point minus that point's offset (x wrapped).
std::array<double, 2> centre(const mesh::Grid& grid, const RigidRings& rr, int i) {
  const RingPoint& p = rr.points[rr.rings[i].first_point];
  return {grid.wrap_x(p.x - p.rx), p.y - p.ry};
}

/// Mean η* over the element that holds (x, y) (clamped into the domain).
double viscosity_at(const mesh::Grid& grid, std::span<const double> eta_q, double x, double y) {
  const double yc = std::clamp(y, 0.0, grid.height());
  const double xc = grid.periodic_x() ? grid.wrap_x(x) : std::clamp(x, 0.0, grid.length());
  const auto loc = grid.locate(xc, yc);
  const int e = grid.element(loc.i, loc.j);
  double s = 0;
  for (int q = 0; q < n_quad; ++q) s += eta_q[static_cast<std::size_t>(n_quad) * e + q];
  return s / n_quad;
}

/// G of a gap with unit normal n from body a to body b, the lever arms from the centres to the gap
/// l1 and l2 (l2 <= 0: a wall). For a pair they reach the gap's midpoint (a₁ + δ/2, a₂ + δ/2: they
/// sum to the centres' distance, so that G vanishes exactly on the pair's rigid rotations; a₁, a₂
/// at the leading order of the derivation), α − κ = (l1 − l2)/(l1 + l2); for a wall l1 = a₁.
std::array<std::array<double, 6>, 3> gap_map(std::array<double, 2> n, double l1, double l2) {
  const double tx = n[1], ty = -n[0];
  const bool wall = !(l2 > 0);
  const double ak = wall ? -1.0 : (l1 - l2) / (l1 + l2);      // α − κ
  const double b = wall ? 0.0 : l2;                           // a wall does not turn
  return {{{-n[0], -n[1], 0, n[0], n[1], 0},                  // g_n = (U_b − U_a)·n
           {tx, ty, -l1, -tx, -ty, -b},                       // g_t
           {ak * tx, ak * ty, -l1, -ak * tx, -ak * ty, b}}};  // g_r
}

}  // namespace

std::array<double, 3> lubrication_resistance(double a1, double a2, double delta) {
  const double s = reduced_radius(a1, a2) / delta;
  const double rt = sqrt2_pi * std::sqrt(s);
  return {3 * sqrt2_pi * s * std::sqrt(s), rt, rt};
}

std::array<double, 3> lubrication_resistance_below(double a1, double a2, double delta, double cutoff) {
  const double R = smaller_radius(a1, a2);
  const double dc = cutoff * R;
  const double d = std::max(delta, lubrication_min_gap_fraction * R);
  if (!(d < dc)) return {0, 0, 0};
  const auto r = lubrication_resistance(a1, a2, d), rc = lubrication_resistance(a1, a2, dc);
  return {std::max(0.0, r[0] - rc[0]), std::max(0.0, r[1] - rc[1]), std::max(0.0, r[2] - rc[2])};
}

std::array<double, 36> LubricationLink::matrix() const {
  std::array<double, 36> K{};
  for (int m = 0; m < 3; ++m)
    for (int p = 0; p < 6; ++p)
      for (int q = 0; q < 6; ++q) K[6 * p + q] += G[m][p] * r[m] * G[m][q];
  return K;
}

std::vector<LubricationLink> lubrication_links(const mesh::Grid& grid, const VelocityConstraints& bc,
                                               const RigidRings& rr, double cutoff,
                                               std::span<const double> eta_q) {
  std::vector<LubricationLink> links;
  const int nr = static_cast<int>(rr.rings.size());
  std::vector<std::array<double, 2>> X(nr);
  std::vector<char> inside(nr, 0);
  for (int i = 0; i < nr; ++i) {
    if (rr.rings[i].n_points <= 0) continue;
    X[i] = centre(grid, rr, i);
    inside[i] = grid.contains(X[i][0], X[i][1]);
  }
  const double period = grid.periodic_x() ? grid.length() : 0;
  auto add = [&](int a, int b, std::array<double, 2> n, double a1, double a2, double gap, double mx,
                 double my, std::array<double, 3> wall_velocity) {
    const auto r = lubrication_resistance_below(a1, a2, gap, cutoff);
    if (r[0] == 0 && r[1] == 0 && r[2] == 0) return;
    LubricationLink l;
    l.a = a, l.b = b, l.gap = gap;
    l.viscosity = viscosity_at(grid, eta_q, mx, my);
    l.G = a2 > 0 ? gap_map(n, a1 + 0.5 * gap, a2 + 0.5 * gap) : gap_map(n, a1, 0);
    for (int m = 0; m < 3; ++m) l.r[m] = l.viscosity * r[m];
    l.wall_velocity = wall_velocity;
    links.push_back(l);
  };
  for (int i = 0; i < nr; ++i) {
    if (!inside[i]) continue;
    const double ai = rr.rings[i].shape.radius;
    for (int j = i + 1; j < nr; ++j) {
      if (!inside[j]) continue;
      const double aj = rr.rings[j].shape.radius;
      const double reach = cutoff * std::min(ai, aj) + ai + aj;
      const auto s = particles::separation(X[i], X[j], period);
      if (std::abs(s.dx) >= reach || std::abs(s.dy) >= reach || !(s.distance > 0)) continue;
      const double gap = s.distance - ai - aj;
      const std::array<double, 2> n{s.dx / s.distance, s.dy / s.distance};
      const double h = ai + 0.5 * gap;  // the gap's midpoint, from i
      add(i, j, n, ai, aj, gap, X[i][0] + h * n[0], X[i][1] + h * n[1], {0, 0, 0});
    }
    // the walls y = 0 and y = H, where the node nearest below / above the centre holds the velocity
    const int I = static_cast<int>(std::lround(X[i][0] / (0.5 * grid.hx())));
    const int Iw = grid.periodic_x() ? ((I % grid.n_q2_cols()) + grid.n_q2_cols()) % grid.n_q2_cols()
                                     : std::clamp(I, 0, grid.n_q2_cols() - 1);
    for (const bool top : {false, true}) {
      const double gap = top ? grid.height() - X[i][1] - ai : X[i][1] - ai;
      const int node = grid.q2_node(Iw, top ? grid.n_q2_rows() - 1 : 0);
      if (!bc.fixed[2 * node] || !bc.fixed[2 * node + 1]) continue;  // dry (or open): none
      add(i, -1, {0.0, top ? 1.0 : -1.0}, ai, 0, gap, X[i][0], top ? grid.height() - 0.5 * gap : 0.5 * gap,
          {bc.value[2 * node], bc.value[2 * node + 1], 0});
    }
  }
  return links;
}

std::vector<std::array<double, 3>> lubrication_loads(const RigidRings& rr) {
  std::vector<std::array<double, 3>> load(rr.rings.size(), {0, 0, 0});
  for (const LubricationLink& l : rr.lubrication) {
    std::array<double, 6> v{};
    for (int c = 0; c < 3; ++c) {
      v[c] = rr.rings[l.a].velocity[c];
      v[3 + c] = l.b >= 0 ? rr.rings[l.b].velocity[c] : l.wall_velocity[c];
    }
    const auto K = l.matrix();
    for (int p = 0; p < 6; ++p) {
      if (p >= 3 && l.b < 0) break;
      double f = 0;
      for (int q = 0; q < 6; ++q) f -= K[6 * p + q] * v[q];
      load[p < 3 ? l.a : l.b][p % 3] += f;
    }
  }
  return load;
}

}  // namespace moldfill::stokes
