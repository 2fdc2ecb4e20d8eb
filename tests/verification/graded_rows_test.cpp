// The whole pipeline on graded rows (mesh.wall_cell, docs/method.md "Graded rows"): a free disk in
// simple shear, the default collocation count from h_x, and a filling with particles whose volume
// identity and bounded φ hold as on uniform rows.
#include <gtest/gtest.h>

#include <cmath>

#include "../common/test_util.h"
#include "concentration/concentration.h"
#include "sim/Simulation.h"

using namespace moldfill;
using stokes::BcType;
using test::disk;
using test::side;

namespace {

/// The Couette cell of particles_test.cpp, 2 × 1, periodic in x, on nx × ny elements with graded rows.
sim::Case shear_case(int nx, int ny, double wall_cell, double R) {
  sim::Case c;
  c.name = "graded-shear";
  c.length = 2.0, c.height = 1.0, c.nx = nx, c.ny = ny, c.periodic_x = true;
  c.wall_cell = wall_cell;
  c.fluid = rheology::Newtonian{1.0};
  c.time.end = 0;
  c.output.fields = c.output.figures = false;
  c.particles.given = true;
  c.boundaries.bottom = side(BcType::velocity, {-0.5, 0});
  c.boundaries.top = side(BcType::velocity, {0.5, 0});
  c.particles.list = {disk(1.0, 0.5, R)};
  return c;
}

}  // namespace

// As on uniform rows (particles_test.cpp): ω = −γ̇/2 up to the confinement δ ≈ 2.25 (R/H)², and the
// centrosymmetric set-up (graded rows are symmetric about y = H/2) keeps the disk at rest. Rows from
// h_x/4 at the walls to about h_x in the core (80 rows, h_x = 1/40).
TEST(GradedRows, FreeDiskInSimpleShearTurnsAtHalfTheShearRate) {
  for (const double R : {0.05, 0.1}) {
    auto c = shear_case(80, 80, 0.00625, R);
    c.particles.collocation_points = static_cast<int>(std::lround(8 * R / 0.025));  // even: centrosymmetric
    sim::Simulation s(c);
    ASSERT_LT(s.grid().hy_max(), s.grid().hx());
    ASSERT_TRUE(s.grid().graded());
    s.run({});
    const auto& P = s.state().particles;
    std::printf("graded rows, R/H = %.2f: omega = %.6f, 1 + 2 omega = %.5f, U = (%.1e, %.1e)\n", R,
                P.omega[0], 1 + 2 * P.omega[0], P.u[0], P.v[0]);
    EXPECT_LT(std::abs(1 + 2 * P.omega[0]), 3 * R * R);
    EXPECT_LT(std::abs(P.u[0]), 1e-10);
    EXPECT_LT(std::abs(P.v[0]), 1e-10);
  }
}

// The default ⌈8R/h⌉ takes h_x, not the thin wall row: 8 points for R = h_x with wall rows h_x/4.
TEST(GradedRows, DefaultCollocationCountUsesTheColumnWidth) {
  sim::Simulation s(shear_case(80, 40, 0.00625, 0.025));  // h_x = 0.025
  ASSERT_LT(s.grid().hy_min(), 0.25 * s.grid().hx() + 1e-15);
  EXPECT_EQ(s.state().particles.n_points[0], 8);
}

// A filling with particles (some next to the walls, in the thin rows) on graded rows: the volume
// identity V = V₀ + Q t − fluid_lost to 1e-10 at every output and φ in [0, 1] (the bounded limiter).
TEST(GradedRows, FillingWithParticlesKeepsTheVolumeIdentityAndBoundedPhi) {
  sim::Case c;
  c.name = "graded-filling";
  c.length = 3, c.height = 1, c.nx = 60, c.ny = 16;
  c.wall_cell = 0.25 / 16;
  c.fluid = rheology::Newtonian{1.0};
  c.air_viscosity = 1e-3;
  sim::Filling f;
  f.inlet_velocity = 1, f.buffer_length = 0.5;
  c.filling = f;
  auto& b = c.boundaries;
  b.left.segments = {{-1e300, 1e300, BcType::velocity, {1, 0}}};
  b.right.segments = {{-1e300, 1e300, BcType::traction_free, {0, 0}}};
  b.bottom.segments = {{-1e300, 0.5, BcType::velocity, {1, 0}}, {0.5, 1e300, BcType::wetting, {0, 0}}};
  b.top = b.bottom;
  c.particles.given = true;
  c.particles.radius = 0.05;
  c.particles.list = {disk(0.25, 0.5, 0.05), disk(0.3, 0.09, 0.05), disk(0.4, 0.9, 0.05),
                      disk(0.7, 0.3, 0.05), disk(0.8, 0.75, 0.05)};
  c.time.dt = 0.01, c.time.end = 1.0;
  c.output.interval = 0.1;
  c.output.fields = c.output.figures = false;

  struct Recorder : sim::Observer {
    std::vector<double> t, volume, lost, lo, hi;
    void on_output(const sim::State& s) override {
      t.push_back(s.t);
      volume.push_back(s.front.fluid_volume);
      lost.push_back(s.fluid_lost);
      const auto [l, h] = concentration::phi_range(s.phi);
      lo.push_back(l), hi.push_back(h);
    }
  } rec;
  sim::Simulation s(c);
  ASSERT_TRUE(s.grid().graded());
  s.run({&rec});
  ASSERT_GE(rec.t.size(), 10u);
  const double V0 = rec.volume.front();
  EXPECT_NEAR(V0, 0.5, 1e-14);
  double worst = 0, lo = 1, hi = 0;
  for (std::size_t k = 0; k < rec.t.size(); ++k) {
    const double expected = V0 + rec.t[k];
    worst = std::max(worst, std::abs(rec.volume[k] - (expected - rec.lost[k])) / expected);
    lo = std::min(lo, rec.lo[k]), hi = std::max(hi, rec.hi[k]);
  }
  std::printf("graded filling with particles: volume identity %.1e, phi in [%.3g, 1 %+.3g], x %d particles\n",
              worst, lo, hi - 1, s.state().particles.size());
  EXPECT_LT(worst, 1e-10);
  EXPECT_GE(lo, -1e-12);
  EXPECT_LE(hi, 1 + 1e-12);
  EXPECT_EQ(s.state().particles.size(), 5);
  // the particles were carried downstream
  for (int i = 0; i < s.state().particles.size(); ++i) EXPECT_GT(s.state().particles.x[i], 0.3);
}
