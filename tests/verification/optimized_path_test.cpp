// The optimized solver path (solver.reuse: auto) against the plain pipeline (solver.reuse: none:
// analysis, factorization and solve from scratch at every Picard iteration of every step) on a
// small filling with 30 particles: the particle velocities must agree at every step, to 1e-8
// relative for a Newtonian fluid and to the nonlinear tolerance for Carreau–Yasuda (both paths
// converged to 1e-10). The same with the optimized path on two processes (the two-subdomain
// solver: DomainSplitSolver.cpp) against the plain pipeline on one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../common/sim_util.h"
#include "io/case_file.h"
#include "linalg/DirectSolver.h"
#include "sim/Simulation.h"

using namespace moldfill;

namespace {

std::vector<std::vector<double>> run(const std::string& fluid, const std::string& reuse, long* factorizations,
                                     int processes = 1) {
  // 20 steps Newtonian; 10 for Carreau, whose plain pipeline factorizes ~15 times a step
  const std::string end = fluid == "carreau" ? "0.025" : "0.05";
  std::vector<std::string> set = {"name=optimized-path",
                                  "domain.length=5",
                                  "mesh.nx=80",
                                  "mesh.ny=16",
                                  "filling.initial_fill_length=4",
                                  "particles.radius=0.07",
                                  "particles.collocation_points=10",
                                  "particles.random.count=30",
                                  "particles.random.region=[1, 4]",
                                  "particles.random.min_gap=0.065",
                                  "time.end=" + end,
                                  "output.interval=" + end,
                                  "solver.picard_tol=1e-10",
                                  "solver.reuse=" + reuse};
  if (fluid == "carreau")
    set.push_back("fluid={model: carreau-yasuda, eta0: 1, eta_inf: 0.2, lambda: 1.6, n: 0.2, a: 1.25}");
  const sim::Case c = io::parse_case(io::builtin_case_text("bench-450"), "bench-450", set);
  const linalg::ScopedParallelism parallelism({processes, 1000});  // this mesh has ≈ 22 000 unknowns
  sim::Simulation s(c);
  test::VelocityRecorder rec(s);
  s.run({&rec});
  if (factorizations) *factorizations = s.totals().factorizations;
  if (processes == 2) {
    EXPECT_GT(linalg::solver_workers_peak_memory_bytes(), 0) << "the two-subdomain solver did not split";
  }
  return rec.steps;
}

/// The optimized path on one and on two processes against one plain run (the plain pipeline is
/// the costly part: one run serves both).
void compare(const std::string& fluid, double tol) {
  long f_plain = 0;
  const auto plain = run(fluid, "none", &f_plain);
  ASSERT_GE(plain.size(), fluid == "carreau" ? 10u : 20u);
  for (const int processes : {1, 2}) {
    long f_opt = 0;
    const auto opt = run(fluid, "auto", &f_opt, processes);
    ASSERT_EQ(opt.size(), plain.size()) << processes << " process(es)";
    for (std::size_t n = 0; n < opt.size(); ++n) {
      ASSERT_EQ(opt[n].size(), plain[n].size());
      ASSERT_GE(opt[n].size(), 3u * 30);
      EXPECT_LE(test::max_relative_difference(opt[n], plain[n]), tol)
          << fluid << ", step " << n << ", " << processes << " process(es)";
    }
    if (fluid == "carreau") {
      EXPECT_LT(f_opt, f_plain) << "the optimized path should factorize less often (" << processes
                                << " process(es))";
    }
  }
}

}  // namespace

TEST(OptimizedPath, NewtonianParticleVelocitiesOnOneAndTwoProcessesMatchPlainPipeline) {
  compare("newtonian", 1e-8);
}

TEST(OptimizedPath, CarreauParticleVelocitiesOnOneAndTwoProcessesMatchPlainPipeline) {
  compare("carreau", 1e-8);
}
