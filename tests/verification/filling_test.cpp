// A neat filling on a coarse mold (issue: flow front) and the buffer zone with a particle
// (issue: filling with particles): volume identity, front speed, wetting against the φ contour,
// and the plug flow of the buffer zone left undisturbed by a particle.
#include <gtest/gtest.h>

#include <cmath>

#include "concentration/concentration.h"
#include "sim/Simulation.h"

using namespace moldfill;

namespace {

sim::Case neat_case(stokes::DryWalls dry) {
  sim::Case c;
  c.name = "neat-test";
  c.length = 4, c.height = 1, c.nx = 80, c.ny = 16;
  c.fluid = rheology::Newtonian{1.0};
  c.air_viscosity = 1e-3;
  sim::Filling f;
  f.inlet_velocity = 1, f.buffer_length = 0.5, f.dry_walls = dry;
  c.filling = f;
  // the boundaries the case parser implies for a filling (docs/method.md §1)
  auto& b = c.boundaries;
  b.left.segments = {{-1e300, 1e300, stokes::BcType::velocity, {1, 0}}};
  b.right.segments = {{-1e300, 1e300, stokes::BcType::traction_free, {0, 0}}};
  b.bottom.segments = {{-1e300, 0.5, stokes::BcType::velocity, {1, 0}},
                       {0.5, 1e300, stokes::BcType::wetting, {0, 0}}};
  b.top = b.bottom;
  c.time.dt = 0.01, c.time.end = 1.5;
  c.output.interval = 0.1;
  c.output.fields = c.output.figures = false;
  return c;
}

struct FrontRecorder : sim::Observer {
  mesh::Grid grid;
  std::vector<double> t, volume, lost, x_center, x_wall, x_contour_bottom, x_contour_top;
  explicit FrontRecorder(const mesh::Grid& g) : grid(g) {}
  // where φ (mean of the traces at the wall's Q2 nodes) crosses 0.5 along a wall, the largest x
  double contour_on_wall(const std::vector<double>& nodal, int J) const {
    double x = 0;
    for (int I = 0; I + 1 < grid.n_q2_cols(); ++I) {
      const double a = nodal[grid.q2_node(I, J)], b = nodal[grid.q2_node(I + 1, J)];
      if ((a - 0.5) * (b - 0.5) <= 0 && a != b) x = 0.5 * grid.hx() * (I + (a - 0.5) / (a - b));
    }
    return x;
  }
  void on_output(const sim::State& s) override {
    t.push_back(s.t);
    volume.push_back(s.front.fluid_volume);
    lost.push_back(s.fluid_lost);
    x_center.push_back(s.front.front_x_center);
    x_wall.push_back(s.front.front_x_wall);
    const auto nodal = concentration::nodal_mean_phi_q2(grid, s.phi);
    x_contour_bottom.push_back(contour_on_wall(nodal, 0));
    x_contour_top.push_back(contour_on_wall(nodal, grid.n_q2_rows() - 1));
  }
};

void check_neat_filling(stokes::DryWalls dry) {
  const auto c = neat_case(dry);
  sim::Simulation s(c);
  FrontRecorder rec(s.grid());
  s.run({&rec});
  const double V0 = rec.volume.front();
  EXPECT_NEAR(V0, 0.5, 1e-14);  // the step sits on an element edge
  double worst_identity = 0, worst_expected = 0;
  for (std::size_t k = 0; k < rec.t.size(); ++k) {
    const double expected = V0 + 1.0 * rec.t[k];
    worst_identity = std::max(worst_identity, std::abs(rec.volume[k] - (expected - rec.lost[k])) / expected);
    worst_expected = std::max(worst_expected, std::abs(rec.volume[k] - expected) / expected);
  }
  std::printf("dry walls %s: volume identity %.1e, against initial + Q t %.2e, fluid_lost(end) %.2e\n",
              dry == stokes::DryWalls::free_slip ? "free_slip" : "traction_free", worst_identity,
              worst_expected, rec.lost.back());
  EXPECT_LT(worst_identity, 1e-10);
  EXPECT_LT(worst_expected, 5e-3);
  // centre-line front speed once the front has formed (t >= 0.5): the mean speed Q/h = 1
  const std::size_t k0 = 5, k1 = rec.t.size() - 1;
  const double speed = (rec.x_center[k1] - rec.x_center[k0]) / (rec.t[k1] - rec.t[k0]);
  std::printf("centre-line front speed %.4f (mean speed 1); front at the end: centre %.3f, wall %.3f\n",
              speed, rec.x_center[k1], rec.x_wall[k1]);
  EXPECT_NEAR(speed, 1.0, 0.1);
  // the wetted extent follows the φ = 0.5 contour on the walls within one element
  double worst_wet = 0;
  for (std::size_t k = 1; k < rec.t.size(); ++k) {
    const double contour = std::min(rec.x_contour_bottom[k], rec.x_contour_top[k]);
    worst_wet = std::max(worst_wet, std::abs(rec.x_wall[k] - contour));
  }
  std::printf("wetted extent vs wall contour: worst %.4f (element %.4f)\n", worst_wet, s.grid().hx());
  EXPECT_LE(worst_wet, s.grid().hx() + 1e-12);
}

}  // namespace

TEST(FillingVerification, NeatFillingTractionFreeDryWalls) {
  check_neat_filling(stokes::DryWalls::traction_free);
}
TEST(FillingVerification, NeatFillingFreeSlipDryWalls) { check_neat_filling(stokes::DryWalls::free_slip); }

// A particle in the upstream half of the buffer zone (x <= d/2, where the plug holds to ~2 %)
// moves at U and leaves the flow beyond two radii disturbed by less than 1 % of U.
TEST(FillingVerification, ParticleInTheBufferZoneDisturbsNothing) {
  auto c = neat_case(stokes::DryWalls::traction_free);
  c.nx = 160, c.ny = 40;  // h = 0.025 as in the paper; R = 2h
  c.filling->buffer_length = 1.0;
  c.boundaries.bottom.segments = {{-1e300, 1.0, stokes::BcType::velocity, {1, 0}},
                                  {1.0, 1e300, stokes::BcType::wetting, {0, 0}}};
  c.boundaries.top = c.boundaries.bottom;
  c.time.end = 0;
  sim::Simulation neat(c);
  neat.run({});
  c.particles.given = true;
  sim::ParticleSpec p;
  p.x = 0.4, p.y = 0.37, p.radius = 0.05;
  c.particles.list = {p};
  c.particles.collocation_points = 16;
  sim::Simulation with(c);
  with.run({});
  const auto& P = with.state().particles;
  std::printf("buffer-zone particle: U = (%.5f, %.1e), omega = %.1e\n", P.u[0], P.v[0], P.omega[0]);
  EXPECT_NEAR(P.u[0], 1.0, 0.01);
  EXPECT_NEAR(P.v[0], 0.0, 0.01);
  EXPECT_NEAR(P.omega[0], 0.0, 0.01 / *p.radius);
  const mesh::Grid& g = with.grid();
  double worst = 0;
  for (int J = 0; J < g.n_q2_rows(); ++J)
    for (int I = 0; I < g.n_q2_cols(); ++I) {
      const auto xy = g.q2_node_position(I, J);
      if (std::hypot(xy[0] - p.x, xy[1] - p.y) <= 2 * *p.radius) continue;
      const int n = g.q2_node(I, J);
      worst =
          std::max({worst, std::abs(with.state().flow.velocity[2 * n] - neat.state().flow.velocity[2 * n]),
                    std::abs(with.state().flow.velocity[2 * n + 1] - neat.state().flow.velocity[2 * n + 1])});
    }
  std::printf("buffer-zone particle: largest velocity change beyond 2R: %.2e of U\n", worst);
  EXPECT_LT(worst, 0.01);
}
