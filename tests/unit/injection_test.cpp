// Particle injection in the time loop (docs/method.md §2): sets inside the allowed part of the buffer zone,
// the same pattern every set, reproduced from the seed, and clashes skipped and counted or refused.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/Simulation.h"

using namespace moldfill;

namespace {
sim::Case injection_case() {
  sim::Case c;
  c.name = "inj";
  c.length = 3, c.height = 1, c.nx = 30, c.ny = 10;
  sim::Filling f;
  f.buffer_length = 1;
  c.filling = f;
  auto& b = c.boundaries;
  b.left.segments = {{-1e300, 1e300, stokes::BcType::velocity, {1, 0}}};
  b.right.segments = {{-1e300, 1e300, stokes::BcType::traction_free, {0, 0}}};
  b.bottom.segments = {{-1e300, 1.0, stokes::BcType::velocity, {1, 0}},
                       {1.0, 1e300, stokes::BcType::wetting, {0, 0}}};
  b.top = b.bottom;
  c.particles.given = true;
  c.particles.radius = 0.05;
  sim::Injection inj;
  inj.per_set = 10, inj.interval = 1.0, inj.until = 2.0, inj.seed = 11, inj.min_gap = 0.01;
  c.particles.injection = inj;
  c.time.dt = 0.05, c.time.end = 2.0;
  c.output.interval = 1.0;
  c.output.fields = c.output.figures = false;
  return c;
}
struct SetRecorder : sim::Observer {
  std::vector<particles::ParticleSet> at_output;
  void on_output(const sim::State& s) override { at_output.push_back(s.particles); }
};
}  // namespace

TEST(Injection, SetsInsideTheAllowedRegionWithTheSamePattern) {
  const auto c = injection_case();
  sim::Simulation s(c);
  const particles::ParticleSet P0 = s.state().particles;  // a copy: the run moves them
  ASSERT_EQ(P0.size(), 10);
  const double R = 0.05, g = 0.01, d = 1.0;
  for (int i = 0; i < P0.size(); ++i) {
    EXPECT_GE(P0.x[i], R + g);
    EXPECT_LE(P0.x[i], d - 2 * R - g);
    EXPECT_GE(P0.y[i], R + g);
    EXPECT_LE(P0.y[i], 1 - R - g);
    for (int j = 0; j < i; ++j) EXPECT_GE(std::hypot(P0.x[i] - P0.x[j], P0.y[i] - P0.y[j]), 2 * R + g);
  }
  SetRecorder rec;
  s.run({&rec});
  ASSERT_EQ(rec.at_output.size(), 3u);  // t = 0, 1, 2
  // at t = 1 the second set sits exactly where the first started (same_pattern)
  const auto& P1 = rec.at_output[1];
  ASSERT_EQ(P1.size(), 20);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(P1.set[10 + i], 2);
    EXPECT_EQ(P1.x[10 + i], P0.x[i]);
    EXPECT_EQ(P1.y[10 + i], P0.y[i]);
  }
  // the third set arrives at t = 2; fast core particles of the first may have left at the outlet
  EXPECT_EQ(rec.at_output[2].size() + s.totals().particles_removed, 30);
  EXPECT_EQ(s.totals().skipped_injections, 0);
  // the same seed gives the same particles, another seed others
  sim::Simulation again(c);
  EXPECT_EQ(again.state().particles.x, P0.x);
  auto c2 = c;
  c2.particles.injection->seed = 12;
  sim::Simulation other(c2);
  EXPECT_NE(other.state().particles.x, P0.x);
  // same_pattern: false draws a new configuration per set
  auto c3 = c;
  c3.particles.injection->same_pattern = false;
  sim::Simulation fresh(c3);
  SetRecorder rec3;
  fresh.run({&rec3});
  bool all_same = true;
  for (int i = 0; i < 10; ++i) all_same &= rec3.at_output[1].x[10 + i] == rec3.at_output[0].x[i];
  EXPECT_FALSE(all_same);
}

TEST(Injection, ClashWithAParticleInTheZoneIsSkippedOrRefused) {
  auto c = injection_case();
  const auto first = sim::Simulation(c).state().particles;
  // a listed particle sitting on the pattern's first position
  sim::ParticleSpec p;
  p.x = first.x[0], p.y = first.y[0];
  c.particles.list = {p};
  sim::Simulation s(c);
  EXPECT_EQ(s.state().particles.size(), 1 + 9);
  EXPECT_EQ(s.totals().skipped_injections, 1);
  c.particles.injection->on_overlap_error = true;
  try {
    sim::Simulation refused(c);
    FAIL() << "an overlapping injection must stop the run with on_overlap: error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps particle 0"), std::string::npos) << e.what();
  }
}
