#include <gtest/gtest.h>

#include <cmath>

#include "particles/ParticleSet.h"
#include "particles/placement.h"
#include "stokes/RigidRings.h"

using namespace moldfill;

TEST(Particles, DefaultCollocationPointsAboutOnePerElementCrossed) {
  EXPECT_EQ(particles::default_collocation_points(0.025, 0.025, 0.025), 8);
  EXPECT_EQ(particles::default_collocation_points(0.1, 0.05, 0.025), 32);
  EXPECT_EQ(particles::default_collocation_points(0.001, 0.1, 0.1), 4);
}

TEST(Particles, CollocationAnglesAreFixedAndSymmetric) {
  const int m = 16;
  for (int k = 0; k < m; ++k) {
    const particles::Circle c{0.5};
    const auto a = c.boundary_point(m, k), b = c.boundary_point(m, (m - k) % m);
    EXPECT_NEAR(a[0], b[0], 1e-15);  // mirror about the x axis maps the set onto itself
    EXPECT_NEAR(a[1], -b[1], 1e-15);
    EXPECT_NEAR(std::hypot(a[0], a[1]), 0.5, 1e-15);
  }
  EXPECT_NEAR(particles::Circle{0.5}.boundary_point(m, 0)[1], 0.0, 1e-15);
}

TEST(Particles, AdamsBashforthWithEulerStart) {
  const mesh::Grid g(4, 4, 1.0, 1.0, true);
  particles::ParticleSet p;
  p.add(0, 1, 0.9, 0.5, 0.05, 8);
  p.u[0] = 1.0, p.omega[0] = 2.0;
  particles::advance_positions(p, 0.2, g);  // Euler: x = 1.1 -> wrapped 0.1
  EXPECT_NEAR(p.x[0], 0.1, 1e-14);
  EXPECT_NEAR(p.theta[0], 0.4, 1e-14);
  p.u[0] = 3.0;
  particles::advance_positions(p, 0.1, g);  // AB2: 0.1 (1.5·3 − 0.5·1) = 0.4
  EXPECT_NEAR(p.x[0], 0.5, 1e-14);
  // AB2 is second order: integrate dx/dt = cos t exactly enough
  particles::ParticleSet q;
  q.add(0, 1, 0.0, 0.5, 0.01, 8);
  const mesh::Grid big(4, 4, 100.0, 1.0, true);
  double err[2];
  for (int r = 0; r < 2; ++r) {
    const double dt = 0.01 / (1 << r);
    q.x[0] = 10, q.has_history[0] = 0;
    for (int n = 0; n * dt < 1 - 1e-12; ++n) {
      q.u[0] = std::cos(n * dt);
      particles::advance_positions(q, dt, big);
    }
    err[r] = std::abs(q.x[0] - (10 + std::sin(1.0)));
  }
  EXPECT_NEAR(std::log2(err[0] / err[1]), 2.0, 0.3);
}

TEST(Particles, ContactsFoundAcrossThePeriodicSeam) {
  const mesh::Grid g(10, 4, 1.0, 0.4, true);
  particles::ParticleSet p;
  p.add(0, 1, 0.02, 0.2, 0.03, 8);
  p.add(1, 1, 0.97, 0.2, 0.03, 8);  // distance 0.05 < 0.06 across x = 0
  p.add(2, 1, 0.5, 0.02, 0.03, 8);  // through the bottom wall by 0.01
  const auto r = particles::detect_contacts(p, g);
  EXPECT_EQ(r.overlaps, 1);
  EXPECT_NEAR(r.worst_overlap, 0.01, 1e-12);
  EXPECT_EQ(r.wall_penetrations, 1);
  EXPECT_NEAR(r.worst_penetration, 0.01, 1e-12);
}

TEST(Particles, PlacementIsSeededNonOverlappingAndInside) {
  std::mt19937_64 g1(7), g2(7);
  const particles::Circle shape{0.025};
  const auto reg = particles::injection_region(1.0, 1.0, shape, 0.005);
  EXPECT_NEAR(reg.x[0], 0.03, 1e-15);
  EXPECT_NEAR(reg.x[1], 1 - 0.055, 1e-15);
  const auto a = particles::place_random(50, reg, shape, 0.005, 0, g1, "test");
  const auto b = particles::place_random(50, reg, shape, 0.005, 0, g2, "test");
  ASSERT_EQ(a.size(), 50u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);
    EXPECT_GE(a[i][0], reg.x[0]);
    EXPECT_LE(a[i][0], reg.x[1]);
    EXPECT_GE(a[i][1], reg.y[0]);
    EXPECT_LE(a[i][1], reg.y[1]);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE(std::hypot(a[i][0] - a[j][0], a[i][1] - a[j][1]), 0.055);
  }
  std::mt19937_64 g3(1);
  EXPECT_THROW(particles::place_random(500, reg, shape, 0.005, 0, g3, "test"), std::invalid_argument);
}

namespace {
stokes::RigidRings two_points(double x1, double y1, double x2, double y2) {
  stokes::RigidRings rr;
  rr.rings.resize(2);
  rr.rings[0].first_point = 0, rr.rings[0].n_points = 1;
  rr.rings[1].first_point = 1, rr.rings[1].n_points = 1;
  rr.points.resize(2);
  rr.points[0].x = x1, rr.points[0].y = y1, rr.points[0].particle = 0;
  rr.points[1].x = x2, rr.points[1].y = y2, rr.points[1].particle = 1;
  return rr;
}
}  // namespace

TEST(Particles, RankRuleDropsCoincidentPointsAndPointsOnAFixedWall) {
  const mesh::Grid g(4, 4, 1.0, 1.0);
  stokes::VelocityConstraints free_bc;
  free_bc.fixed.assign(2 * g.n_q2_nodes(), 0);
  free_bc.value.assign(2 * g.n_q2_nodes(), 0);
  // well separated points in one element: kept
  auto rr = two_points(0.30, 0.40, 0.45, 0.45);
  stokes::drop_redundant_points(g, free_bc, rr);
  EXPECT_EQ(rr.dropped_points, 0);
  // nearly coincident points of two rings: tied crowding, both dropped (symmetric rule)
  rr = two_points(0.40, 0.40, 0.40 + 1e-5, 0.40);
  stokes::drop_redundant_points(g, free_bc, rr);
  EXPECT_EQ(rr.dropped_points, 2);
  // a point on a no-slip wall carries no free dof: dropped
  stokes::VelocityConstraints wall = free_bc;
  for (int I = 0; I < g.n_q2_cols(); ++I)
    wall.fixed[2 * g.q2_node(I, 0)] = wall.fixed[2 * g.q2_node(I, 0) + 1] = 1;
  rr = two_points(0.6, 1e-6, 0.3, 0.6);
  stokes::drop_redundant_points(g, wall, rr);
  EXPECT_EQ(rr.dropped_points, 1);
  EXPECT_FALSE(rr.points[0].active);
  EXPECT_TRUE(rr.points[1].active);
  // outside the domain: skipped and counted apart
  rr = two_points(0.5, 1.2, 0.3, 0.6);
  stokes::drop_redundant_points(g, free_bc, rr);
  EXPECT_EQ(rr.points_outside, 1);
  EXPECT_EQ(rr.dropped_points, 0);
}

// Two rings mirror-symmetric about the grid line x = 0.5, with one point each just either side of
// it: the two points lie in different elements (the per-element rule cannot see them), but their
// rows over the shared edge nodes are nearly equal. The cluster rule drops both (tied), keeps the
// rest, and leaves well-separated rings alone.
TEST(Particles, ClusterRuleSeesNearPointsAcrossAnElementEdge) {
  const mesh::Grid g(4, 4, 1.0, 1.0);
  stokes::VelocityConstraints free_bc;
  free_bc.fixed.assign(2 * g.n_q2_nodes(), 0);
  free_bc.value.assign(2 * g.n_q2_nodes(), 0);
  auto mirrored = [](double gap) {
    stokes::RigidRings rr;
    rr.rings.resize(2);
    const double xs[2][3] = {{0.5 - gap / 2, 0.3, 0.3}, {0.5 + gap / 2, 0.7, 0.7}};
    const double ys[3] = {0.4, 0.3, 0.55};
    for (int r = 0; r < 2; ++r) {
      rr.rings[r].first_point = 3 * r, rr.rings[r].n_points = 3;
      for (int k = 0; k < 3; ++k) {
        stokes::RingPoint p;
        p.x = xs[r][k], p.y = ys[k], p.particle = r;
        rr.points.push_back(p);
      }
    }
    return rr;
  };
  auto rr = mirrored(1e-5);
  stokes::drop_redundant_points(g, free_bc, rr);
  EXPECT_EQ(rr.dropped_points, 2);
  EXPECT_FALSE(rr.points[0].active);
  EXPECT_FALSE(rr.points[3].active);
  for (int k : {1, 2, 4, 5}) EXPECT_TRUE(rr.points[k].active) << k;
  rr = mirrored(0.2);  // half an element apart: independent
  stokes::drop_redundant_points(g, free_bc, rr);
  EXPECT_EQ(rr.dropped_points, 0);
}
