// The energy equation's implicit system (src/thermal/EnergyOperator): its pattern is fixed by the grid,
// so CHOLMOD's symbolic analysis is done once and every later step refactorizes the values alone.
// Over steps whose materials and wall conditions change (a moving front, moving disks of other
// c*, k*, walls wetted as the front passes), the reused analysis gives the θ of a fresh operator
// (analysed anew every step) bit for bit: the same ordering, the same arithmetic. The transient
// solve by conjugate gradients: within 1e-10 of the factorization's θ, the heat balance (the
// residual's sum) to round-off, and the factorization when CG runs out of its iteration budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "mesh/Grid.h"
#include "particles/ParticleSet.h"
#include "thermal/EnergyOperator.h"

namespace moldfill {
namespace {

using mesh::Side;
using thermal::WallPoint;

TEST(EnergyOperatorReuse, OneAnalysisOverManyStepsGivesTheThetaOfAFreshAnalysis) {
  const mesh::Grid g(40, 8, 4.0, 1.0);
  thermal::ThermalSpec spec;
  spec.peclet = 50;
  spec.particle_capacity = 0.5, spec.particle_conductivity = 3;
  const double dt = 0.01;
  thermal::EnergyOperator reused(g);
  std::vector<double> th(reused.n_dofs()), th_fresh(reused.n_dofs());
  for (int e = 0; e < g.n_elements(); ++e)
    for (int k = 0; k < 4; ++k) th[4 * e + k] = g.element_center(e)[0] < 2 ? 1.0 : 0.2;
  th_fresh = th;
  const int steps = 6;
  for (int s = 0; s < steps; ++s) {
    // the front at x_f (φ nodal: 1 behind it), two disks moving across elements
    const double xf = 2 + 0.17 * s;
    std::vector<double> phi(4 * g.n_elements());
    for (int e = 0; e < g.n_elements(); ++e) {
      const auto c = g.element_center(e);
      const double xs[4] = {c[0] - 0.5 * g.hx(), c[0] + 0.5 * g.hx(), c[0] + 0.5 * g.hx(),
                            c[0] - 0.5 * g.hx()};
      for (int k = 0; k < 4; ++k) phi[4 * e + k] = xs[k] < xf ? 1.0 : 0.0;
    }
    particles::ParticleSet P;
    P.add(0, 1, 1.2 + 0.05 * s, 0.5, 0.15, 8);
    P.add(1, 1, 1.7 + 0.04 * s, 0.3 + 0.03 * s, 0.12, 8);
    const thermal::Materials mat(g, spec, phi, &P);
    const thermal::WallCondition wall = [xf](Side side, double x) -> WallPoint {
      if (side == Side::left) return {WallPoint::dirichlet, 1.0};
      if (side == Side::right || x > xf) return {};
      return {WallPoint::dirichlet, 0.0};
    };
    auto step = [&](thermal::EnergyOperator& op, std::vector<double>& theta) {
      op.assemble(mat, wall, spec.peclet, dt);
      std::vector<double> b(theta.size());
      op.mass_times(theta, b);
      for (std::size_t k = 0; k < b.size(); ++k) b[k] = b[k] / dt + op.dirichlet_rhs()[k];
      op.solve(b);
      theta = b;
    };
    step(reused, th);
    thermal::EnergyOperator fresh(g);
    step(fresh, th_fresh);
    EXPECT_EQ(fresh.analyses(), 1);
    double diff = 0, size = 0;
    for (std::size_t k = 0; k < th.size(); ++k)
      diff = std::max(diff, std::abs(th[k] - th_fresh[k])), size = std::max(size, std::abs(th[k]));
    EXPECT_EQ(diff, 0.0) << "step " << s << ": max |θ_reused − θ_fresh| = " << diff << " (max |θ| " << size
                         << ")";
  }
  EXPECT_EQ(reused.analyses(), 1);
  EXPECT_EQ(reused.factorizations(), steps);
}

// The melt's element and edge blocks are computed once per row and copied (EnergyOperator::assemble):
// on graded rows every row has its own blocks. θ = y/H between a wall at θ = 0 and one at θ = 1, melt
// everywhere (every block but the first of each row a copy), is a steady solution that the Q1disc
// SIPG system holds exactly: one backward-Euler step from it must return it to round-off. A block of
// the wrong row (another height) breaks the balance in that row.
TEST(EnergyOperatorGraded, SteadyLinearConductionAcrossGradedRowsIsKeptToRoundOff) {
  const mesh::Grid g(12, 14, 2.0, 1.0, /*periodic_x=*/true, /*wall_cell=*/0.01);
  ASSERT_TRUE(g.graded());
  ASSERT_GT(g.hy_max() / g.hy_min(), 5);
  thermal::ThermalSpec spec;
  spec.peclet = 20;
  const std::vector<double> phi(4 * g.n_elements(), 1.0);
  const thermal::Materials mat(g, spec, phi, nullptr);
  const thermal::WallCondition wall = [](Side side, double) -> WallPoint {
    return {WallPoint::dirichlet, side == Side::top ? 1.0 : 0.0};
  };
  thermal::EnergyOperator op(g);
  const double dt = 0.01;
  op.assemble(mat, wall, spec.peclet, dt);
  std::vector<double> theta(op.n_dofs()), b(op.n_dofs());
  for (int e = 0; e < g.n_elements(); ++e) {
    const double yc = g.element_center(e)[1], h = g.hy(g.element_j(e));
    const double ys[4] = {yc - 0.5 * h, yc - 0.5 * h, yc + 0.5 * h, yc + 0.5 * h};  // corners 0..3
    for (int k = 0; k < 4; ++k) theta[4 * e + k] = ys[k] / g.height();
  }
  op.mass_times(theta, b);
  for (std::size_t k = 0; k < b.size(); ++k) b[k] = b[k] / dt + op.dirichlet_rhs()[k];
  op.solve(b);
  double worst = 0;
  for (std::size_t k = 0; k < b.size(); ++k) worst = std::max(worst, std::abs(b[k] - theta[k]));
  EXPECT_LT(worst, 1e-12) << "max |θ¹ − θ⁰| after one step from the steady linear profile";
}

// A melt slab with a front, a disk of other c*, k* and cold walls: one backward-Euler step by CG
// (from θ*) against the factorization's, for a mass-dominated system (Pe = 1000: CG converges) and a
// diffusion-dominated one (Pe = 0.01, Δt = 1: it does not within its budget, the factorization
// solves it and the next direct_after_failure systems).
TEST(EnergyOperatorCg, ConjugateGradientsMatchTheFactorizationAndKeepTheHeatBalance) {
  const mesh::Grid g(60, 12, 5.0, 1.0);
  struct Case {
    double peclet, dt;
    bool converges;
  };
  for (const Case& c : {Case{1000.0, 0.0025, true}, Case{0.01, 1.0, false}}) {
    const double peclet = c.peclet, dt = c.dt;
    const bool converges = c.converges;
    thermal::ThermalSpec spec;
    spec.peclet = peclet;
    spec.particle_capacity = 0.5, spec.particle_conductivity = 3;
    std::vector<double> phi(4 * g.n_elements()), theta(4 * g.n_elements());
    for (int e = 0; e < g.n_elements(); ++e)
      for (int k = 0; k < 4; ++k) {
        const bool melt = g.element_center(e)[0] < 3.3;
        phi[4 * e + k] = melt ? 1.0 : 0.0;
        theta[4 * e + k] = melt ? 1.0 : 0.1;
      }
    particles::ParticleSet P;
    P.add(0, 1, 1.5, 0.45, 0.2, 8);
    const thermal::Materials mat(g, spec, phi, &P);
    const thermal::WallCondition wall = [](Side side, double x) -> WallPoint {
      if (side == Side::left) return {WallPoint::dirichlet, 1.0};
      if (side == Side::right || x > 3.3) return {};
      return {WallPoint::dirichlet, 0.0};
    };
    thermal::EnergyOperator direct(g), cg(g);
    auto rhs = [&](thermal::EnergyOperator& op) {
      op.assemble(mat, wall, spec.peclet, dt);
      std::vector<double> b(theta.size());
      op.mass_times(theta, b);
      for (std::size_t k = 0; k < b.size(); ++k) b[k] = b[k] / dt + op.dirichlet_rhs()[k];
      return b;
    };
    std::vector<double> x_direct = rhs(direct), x_cg = rhs(cg);
    const std::vector<double> b = x_cg;
    direct.solve(x_direct);
    cg.solve(x_cg, theta);
    EXPECT_GT(cg.cg_budget(), 10);
    EXPECT_EQ(cg.cg_solves(), converges ? 1 : 0) << "Pe " << peclet;
    EXPECT_EQ(cg.direct_solves(), converges ? 0 : 1) << "Pe " << peclet;
    double diff = 0, sum_r = 0, sum_b = 0;
    const Eigen::Map<const Eigen::VectorXd> xv(x_cg.data(), static_cast<Eigen::Index>(x_cg.size()));
    const Eigen::VectorXd Ax = cg.matrix() * xv;
    for (std::size_t k = 0; k < b.size(); ++k) {
      diff = std::max(diff, std::abs(x_cg[k] - x_direct[k]));
      sum_r += b[k] - Ax[static_cast<Eigen::Index>(k)], sum_b += std::abs(b[k]);
    }
    if (converges) {
      EXPECT_LT(diff, 1e-10) << "max |θ_cg − θ_direct|";
    } else {
      EXPECT_EQ(diff, 0.0) << "the fallback is the factorization";
      // the next systems go to the factorization without trying CG
      std::vector<double> again = rhs(cg);
      cg.solve(again, theta);
      EXPECT_EQ(cg.direct_solves(), 2);
      EXPECT_EQ(cg.cg_solves(), 0);
    }
    // the constant shift: measured 3.3e-17 with it, 2.4e-16 without (the factorization's 7.2e-17)
    EXPECT_LT(std::abs(sum_r), 1e-16 * sum_b) << "the heat balance (the residual's sum), Pe " << peclet;
  }
}

}  // namespace
}  // namespace moldfill
