// Rigid rings (src/stokes/RigidRings.*) on their own: the rank rule (a well-resolved ring is kept
// whole, a duplicated point is dropped, points outside the domain are inactive), the rows a ring
// adds to the Stokes system (the fluid moves with a prescribed ring at its points) and the loads
// (drag against a towed ring, torque against a turning one, none on a free ring); the cluster rule
// by windows on a dense suspension, on one thread and on two.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../common/ring_util.h"
#include "../common/test_util.h"
#include "linalg/DirectSolver.h"
#include "particles/placement.h"
#include "stokes/RigidRings.h"
#include "stokes/StokesSystem.h"

using namespace moldfill;
using stokes::BcType;

using test::add_ring;

namespace {

int n_active(const stokes::RigidRings& rr) {
  int n = 0;
  for (const auto& p : rr.points) n += p.active;
  return n;
}

// A closed box [0, 2] × [0, 1], 20 × 10 elements, walls no-slip except a lid moving at `lid`.
struct Box {
  mesh::Grid grid{20, 10, 2.0, 1.0};
  stokes::VelocityConstraints bc;
  explicit Box(double lid = 0) {
    stokes::Boundaries b;
    b.bottom = b.left = b.right = test::side(BcType::no_slip);
    b.top = test::side(BcType::velocity, {lid, 0});
    bc = stokes::make_constraints(grid, b, stokes::DryWalls::traction_free, {});
  }
  // the rank rule, then one Newtonian (η = 1) solve with the rings
  stokes::FlowSolution solve(stokes::RigidRings& rr) const {
    stokes::drop_redundant_points(grid, bc, rr);
    stokes::StokesSystem sys(grid, linalg::Backend::mumps);
    const std::vector<double> eta(stokes::n_quad * grid.n_elements(), 1.0);
    return sys.solve(eta, {.bc = bc, .rings = &rr});
  }
};

}  // namespace

TEST(RigidRings, RankRuleKeepsAWellResolvedRingWhole) {
  Box box;
  stokes::RigidRings rr;
  add_ring(rr, 1.0, 0.5, 0.3, 16, true);
  stokes::drop_redundant_points(box.grid, box.bc, rr);
  EXPECT_EQ(rr.dropped_points, 0);
  EXPECT_EQ(rr.points_outside, 0);
  EXPECT_EQ(n_active(rr), 16);
}

// A point given twice makes its element's rows dependent: the rule drops it — the copy and the
// original tie on the crowding key, and ties go together (mirror-image set-ups stay mirror
// images) — and nothing else.
TEST(RigidRings, RankRuleDropsADuplicatedPoint) {
  Box box;
  stokes::RigidRings rr;
  add_ring(rr, 1.0, 0.5, 0.3, 16, true);
  rr.points.push_back(rr.points[5]);
  rr.rings[0].n_points = 17;
  stokes::drop_redundant_points(box.grid, box.bc, rr);
  EXPECT_FALSE(rr.points[5].active && rr.points[16].active) << "both copies kept";
  EXPECT_EQ(rr.dropped_points, 17 - n_active(rr));
  for (int k = 0; k < 16; ++k)
    if (k != 5) {
      EXPECT_TRUE(rr.points[k].active) << "point " << k << " dropped";
    }
}

TEST(RigidRings, PointsOutsideTheDomainAreInactiveAndCounted) {
  Box box;
  stokes::RigidRings rr;
  add_ring(rr, 1.0, 0.9, 0.2, 16, false);  // reaches y = 1.1: points 2..6 (sin > 0.5) outside
  stokes::drop_redundant_points(box.grid, box.bc, rr);
  int outside = 0;
  for (const auto& p : rr.points)
    if (p.y > 1.0) {
      ++outside;
      EXPECT_FALSE(p.active);
    }
  EXPECT_GT(outside, 0);
  EXPECT_EQ(rr.points_outside, outside);
}

// The constraint rows: at every active point the fluid moves with the ring, U + ω k × r.
TEST(RigidRings, FluidMovesWithAPrescribedRingAtItsPoints) {
  Box box(1.0);
  stokes::RigidRings rr;
  const std::array<double, 3> w = {0.3, -0.1, 0.5};
  add_ring(rr, 0.8, 0.45, 0.25, 16, false, w);
  const auto flow = box.solve(rr);
  ASSERT_EQ(n_active(rr), 16);
  for (const auto& p : rr.points) {
    const auto v = stokes::evaluate(box.grid, flow, p.x, p.y);
    EXPECT_NEAR(v.u, w[0] - w[2] * p.ry, 1e-10);
    EXPECT_NEAR(v.v, w[1] + w[2] * p.rx, 1e-10);
  }
}

// A ring towed at +U through fluid at rest feels F_x < 0; by the symmetry of the box about the
// ring's centre lines, F_y and the torque vanish. A ring turning at +ω feels a torque < 0.
TEST(RigidRings, LoadsOpposeAPrescribedMotion) {
  Box box;
  {
    stokes::RigidRings rr;
    add_ring(rr, 1.0, 0.5, 0.2, 16, false, {1, 0, 0});
    box.solve(rr);
    const auto& F = rr.rings[0].load;
    EXPECT_LT(F[0], -1.0);
    EXPECT_LT(std::abs(F[1]), 1e-8 * std::abs(F[0]));
    EXPECT_LT(std::abs(F[2]), 1e-8 * std::abs(F[0]));
  }
  {
    stokes::RigidRings rr;
    add_ring(rr, 1.0, 0.5, 0.2, 16, false, {0, 0, 1});
    box.solve(rr);
    const auto& F = rr.rings[0].load;
    EXPECT_LT(F[2], -0.01);
    EXPECT_LT(std::hypot(F[0], F[1]), 1e-8 * std::abs(F[2]));
  }
}

// A free ring without external load: its rows Σλ = 0, Σ r × λ = 0 leave no load; it moves with the
// lid-driven flow (to the right in the upper half).
TEST(RigidRings, FreeRingCarriesNoLoadAndMovesWithTheFlow) {
  Box box(1.0);
  stokes::RigidRings rr;
  add_ring(rr, 1.0, 0.7, 0.15, 12, true);
  box.solve(rr);
  const auto& r = rr.rings[0];
  EXPECT_LT(std::abs(r.load[0]) + std::abs(r.load[1]) + std::abs(r.load[2]), 1e-10);
  EXPECT_GT(r.velocity[0], 0.05);
  EXPECT_LT(r.velocity[0], 1.0);
}

TEST(RigidRings, PointsKeptAloneByTheClusterRule) {
  const mesh::Grid grid(20, 10, 2.0, 1.0);
  EXPECT_EQ(stokes::points_kept_alone(grid, particles::Circle{0.2}, 8), 8);
  EXPECT_EQ(stokes::points_kept_alone(grid, particles::Circle{2.0}, 8), -1);  // does not fit in a height of 1
}

// A dense suspension (400 rings of 16 points, R = h, area fraction 20 %, the density of the
// 900-particle benchmark) forms clusters of more than 2 000 rows, which take the cluster rule by
// windows. What the windows leave must pass the rule on the whole cluster (it finds nothing more to
// drop), and the windows must choose about as many points as the whole-cluster rule does on the
// same rings.
TEST(RigidRings, ClusterRuleByWindowsLeavesEveryClusterPassingWithAboutTheWholeRulesDropsOnOneThreadOrTwo) {
  const mesh::Grid grid(160, 40, 4.0, 1.0);
  stokes::Boundaries b;
  b.bottom = b.top = b.left = b.right = test::side(BcType::no_slip);
  const auto bc = stokes::make_constraints(grid, b, stokes::DryWalls::traction_free, {});
  const particles::Circle shape{0.025};
  std::mt19937_64 gen(7);
  const double margin = 0.025 + 0.005;
  const auto centres = particles::place_random(400, {{margin, 4.0 - margin}, {margin, 1.0 - margin}}, shape,
                                               0.005, 0.0, gen, "test");
  stokes::RigidRings rr;
  for (const auto& c : centres) add_ring(rr, c[0], c[1], shape.radius, 16, true);
  stokes::RigidRings two_threads = rr;
  const int whole = stokes::cluster_rule_would_drop(grid, bc, rr);  // every point active, no element rule
  stokes::drop_redundant_points(grid, bc, rr);                      // element rule, then windows
  ASSERT_GT(rr.windowed_clusters, 0);
  ASSERT_GT(whole, 10);
  EXPECT_EQ(rr.points_outside, 0);
  EXPECT_EQ(stokes::cluster_rule_would_drop(grid, bc, rr), 0);
  EXPECT_NEAR(rr.dropped_points, whole, 0.15 * whole);
  // the clusters shared between two threads: the same points kept, whatever thread decided them
  {
    const linalg::ScopedParallelism parallelism({2, -1});
    stokes::drop_redundant_points(grid, bc, two_threads);
  }
  EXPECT_EQ(two_threads.dropped_points, rr.dropped_points);
  int differ = 0;
  for (std::size_t k = 0; k < rr.points.size(); ++k)
    differ += rr.points[k].active != two_threads.points[k].active;
  EXPECT_EQ(differ, 0);
}
