// Particle geometry (particles/geometry.h): the periodic wrap, gaps between shapes and to the walls,
// the placement rule's comparison, boundary and outline points.
#include "particles/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace moldfill;
using particles::Circle;

TEST(Geometry, SeparationWrapsToTheNearestImage) {
  // not periodic: b − a as it is
  auto s = particles::separation({0.02, 0.1}, {0.97, 0.14});
  EXPECT_DOUBLE_EQ(s.dx, 0.95);
  EXPECT_DOUBLE_EQ(s.dy, 0.04);
  // period 1: across the seam, 0.05 the other way
  s = particles::separation({0.02, 0.1}, {0.97, 0.14}, 1.0);
  EXPECT_NEAR(s.dx, -0.05, 1e-15);
  EXPECT_NEAR(s.distance, std::hypot(0.05, 0.04), 1e-15);
  // symmetric: from b to a is minus from a to b
  const auto back = particles::separation({0.97, 0.14}, {0.02, 0.1}, 1.0);
  EXPECT_EQ(back.dx, -s.dx);
  EXPECT_EQ(back.distance, s.distance);
  EXPECT_EQ(particles::wrap_dx(0.3, 1.0), 0.3);
  EXPECT_NEAR(particles::wrap_dx(2.7, 1.0), -0.3, 1e-15);
}

TEST(Geometry, GapBetweenCirclesAndThePlacementRule) {
  const Circle a{0.03}, b{0.02};
  const auto s = particles::separation({0.0, 0.0}, {0.06, 0.0});
  EXPECT_NEAR(particles::gap(a, b, s), 0.01, 1e-15);
  EXPECT_FALSE(particles::closer_than(a, b, s, 0));      // apart: no overlap
  EXPECT_TRUE(particles::closer_than(a, b, s, 0.02));    // but within a min_gap of 0.02
  EXPECT_FALSE(particles::closer_than(a, b, s, 0.005));  //  and not within 0.005
  // touching (distance = R_a + R_b exactly, dyadic numbers) is not overlapping
  const auto touching = particles::separation({0.25, 0.0}, {0.75, 0.0});
  EXPECT_FALSE(particles::closer_than(Circle{0.375}, Circle{0.125}, touching, 0));
  EXPECT_EQ(particles::gap(Circle{0.375}, Circle{0.125}, touching), 0.0);
  const auto over = particles::separation({0.0, 0.0}, {0.04, 0.0});
  EXPECT_NEAR(particles::gap(a, b, over), -0.01, 1e-15);  // the overlap depth, negated
  EXPECT_TRUE(particles::closer_than(a, b, over, 0));
}

TEST(Geometry, CircleWallGapsExtentAndContainment) {
  const Circle c{0.1};
  const auto w = c.wall_gaps(0.15, 1.0);
  EXPECT_NEAR(w.bottom, 0.05, 1e-15);
  EXPECT_NEAR(w.top, 0.75, 1e-15);
  EXPECT_NEAR(c.wall_gaps(0.95, 1.0).top, -0.05, 1e-15);  // through the top wall
  EXPECT_EQ(c.half_extent()[0], 0.1);
  EXPECT_EQ(c.half_extent()[1], 0.1);
  EXPECT_TRUE(c.contains(0.07, 0.07));
  EXPECT_FALSE(c.contains(0.08, 0.07));
}

TEST(Geometry, BoundaryPointsAreFixedAndTheOutlineTurns) {
  const Circle c{0.5};
  const int m = 8;
  for (int k = 0; k < m; ++k) {
    const auto p = c.boundary_point(m, k);
    EXPECT_NEAR(std::hypot(p[0], p[1]), 0.5, 1e-15);
    EXPECT_NEAR(std::atan2(p[1], p[0]), std::remainder(2 * M_PI * k / m, 2 * M_PI), 1e-12);
  }
  EXPECT_EQ(c.boundary_point(m, 0)[0], 0.5);  // the first point gives R exactly
  for (int k = 0; k < m; ++k) {               // the retracted points: same angles, radius R − inset
    const auto p = c.boundary_point(m, k, 0.125), q = c.boundary_point(m, k);
    EXPECT_NEAR(std::hypot(p[0], p[1]), 0.375, 1e-15);
    EXPECT_NEAR(p[0] * q[1] - p[1] * q[0], 0.0, 1e-15);
    EXPECT_EQ(c.boundary_point(m, k, 0.0), q);  // no inset: the same bits as without
  }
  const auto o = c.outline_point(M_PI / 2, 4, 0);  // turned by θ = π/2: the first vertex on top
  EXPECT_NEAR(o[0], 0.0, 1e-15);
  EXPECT_NEAR(o[1], 0.5, 1e-15);
}
