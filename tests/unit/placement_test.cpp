// Placement of the initial particles of a case (particles.random beside particles.list) in a
// channel periodic in x: the gap between two particles is measured to the nearest periodic image,
// so a pair either side of the seam x = 0 ≡ L is as close as it looks in the periodic domain. And
// the injection rule for a set (skip or refuse a centre too near a particle already there).
#include "particles/placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/Simulation.h"

using namespace moldfill;

namespace {
sim::Case periodic_random_case(int count, unsigned seed) {
  sim::Case c;
  c.name = "seam";
  c.length = 1, c.height = 0.4, c.nx = 20, c.ny = 8, c.periodic_x = true;
  c.particles.given = true;
  c.particles.radius = 0.03;
  sim::RandomPlacement r;
  r.count = count, r.region = {0, 1}, r.seed = seed, r.min_gap = 0.01;
  c.particles.random = r;
  c.output.fields = c.output.figures = false;
  return c;
}
}  // namespace

// Dense random placement over the whole periodic length: every pair, the ones across the seam
// included, keeps min_gap, and the contact diagnostics (which wrap) find no overlap.
TEST(Placement, RandomParticlesKeepTheGapAcrossThePeriodicSeam) {
  const double R = 0.03, g = 0.01, L = 1;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const auto c = periodic_random_case(40, seed);
    const sim::Simulation s(c);
    const auto& P = s.state().particles;
    ASSERT_EQ(P.size(), 40);
    const auto contacts = particles::detect_contacts(P, s.grid());
    EXPECT_EQ(contacts.overlaps, 0) << "seed " << seed << ", worst overlap " << contacts.worst_overlap;
    for (int i = 0; i < P.size(); ++i)
      for (int j = 0; j < i; ++j) {
        double dx = std::abs(P.x[i] - P.x[j]);
        dx = std::min(dx, L - dx);
        EXPECT_GE(std::hypot(dx, P.y[i] - P.y[j]), 2 * R + g)
            << "seed " << seed << ": particles " << P.id[j] << " at x = " << P.x[j] << " and " << P.id[i]
            << " at x = " << P.x[i];
      }
  }
}

// A random particle drawn next to the seam x = L overlaps a listed particle just after x = 0: the
// case is refused naming the listed particle, as it is when both lie on the same side.
TEST(Placement, RandomParticleOverlappingAListedOneAcrossTheSeamIsRefused) {
  auto c = periodic_random_case(1, 3);
  c.height = 0.1;  // y range of the random centres [0.04, 0.06]
  c.particles.random->region = {0.97, 1.0};
  sim::ParticleSpec listed;
  listed.x = 0.01, listed.y = 0.05;  // periodic distance to any random centre <= 0.04 + 0.02 < 2R
  c.particles.list = {listed};
  try {
    const sim::Simulation s(c);
    const auto& P = s.state().particles;
    FAIL() << "a random particle at x = " << P.x[1] << " overlaps the listed one at x = " << P.x[0]
           << " across x = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps listed particle 0"), std::string::npos) << e.what();
  }
  // the same on one side of the seam: refused today already
  c.particles.random->region = {0.03, 0.06};
  listed.x = 0.08;
  c.particles.list = {listed};
  EXPECT_THROW(sim::Simulation{c}, std::invalid_argument);
}

// The injection rule on its own: a pattern centre closer than min_gap to a particle already there
// is skipped and counted (the others are added, ids in order), or refused naming that particle.
TEST(Placement, InjectedSetSkipsOrRefusesACentreNearAParticle) {
  const mesh::Grid grid(10, 10, 1.0, 1.0);
  particles::ParticleSet P;
  P.add(7, 1, 0.3, 0.5, 0.05, 8);
  const std::vector<std::array<double, 2>> pattern{{0.2, 0.2}, {0.43, 0.5}, {0.2, 0.8}};  // 2nd: gap 0.03
  int next_id = 8;
  const particles::NewParticles add{particles::Circle{0.05}, 8, 2};
  EXPECT_EQ(particles::add_injected_set(P, grid, add, pattern, 0.01, false, 1.0, next_id), 0);
  ASSERT_EQ(P.size(), 4);  // 0.03 >= min_gap 0.01: added
  P.remove(3), P.remove(2), P.remove(1);
  next_id = 8;
  EXPECT_EQ(particles::add_injected_set(P, grid, add, pattern, 0.05, false, 1.0, next_id), 1);
  ASSERT_EQ(P.size(), 3);
  EXPECT_EQ(P.id[1], 8);
  EXPECT_EQ(P.id[2], 9);
  EXPECT_EQ(P.y[2], 0.8);
  EXPECT_EQ(P.set[2], 2);
  P.remove(2), P.remove(1);
  try {
    particles::add_injected_set(P, grid, add, pattern, 0.05, true, 1.0, next_id);
    FAIL() << "refused with on_overlap: error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps particle 7"), std::string::npos) << e.what();
  }
}
