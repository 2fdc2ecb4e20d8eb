// Unit tests of the DG concentration operator, TVD-RK3, CFL substepping and front diagnostics.
#include "concentration/concentration.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <functional>
#include <random>

#include "../common/dg_util.h"

namespace {

using moldfill::mesh::Grid;
using moldfill::mesh::Side;
namespace conc = moldfill::concentration;
using Velocity = std::vector<double>;  // Q2 nodal velocity, u at [2n], v at [2n + 1]

/// Q1disc nodal interpolant of a function.
std::vector<double> nodal(const Grid& g, const std::function<double(double, double)>& f) {
  std::vector<double> phi(4 * g.n_elements());
  for (int e = 0; e < g.n_elements(); ++e)
    for (int k = 0; k < 4; ++k) {
      const auto x = g.to_physical(g.element_i(e), g.element_j(e), k % 2 ? 1 : -1, k / 2 ? 1 : -1);
      phi[4 * e + k] = f(x[0], x[1]);
    }
  return phi;
}

double max_abs_diff(const std::vector<double>& a, double c) {
  double m = 0;
  for (const double v : a) m = std::max(m, std::abs(v - c));
  return m;
}

/// max |L(φ) + u·∇φ| for uniform u = (0.7, −0.4) and linear φ = 1 + 2x − 3y on g (of length 2,
/// height 1) with exact inflow values: every trace is exact, so L(φ) = −u·∇φ to round-off.
double linear_field_residual(const Grid& g) {
  const auto phi_exact = [](double x, double y) { return 1 + 2 * x - 3 * y; };
  conc::DgAdvection op(g);
  conc::BoundaryInflow inflow{[&](Side side, double s) {
    switch (side) {
      case Side::left:
        return phi_exact(0, s);
      case Side::right:
        return phi_exact(2, s);
      case Side::bottom:
        return phi_exact(s, 0);
      default:
        return phi_exact(s, 1);
    }
  }};
  op.set_velocity(moldfill::test::interpolate_velocity(g, [](double, double) {
    return std::array<double, 2>{0.7, -0.4};
  }));
  const auto phi = nodal(g, phi_exact);
  std::vector<double> L(phi.size());
  op.rhs(phi, op.inflow_flux(inflow), L);
  return max_abs_diff(L, -(0.7 * 2 + 0.4 * 3));
}

TEST(Concentration, LinearFieldIsAdvectedExactly) {
  EXPECT_LT(linear_field_residual(Grid(5, 4, 2.0, 1.0)), 1e-12);
}

TEST(Concentration, ConstantIsPreservedByTranslationAndRotation) {
  // Uniform translation and a solid-body rotation (linear, so its Q2 interpolant is exact and
  // exactly divergence-free): φ ≡ 1 with φ_ext = 1 stays 1 to round-off.
  const Grid g(16, 12, 2.0, 1.5);
  conc::DgAdvection op(g);
  for (const auto& u : std::vector<std::function<std::array<double, 2>(double, double)>>{
           [](double, double) {
             return std::array<double, 2>{1.0, 0.3};
           },
           [](double x, double y) {
             return std::array<double, 2>{-(y - 0.7), x - 1.1};
           }}) {
    op.set_velocity(moldfill::test::interpolate_velocity(g, u));
    const auto in = op.inflow_flux(conc::uniform_inflow(1.0));
    std::vector<double> phi(op.n_dofs(), 1.0);
    for (int n = 0; n < 20; ++n) conc::advance_field(op, in, phi, 0.05);
    EXPECT_LT(max_abs_diff(phi, 1.0), 1e-13);
  }
}

TEST(Concentration, SecondFieldSharesTheOperatorWithItsOwnInflow) {
  // One frozen velocity, two fields advanced one after the other with the same operator and stage
  // storage: φ with the filling inflow (1 on the inlet, 0 elsewhere) and θ ≡ 0.7 with inflow 0.7
  // (and 99 on the outflow sides, where no inflow value may enter). u = (1 − (y − ½)/2, 0.3 + x/2)
  // is linear and divergence-free, so θ stays 0.7 to round-off and its inflow per side is exact.
  const Grid g(16, 10, 2.0, 1.0);
  conc::DgAdvection op(g), op_phi(g);
  const auto u = moldfill::test::interpolate_velocity(g, [](double x, double y) {
    return std::array<double, 2>{1 - 0.5 * (y - 0.5), 0.3 + 0.5 * x};
  });
  op.set_velocity(u);
  op_phi.set_velocity(u);
  std::array<double, 4> theta_ext{};
  theta_ext[static_cast<int>(Side::left)] = theta_ext[static_cast<int>(Side::bottom)] = 0.7;
  theta_ext[static_cast<int>(Side::right)] = theta_ext[static_cast<int>(Side::top)] = 99;
  const auto in_phi = op.inflow_flux(moldfill::test::filling_inflow()),
             in_theta = op.inflow_flux(conc::side_inflow(theta_ext));
  auto phi = conc::project_initial_fill(g, 0.5), phi_alone = phi;
  std::vector<double> theta(op.n_dofs(), 0.7);
  const double dt = 0.05, q_left = 1.0, q_bottom = 1.6;  // ∫ u·n over the inflow sides
  for (int n = 0; n < 30; ++n) {
    const auto rp = conc::advance_field(op, in_phi, phi, dt);
    const auto rt = conc::advance_field(op, in_theta, theta, dt);
    conc::advance_field(op_phi, op_phi.inflow_flux(moldfill::test::filling_inflow()), phi_alone, dt);
    ASSERT_EQ(phi, phi_alone) << "step " << n;  // θ's stages leave φ's step untouched, bit for bit
    EXPECT_NEAR(rt.flux.in[static_cast<int>(Side::left)], 0.7 * q_left * dt, 1e-14);
    EXPECT_NEAR(rt.flux.in[static_cast<int>(Side::bottom)], 0.7 * q_bottom * dt, 1e-14);
    EXPECT_EQ(rt.flux.in[static_cast<int>(Side::right)], 0.0);
    EXPECT_EQ(rt.flux.in[static_cast<int>(Side::top)], 0.0);
    EXPECT_NEAR(rt.flux.net_in(), 0.0, 1e-14);
    EXPECT_NEAR(rp.flux.in[static_cast<int>(Side::left)], q_left * dt, 1e-14);
    EXPECT_EQ(rp.flux.in[static_cast<int>(Side::bottom)], 0.0);
  }
  EXPECT_LT(max_abs_diff(theta, 0.7), 1e-13);
  EXPECT_GT(max_abs_diff(phi, 0.0), 0.5);  // φ did move
  // An InflowFlux belongs to the velocity it was made for.
  op.set_velocity(u);
  std::vector<double> L(op.n_dofs());
  EXPECT_THROW(op.rhs(theta, in_theta, L), std::invalid_argument);
}

TEST(Concentration, RippleOfConstantUnderQ2InterpolatedCellularFlow) {
  // ψ = sin(πx) sin(πy)/π: u = (sin πx cos πy, −cos πx sin πy), divergence-free, but its Q2
  // interpolant is not, and L(1) = −M⁻¹∫(∇·u_h) w ≠ 0. Measure the ripple of φ ≡ 1 after t = 0.5.
  std::vector<double> ripple;
  for (const int n : {8, 16, 32}) {
    const Grid g(n, n, 1.0, 1.0);
    conc::DgAdvection op(g);
    op.set_velocity(moldfill::test::interpolate_velocity(g, [](double x, double y) {
      return std::array<double, 2>{std::sin(M_PI * x) * std::cos(M_PI * y),
                                   -std::cos(M_PI * x) * std::sin(M_PI * y)};
    }));
    std::vector<double> phi(op.n_dofs(), 1.0);
    conc::advance_field(op, op.inflow_flux(conc::uniform_inflow(1.0)), phi, 0.5);
    ripple.push_back(max_abs_diff(phi, 1.0));
  }
  std::printf("ripple max|phi-1| at t=0.5, h=1/8,1/16,1/32: %.3e %.3e %.3e\n", ripple[0], ripple[1],
              ripple[2]);
  EXPECT_LT(ripple[0], 1e-2);
  EXPECT_GT(ripple[2], 1e-14);                       // it is a real effect, not round-off...
  EXPECT_GT(std::log2(ripple[1] / ripple[2]), 1.8);  // ...that vanishes as the Q2 divergence error
}

TEST(Concentration, VolumeChangesExactlyByBoundaryFluxes) {
  // Arbitrary (not divergence-free) Q2 velocity with inflow and outflow on every side.
  const Grid g(12, 7, 3.0, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  Velocity flow = moldfill::test::interpolate_velocity(g, [](double x, double y) {
    return std::array<double, 2>{1 + 0.5 * std::sin(3 * y), 0.8 * std::cos(2 * x)};
  });
  for (auto& v : flow) v += 0.3 * d(rng);
  conc::DgAdvection op(g);
  op.set_velocity(flow);
  const auto in = op.inflow_flux(moldfill::test::filling_inflow());
  auto phi = conc::project_initial_fill(g, 1.3);
  for (auto& f : phi) f += 0.1 * d(rng);
  for (int n = 0; n < 30; ++n) {
    const double v0 = conc::fluid_volume(g, phi);
    const auto r = conc::advance_field(op, in, phi, 0.02);
    const double v1 = conc::fluid_volume(g, phi);
    EXPECT_NEAR(v1 - v0, r.flux.net_in(), 1e-13 * v0);
    EXPECT_EQ(r.flux.out_except(Side::left), r.flux.out[0] + r.flux.out[1] + r.flux.out[2]);  // all but left
    EXPECT_GT(r.flux.in[3], 0);
    EXPECT_EQ(r.flux.in[0] + r.flux.in[1] + r.flux.in[2], 0.0);  // φ_ext = 0 off the inlet
  }
}

TEST(Concentration, FillingVolumeIsInitialPlusQtMinusLost) {
  // Plug flow u = (1, 0) through [0, 4] × [0, 1]: V(t) = 1 + t − fluid_lost to round-off; lost ≈ 0
  // before the front reaches x = 4 (t = 3), afterwards V → 4 and all the inflow is lost.
  const Grid g(40, 5, 4.0, 1.0);
  conc::DgAdvection op(g);
  op.set_velocity(moldfill::test::interpolate_velocity(g, [](double, double) {
    return std::array<double, 2>{1.0, 0.0};
  }));
  const auto in = op.inflow_flux(moldfill::test::filling_inflow());
  auto phi = conc::project_initial_fill(g, 1.0);
  EXPECT_NEAR(conc::fluid_volume(g, phi), 1.0, 1e-15);
  double lost = 0, t = 0;
  for (int n = 0; n < 200; ++n) {
    const auto r = conc::advance_field(op, in, phi, 0.025);
    lost += r.flux.out_except(Side::left);
    t += 0.025;
    EXPECT_NEAR(conc::fluid_volume(g, phi), 1 + t - lost, 1e-12);
    if (t < 2) {  // front ≥ 1 from the outlet: only the unlimited scheme's tail leaves
      EXPECT_LT(lost, 1e-4);
    }
  }
  EXPECT_NEAR(conc::fluid_volume(g, phi), 4.0, 1e-3);
}

/// Largest Δt with |R(λΔt)| ≤ 1 for every eigenvalue λ of the (dense) DG operator, R the RK3
/// stability polynomial 1 + z + z²/2 + z³/6.
double spectral_dt_limit(conc::DgAdvection& op) {
  const int n = op.n_dofs();
  const auto in = op.inflow_flux(conc::uniform_inflow(0.0));
  Eigen::MatrixXd A(n, n);
  std::vector<double> e(n, 0.0), L(n);
  for (int c = 0; c < n; ++c) {
    e[c] = 1;
    op.rhs(e, in, L);
    for (int r = 0; r < n; ++r) A(r, c) = L[r];
    e[c] = 0;
  }
  const Eigen::VectorXcd lambda = A.eigenvalues();
  auto stable = [&](double dt) {
    for (const auto& l : lambda) {
      const std::complex<double> z = l * dt;
      if (std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0) > 1 + 1e-10) return false;
    }
    return true;
  };
  double lo = 0, hi = 10 / op.cfl_rate();
  for (int it = 0; it < 60; ++it) (stable(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

TEST(Concentration, CflFactorIsBelowTheMeasuredStabilityLimit) {
  // C_measured = Δt_max · 3 · max(|u|/hx + |v|/hy). Periodic x-translation is the classic 1D P1
  // case (Cockburn–Shu: CFL 0.409 ⇒ C = 1.23). For the non-periodic cases the spectrum misses the
  // transient growth of the non-normal operator, so they are checked by running (next test).
  struct Flow {
    const char* name;
    bool periodic;
    std::function<std::array<double, 2>(double, double)> u;
  };
  for (const auto& f : {Flow{"x-translation periodic", true,
                             [](double, double) {
                               return std::array<double, 2>{1, 0};
                             }},
                        Flow{"diagonal periodic-x", true,
                             [](double, double) {
                               return std::array<double, 2>{1, 1};
                             }},
                        Flow{"rotation", false, [](double x, double y) {
                               return std::array<double, 2>{-(y - 0.5), x - 0.5};
                             }}}) {
    const Grid g(10, 10, 1.0, 1.0, f.periodic);
    conc::DgAdvection op(g);
    op.set_velocity(moldfill::test::interpolate_velocity(g, f.u));
    const double C = spectral_dt_limit(op) * 3 * op.cfl_rate();
    std::printf("spectral CFL limit C (%s): %.4f\n", f.name, C);
    EXPECT_GT(C, 1.15 * conc::DgAdvection::cfl_factor) << f.name;
    if (std::string(f.name) == "x-translation periodic") {
      EXPECT_NEAR(C, 3 * 0.409, 0.01);
    }
  }
}

/// max|φ| after n_steps plain RK3 steps of factor × stable_dt (no substepping) from a noisy field.
double run_at(double factor, const Grid& g, const Velocity& flow, int n_steps) {
  conc::DgAdvection op(g);
  op.set_velocity(flow);
  const auto in = op.inflow_flux(conc::uniform_inflow(0.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> phi(op.n_dofs());
  for (auto& f : phi) f = d(rng);
  const double dt = factor * op.stable_dt();
  for (int n = 0; n < n_steps; ++n) {
    conc::rk3_step(op, in, phi, dt);
    if (!(max_abs_diff(phi, 0) < 1e6)) return INFINITY;
  }
  return max_abs_diff(phi, 0);
}

TEST(Concentration, MeasuredStabilityLimitOfTheRunningScheme) {
  // Run 1500 steps from random data at factor × stable_dt (C = 1). Measured limits (bisection, 3000
  // steps, 24² grid): periodic x-translation 1.23, translation (1, 0.6) 1.38, (1, 1) 1.43, Poiseuille
  // and uniform inflow/outflow channels 1.33, cellular flow 1.31, rotation 1.94. So 1.15 must be
  // stable everywhere and 1.30 must blow up in the 1D-like case: the test can fail both ways.
  const Grid gp(24, 24, 1.0, 1.0, true), g(24, 24, 1.0, 1.0);
  const auto xflow = moldfill::test::interpolate_velocity(gp, [](double, double) {
    return std::array<double, 2>{1, 0};
  });
  const auto dflow = moldfill::test::interpolate_velocity(gp, [](double, double) {
    return std::array<double, 2>{1, 0.6};
  });
  const auto rflow = moldfill::test::interpolate_velocity(g, [](double x, double y) {
    return std::array<double, 2>{-(y - 0.5), x - 0.5};
  });
  EXPECT_LT(run_at(1.15, gp, xflow, 1500), 10);
  EXPECT_LT(run_at(1.15, gp, dflow, 1500), 10);
  EXPECT_LT(run_at(1.15, g, rflow, 1500), 10);
  EXPECT_GT(run_at(1.30, gp, xflow, 1500), 1e6);
}

TEST(Concentration, SubsteppingKeepsFiveTimesTheLimitStable) {
  const Grid g(32, 8, 4.0, 1.0);
  const auto flow = moldfill::test::interpolate_velocity(g, [](double, double y) {
    return std::array<double, 2>{1.0 + 4 * y * (1 - y), 0.0};
  });
  conc::DgAdvection op(g);
  op.set_velocity(flow);
  const auto in = op.inflow_flux(moldfill::test::filling_inflow());
  const double dt = 5 * op.stable_dt();
  auto phi = conc::project_initial_fill(g, 0.5), phi_raw = phi;
  for (int n = 0; n < 60; ++n) {
    const auto r = conc::advance_field(op, in, phi, dt);
    ASSERT_EQ(r.n_substeps, 5);
    conc::rk3_step(op, in, phi_raw, dt);  // the same step without substepping
  }
  const auto [lo, hi] = conc::phi_range(phi);
  EXPECT_GT(lo, -0.3);
  EXPECT_LT(hi, 1.3);
  EXPECT_GT(max_abs_diff(phi_raw, 0), 1e3);  // the unsplit step does blow up
  EXPECT_EQ(conc::advance_field(op, in, phi, 0.5 * op.stable_dt()).n_substeps, 1);
  EXPECT_EQ(conc::advance_field(op, in, phi, 1.01 * op.stable_dt()).n_substeps, 2);
}

TEST(Concentration, InitialFillIsVolumeExact) {
  for (const double fill : {1.0, 0.37, 0.45, 2.0}) {
    const Grid g(40, 4, 2.0, 0.5);  // hx = 0.05: 0.37 cuts an element at t = 0.4, 0.45 is an edge
    const auto phi = conc::project_initial_fill(g, fill);
    EXPECT_NEAR(conc::fluid_volume(g, phi), std::min(fill, 2.0) * 0.5, 1e-14) << fill;
  }
  const Grid g(400, 40, 10.0, 1.0);  // the paper's mesh: the gate x = 1 is an element edge
  const auto phi = conc::project_initial_fill(g, 1.0);
  const auto [lo, hi] = conc::phi_range(phi);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
  EXPECT_NEAR(conc::fluid_volume(g, phi), 1.0, 1e-13);
  // Cut element at t = 1/2: 1.25 / −0.25, and the projection of the step is orthogonal to Q1.
  const Grid c(2, 1, 2.0, 1.0);
  const auto p = conc::project_initial_fill(c, 0.5);
  EXPECT_NEAR(p[0], 1.25, 1e-15);
  EXPECT_NEAR(p[1], -0.25, 1e-15);
  EXPECT_EQ(p[4], 0.0);
}

TEST(Concentration, FrontXCenter) {
  // A linear ramp crossing 0.5 at x = 1.234 (ny odd: the line cuts elements at η = 0).
  for (const int ny : {5, 6}) {
    const Grid g(20, ny, 4.0, 1.0);
    EXPECT_NEAR(conc::front_x_center(g, nodal(g, [](double x, double) { return 0.5 - (x - 1.234); })), 1.234,
                1e-13);
    EXPECT_NEAR(conc::front_x_center(g, conc::project_initial_fill(g, 1.4)), 1.4,
                1e-13);  // a jump at an edge
    EXPECT_EQ(conc::front_x_center(g, nodal(g, [](double, double) { return 0.2; })), 0.0);
    EXPECT_EQ(conc::front_x_center(g, nodal(g, [](double, double) { return 0.7; })), 4.0);
  }
  // ny even, discontinuous across y = H/2: below 1 − x/4, above 0.6 − x/4; the mean of the
  // traces is 0.8 − x/4, which crosses 0.5 at x = 1.2, not at 2 or 0.4.
  const Grid g(10, 4, 4.0, 1.0);
  auto phi = nodal(g, [](double x, double) { return 1 - x / 4; });
  for (int e = 0; e < g.n_elements(); ++e)
    if (g.element_j(e) >= 2)
      for (int k = 0; k < 4; ++k) phi[4 * e + k] -= 0.4;
  EXPECT_NEAR(conc::front_x_center(g, phi), 1.2, 1e-13);
  // The right-most crossing wins: fluid, air, fluid, air.
  phi = nodal(g, [](double x, double) { return x < 1 || (x > 2 && x < 3.1) ? 1.0 : 0.0; });
  EXPECT_NEAR(conc::front_x_center(g, phi), 2.8 + 0.4 * (0.5 / 1.0), 1e-13);
}

TEST(Concentration, NodalMeanPhiQ2) {
  // A continuous linear field: the mean of equal traces is the field at every Q2 node.
  for (const bool periodic : {false, true}) {
    const Grid g(6, 3, 3.0, 1.0, periodic);
    const auto f = [&](double x, double y) { return periodic ? 2 + 0.5 * y : 1 + x - 2 * y; };
    const auto m = conc::nodal_mean_phi_q2(g, nodal(g, f));
    ASSERT_EQ(m.size(), static_cast<size_t>(g.n_q2_nodes()));
    for (int J = 0; J < g.n_q2_rows(); ++J)
      for (int I = 0; I < g.n_q2_cols(); ++I) {
        const auto x = g.q2_node_position(I, J);
        EXPECT_NEAR(m[g.q2_node(I, J)], f(x[0], x[1]), 1e-14);
      }
  }
  // Element-wise constants c_e = e: a corner shared by four elements gets their mean, a mid-edge
  // node two, a centre one.
  const Grid g(3, 3, 3.0, 3.0);
  std::vector<double> phi(4 * g.n_elements());
  for (int e = 0; e < g.n_elements(); ++e)
    for (int k = 0; k < 4; ++k) phi[4 * e + k] = e;
  const auto m = conc::nodal_mean_phi_q2(g, phi);
  EXPECT_DOUBLE_EQ(m[g.q2_node(2, 2)], (0 + 1 + 3 + 4) / 4.0);
  EXPECT_DOUBLE_EQ(m[g.q2_node(3, 2)], (1 + 4) / 2.0);
  EXPECT_DOUBLE_EQ(m[g.q2_node(3, 3)], 4.0);
  EXPECT_DOUBLE_EQ(m[g.q2_node(0, 0)], 0.0);
}

}  // namespace

// ---- graded rows ---------------------------------------------------------------------------------

namespace {

/// A graded grid: the wall rows a tenth of uniform (aspect ratio up to 10 and ratio > 1).
Grid graded(int nx, int ny, double L, double H, bool periodic = false) {
  return Grid(nx, ny, L, H, periodic, 0.1 * H / ny);
}

}  // namespace

TEST(ConcentrationGraded, LinearFieldIsAdvectedExactly) {
  EXPECT_LT(linear_field_residual(graded(5, 7, 2.0, 1.0)), 1e-11);
}

TEST(ConcentrationGraded, ConstantIsPreservedAndVolumeChangesExactlyByBoundaryFluxes) {
  const Grid g = graded(12, 9, 3.0, 1.0);
  conc::DgAdvection op(g);
  op.set_velocity(moldfill::test::interpolate_velocity(g, [](double x, double y) {
    return std::array<double, 2>{-(y - 0.5), x - 1.1};
  }));
  {
    const auto in = op.inflow_flux(conc::uniform_inflow(1.0));
    std::vector<double> phi(op.n_dofs(), 1.0);
    for (int n = 0; n < 20; ++n) conc::advance_field(op, in, phi, 0.01);
    EXPECT_LT(max_abs_diff(phi, 1.0), 1e-13);
    EXPECT_NEAR(conc::fluid_volume(g, phi), 3.0, 1e-13);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  Velocity flow = moldfill::test::interpolate_velocity(g, [](double x, double y) {
    return std::array<double, 2>{1 + 0.5 * std::sin(3 * y), 0.8 * std::cos(2 * x)};
  });
  for (auto& v : flow) v += 0.3 * d(rng);
  op.set_velocity(flow);
  const auto in = op.inflow_flux(moldfill::test::filling_inflow());
  auto phi = conc::project_initial_fill(g, 1.3);
  EXPECT_NEAR(conc::fluid_volume(g, phi), 1.3, 1e-14);
  for (auto& f : phi) f += 0.1 * d(rng);
  for (int n = 0; n < 30; ++n) {
    const double v0 = conc::fluid_volume(g, phi);
    const auto r = conc::advance_field(op, in, phi, 0.02);
    EXPECT_GE(r.n_substeps, 1);
    EXPECT_NEAR(conc::fluid_volume(g, phi) - v0, r.flux.net_in(), 1e-13 * v0);
  }
}

TEST(ConcentrationGraded, StepBoundsUseTheRowHeights) {
  // v = 1 everywhere: the CFL rate is |v| / (thinnest row), the means' bound |v| / (its row).
  const Grid g = graded(4, 8, 1.0, 1.0);
  conc::DgAdvection op(g);
  op.set_velocity(moldfill::test::interpolate_velocity(g, [](double, double) {
    return std::array<double, 2>{0.0, 1.0};
  }));
  EXPECT_NEAR(op.cfl_rate(), 1 / g.hy_min(), 1e-9 / g.hy_min());
  EXPECT_NEAR(op.bound_rate(), 1 / g.hy_min(), 1e-9 / g.hy_min());
  // and the CFL factor stays below the measured (spectral) limit on graded rows, periodic in x
  for (const auto& u : std::vector<std::function<std::array<double, 2>(double, double)>>{
           [](double, double) {
             return std::array<double, 2>{1, 0.5};
           },
           [](double x, double y) {
             return std::array<double, 2>{-(y - 0.5), x - 0.5};
           }}) {
    const Grid gp = graded(10, 10, 1.0, 1.0, true);
    conc::DgAdvection o(gp);
    o.set_velocity(moldfill::test::interpolate_velocity(gp, u));
    const double C = spectral_dt_limit(o) * 3 * o.cfl_rate();
    std::printf("graded rows: spectral CFL limit C %.4f\n", C);
    EXPECT_GT(C, 1.15 * conc::DgAdvection::cfl_factor);
  }
}
