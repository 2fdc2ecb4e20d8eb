// Reuse of the symbolic analysis while the pattern of the particle rows and the pivot order stay
// unchanged (StokesSystem::solve). A small filling with 3 particles and a short time step, so that
// a collocation point enters another element only every few steps: the pattern changes during
// the run, but not at every step. The optimized path (solver.reuse: auto) must analyse fewer
// times than it solves and more than once, and its particle velocities at every step and its
// positions at the end must equal those of the plain pipeline (a fresh analysis at every solve)
// to round-off, on one process and on two (the two-subdomain solver). A reuse across a changed
// pattern would factorize the new values in the old positions (the number of entries does not
// change when a point moves to another element) and fail the comparison.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../common/sim_util.h"
#include "io/case_file.h"
#include "linalg/DirectSolver.h"
#include "sim/Simulation.h"

using namespace moldfill;

namespace {

struct RunResult {
  std::vector<std::vector<double>> velocities;  // (U, V, ω) of every particle after every step
  std::vector<double> positions;                // (x, y) of every particle at the end
  int analyses = 0, factorizations = 0;
};

RunResult run(const std::string& reuse, int processes) {
  const std::vector<std::string> set = {"name=analysis-reuse",
                                        "domain.length=5",
                                        "mesh.nx=80",
                                        "mesh.ny=16",
                                        "filling.initial_fill_length=4",
                                        "particles.radius=0.07",
                                        "particles.collocation_points=10",
                                        "particles.random.count=3",
                                        "particles.random.region=[1, 4]",
                                        "particles.random.min_gap=0.3",
                                        "time.dt=0.0005",
                                        "time.end=0.02",
                                        "output.interval=0.02",
                                        "solver.reuse=" + reuse};
  const sim::Case c = io::parse_case(io::builtin_case_text("bench-450"), "bench-450", set);
  const linalg::ScopedParallelism parallelism({processes, 1000});  // this mesh has ≈ 22 000 unknowns
  sim::Simulation s(c);
  test::VelocityRecorder rec(s);
  s.run({&rec});
  RunResult r;
  r.velocities = std::move(rec.steps);
  const auto& P = s.state().particles;
  for (int i = 0; i < P.size(); ++i) r.positions.insert(r.positions.end(), {P.x[i], P.y[i]});
  r.analyses = s.totals().analyses;
  r.factorizations = s.totals().factorizations;
  if (processes == 2) {
    EXPECT_GT(linalg::solver_workers_peak_memory_bytes(), 0) << "the two-subdomain solver did not split";
  }
  return r;
}

}  // namespace

TEST(AnalysisReuse, ReusedAnalysisSolvesEqualFreshAnalysesWhileThePatternChangesSometimes) {
  for (const int processes : {1, 2}) {
    const RunResult plain = run("none", processes);
    const RunResult opt = run("auto", processes);
    ASSERT_GE(plain.velocities.size(), 40u);
    ASSERT_EQ(opt.velocities.size(), plain.velocities.size());
    ASSERT_EQ(plain.positions.size(), 6u);
    ASSERT_EQ(opt.positions.size(), plain.positions.size());
    // the plain pipeline analyses at every solve; the optimized one only after a pattern change
    EXPECT_EQ(plain.analyses, plain.factorizations) << processes << " process(es)";
    EXPECT_EQ(opt.factorizations, plain.factorizations) << processes << " process(es)";
    EXPECT_LT(opt.analyses, opt.factorizations / 2)
        << processes << " process(es): the analysis was not reused";
    EXPECT_GT(opt.analyses, 2) << processes
                               << " process(es): the pattern never changed, the test tests nothing";
    double worst = 0;
    for (std::size_t n = 0; n < opt.velocities.size(); ++n) {
      ASSERT_EQ(opt.velocities[n].size(), 9u);
      const double d = test::max_relative_difference(opt.velocities[n], plain.velocities[n]);
      worst = std::max(worst, d);
      EXPECT_LE(d, 1e-12) << "step " << n << ", " << processes << " process(es)";
    }
    const double dx = test::max_relative_difference(opt.positions, plain.positions);
    EXPECT_LE(dx, 1e-14) << processes << " process(es)";
    std::printf(
        "%d process(es): %d analyses for %d factorizations (plain: %d); velocities differ by %.3g, "
        "end positions by %.3g (relative)\n",
        processes, opt.analyses, opt.factorizations, plain.analyses, worst, dx);
  }
}
