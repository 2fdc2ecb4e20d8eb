// The two-subdomain solver (src/linalg/DomainSplitSolver.cpp: the halves of the top nested-
// dissection level factorized by two processes, the interface solved densely) against one MUMPS
// instance on the same systems, in the set-ups that make a half's own system singular unless the
// right dofs join the interface: the inlet half is enclosed by Dirichlet walls and the separator
// (a constant-pressure null space of its own), a particle smaller than an element lies inside an
// element next to the separator (all its multipliers in the interface), one straddles the
// separator, one has a point on the separator line and one a point 1e-3 h from it; and an interface
// between viscosities eleven orders apart, which the solver must equilibrate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../common/test_util.h"
#include "io/case_file.h"
#include "linalg/DirectSolver.h"
#include "sim/Simulation.h"

using namespace moldfill;
using stokes::BcType;
using test::disk;
using test::side;

namespace {

sim::Case split_case() {
  sim::Case c;
  c.name = "split";
  c.length = 4, c.height = 1, c.nx = 40, c.ny = 10, c.periodic_x = false;  // separator at x = 2
  c.fluid = rheology::Newtonian{1.0};
  c.time.end = 0;
  c.output.fields = c.output.figures = false;
  c.boundaries.left = side(BcType::velocity, {1, 0});
  c.boundaries.bottom = side(BcType::velocity);
  c.boundaries.top = side(BcType::velocity);
  c.boundaries.right = side(BcType::traction_free);
  c.particles.given = true;
  c.particles.list = {disk(1.0, 0.5, 0.1),        // inside the inlet half
                      disk(1.95, 0.55, 0.03),     // inside element (19, 5), next to the separator
                      disk(2.0, 0.82, 0.08),      // straddling it
                      disk(1.9375, 0.2, 0.0625),  // its point k = 0 exactly on the separator line
                      disk(2.0401, 0.4, 0.04)};   // its leftmost point 1e-4 from it
  return c;
}

struct SplitResult {
  std::vector<double> velocity, particles;
  std::int64_t worker_memory = 0;
};

SplitResult solve(int processes) {
  const linalg::ScopedParallelism parallelism({processes, 100});
  SplitResult r;
  {
    sim::Simulation s(split_case());
    s.run({});
    r.velocity = s.state().flow.velocity;
    const auto& P = s.state().particles;
    for (int i = 0; i < P.size(); ++i) r.particles.insert(r.particles.end(), {P.u[i], P.v[i], P.omega[i]});
    r.worker_memory = linalg::solver_workers_peak_memory_bytes();
  }
  return r;
}

double rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, s = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    d = std::max(d, std::abs(a[k] - b[k])), s = std::max(s, std::abs(b[k]));
  return d / s;
}

}  // namespace

TEST(DomainSplit, TwoProcessesSolveTheSameSystemAsOne) {
  const SplitResult one = solve(1), two = solve(2);
  EXPECT_EQ(one.worker_memory, 0);
  EXPECT_GT(two.worker_memory, 0) << "the system was not split";
  ASSERT_EQ(one.velocity.size(), two.velocity.size());
  ASSERT_EQ(one.particles.size(), 15u);
  ASSERT_EQ(two.particles.size(), 15u);
  const double dv = rel_diff(two.velocity, one.velocity), dp = rel_diff(two.particles, one.particles);
  std::printf("max velocity difference %.2e, particle velocities %.2e (relative to the largest)\n", dv, dp);
  EXPECT_LT(dv, 1e-10);
  EXPECT_LT(dp, 1e-10);
}

// Periodic in x the two halves couple through the wrap-around column: the solver must notice and
// solve in one piece; the two-thread assembly must leave the shared first/last column alone.
TEST(DomainSplit, PeriodicChannelFallsBackToOnePieceWithTheSameSolution) {
  auto periodic = [] {
    sim::Case c = split_case();
    c.periodic_x = true;
    c.boundaries.left = c.boundaries.right = stokes::SideBc{};
    c.boundaries.bottom = side(BcType::velocity, {-0.5, 0});
    c.boundaries.top = side(BcType::velocity, {0.5, 0});
    return c;
  };
  std::vector<double> v[2];
  std::int64_t worker[2] = {0, 0};
  for (int processes : {1, 2}) {
    const linalg::ScopedParallelism parallelism({processes, 100});
    sim::Simulation s(periodic());
    s.run({});
    v[processes - 1] = s.state().flow.velocity;
    worker[processes - 1] = linalg::solver_workers_peak_memory_bytes();
  }
  EXPECT_EQ(worker[1], 0) << "a coupled split must not be used";
  ASSERT_EQ(v[0].size(), v[1].size());
  EXPECT_LT(rel_diff(v[1], v[0]), 1e-12);
}

// A lubricated pair whose rings lie in the two halves (columns 17–18 and 21–22, the separator at
// x = 2, none next to it), coupled only by lubrication (cutoff 4 R reaches the gap of 3 R): their
// (U, V, ω) join the interface together, so the split is used and solves what one process solves.
TEST(DomainSplit, LubricatedPairAcrossTheSeparator) {
  auto pair_case = [](bool lubricated) {
    sim::Case c = split_case();
    c.particles.list = {disk(1.8, 0.45, 0.08), disk(2.2, 0.5, 0.08)};
    c.particles.lubrication = {lubricated, 4.0};
    return c;
  };
  std::vector<double> p[2][2];
  std::int64_t worker[2] = {0, 0};
  for (int processes : {1, 2})
    for (bool lubricated : {false, true}) {
      const linalg::ScopedParallelism parallelism({processes, 100});
      sim::Simulation s(pair_case(lubricated));
      s.run({});
      const auto& P = s.state().particles;
      for (int i = 0; i < P.size(); ++i)
        p[processes - 1][lubricated].insert(p[processes - 1][lubricated].end(), {P.u[i], P.v[i], P.omega[i]});
      if (lubricated) worker[processes - 1] = linalg::solver_workers_peak_memory_bytes();
    }
  ASSERT_EQ(p[0][1].size(), 6u);
  EXPECT_GT(rel_diff(p[0][1], p[0][0]), 1e-3) << "the lubrication did not act";
  EXPECT_EQ(worker[0], 0);
  EXPECT_GT(worker[1], 0) << "the lubricated pair kept the system from being split";
  const double d = rel_diff(p[1][1], p[0][1]);
  std::printf("lubricated pair: split against one process %.2e (relative to the largest)\n", d);
  EXPECT_LT(d, 1e-10);
}

// Viscosities many orders apart across the interface (a filling whose melt of η = 1e7 meets air of
// η = 1e-4 at the separator; paper-thermal's frozen skin, ×1e4 and shifted, next to the air at 1e-3
// stopped its run at step 1774 so): the interface system's unscaled condition estimate is 1.5e-18,
// below the singularity guard of 1e-15 (the test fails without the equilibration). Equilibrated,
// two processes solve what one does.
TEST(DomainSplit, InterfaceAcrossViscositiesElevenOrdersApartIsEquilibratedNotSingular) {
  auto two_fluids = [] {
    return io::parse_case(R"(name: split-filling
domain: {length: 4, height: 1, periodic_x: false}
mesh: {nx: 40, ny: 10}
fluid: {model: newtonian, viscosity: 1.0e7}
air: {viscosity: 1.0e-4}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 2, dry_walls: traction_free}
particles:
  list: [{x: 1.0, y: 0.5, radius: 0.1}, {x: 2.0, y: 0.82, radius: 0.08}]
time: {dt: 0.01, end: 0.01}
output: {fields: false, figures: false}
)",
                          "test");
  };
  std::vector<double> v[2];
  for (int processes : {1, 2}) {
    const linalg::ScopedParallelism parallelism({processes, 100});
    sim::Simulation s(two_fluids());
    ASSERT_NO_THROW(s.run({})) << processes << " process(es)";
    v[processes - 1] = s.state().flow.velocity;
  }
  ASSERT_EQ(v[0].size(), v[1].size());
  EXPECT_LT(rel_diff(v[1], v[0]), 1e-8);
}
