// Verification of the Q2/P1disc Stokes solver: manufactured solution rates over h, h/2, h/4,
// exact Couette and Poiseuille flows, a shear-thinning channel against its 1D quadrature solution,
// and agreement of the two direct-solver backends.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

#include "stokes/Picard.h"
#include "stokes/StokesSystem.h"

using namespace moldfill;

namespace {

struct Exact {
  std::function<double(double, double)> eta;
  // velocity and its gradient
  static std::array<double, 2> u(double x, double y) {
    return {std::sin(M_PI * x) * std::cos(M_PI * y), -std::cos(M_PI * x) * std::sin(M_PI * y)};
  }
  static std::array<double, 4> grad(double x, double y) {  // ux_x, ux_y, uy_x, uy_y
    const double s = M_PI;
    return {s * std::cos(s * x) * std::cos(s * y), -s * std::sin(s * x) * std::sin(s * y),
            s * std::sin(s * x) * std::sin(s * y), -s * std::cos(s * x) * std::cos(s * y)};
  }
  static double p(double x, double y) { return std::cos(M_PI * x) * std::cos(M_PI * y); }
  // viscous stress 2 η D(u) components (xx, xy, yy)
  std::array<double, 3> tau(double x, double y) const {
    const auto g = grad(x, y);
    const double e = eta(x, y);
    return {2 * e * g[0], e * (g[1] + g[2]), 2 * e * g[3]};
  }
  // f = −∇·τ + ∇p, derivatives of τ by 4th-order central differences (error ~1e-11)
  std::array<double, 2> f(double x, double y) const {
    const double h = 1e-3;
    auto dx = [&](int c) {
      return (-tau(x + 2 * h, y)[c] + 8 * tau(x + h, y)[c] - 8 * tau(x - h, y)[c] + tau(x - 2 * h, y)[c]) /
             (12 * h);
    };
    auto dy = [&](int c) {
      return (-tau(x, y + 2 * h)[c] + 8 * tau(x, y + h)[c] - 8 * tau(x, y - h)[c] + tau(x, y - 2 * h)[c]) /
             (12 * h);
    };
    const double px = -M_PI * std::sin(M_PI * x) * std::cos(M_PI * y);
    const double py = -M_PI * std::cos(M_PI * x) * std::sin(M_PI * y);
    return {-(dx(0) + dy(1)) + px, -(dx(1) + dy(2)) + py};
  }
};

struct StokesErrors {
  double u_l2, u_h1, p_l2;
};

}  // namespace

namespace {

/// On n × n elements of the unit square; wall_fraction > 0 grades the rows with a wall row of
/// wall_fraction / n (the same mapping at every n: the ratio tends to 1 like 1/n).
StokesErrors manufactured_errors(int n, bool variable_eta, double wall_fraction = 0) {
  const mesh::Grid grid(n, n, 1.0, 1.0, false,
                        wall_fraction > 0 ? std::optional<double>(wall_fraction / n) : std::nullopt);
  Exact ex;
  ex.eta = variable_eta ? std::function<double(double, double)>(
                              [](double x, double y) { return 1 + 0.5 * std::sin(2 * x + y); })
                        : [](double, double) { return 1.0; };
  // constraints: exact velocity on every boundary node
  stokes::VelocityConstraints bc;
  bc.fixed.assign(2 * grid.n_q2_nodes(), 0);
  bc.value.assign(2 * grid.n_q2_nodes(), 0);
  for (int J = 0; J <= 2 * n; ++J)
    for (int I = 0; I <= 2 * n; ++I) {
      if (I != 0 && J != 0 && I != 2 * n && J != 2 * n) continue;
      const auto xy = grid.q2_node_position(I, J);
      const auto u = Exact::u(xy[0], xy[1]);
      const int node = grid.q2_node(I, J);
      bc.fixed[2 * node] = bc.fixed[2 * node + 1] = 1;
      bc.value[2 * node] = u[0];
      bc.value[2 * node + 1] = u[1];
    }
  bc.pressure_nullspace = true;
  const auto quad = fe::gauss_square(stokes::n_quad_1d);
  std::vector<double> eta_q(stokes::n_quad * grid.n_elements());
  for (int e = 0; e < grid.n_elements(); ++e)
    for (int q = 0; q < stokes::n_quad; ++q) {
      const auto xy = grid.to_physical(grid.element_i(e), grid.element_j(e), quad.xi[q], quad.eta[q]);
      eta_q[stokes::n_quad * e + q] = ex.eta(xy[0], xy[1]);
    }
  stokes::StokesSystem sys(grid, linalg::Backend::mumps);
  stokes::FlowProblem problem{.bc = bc};
  problem.body_force.field = [&](double x, double y) { return ex.f(x, y); };
  const auto sol = sys.solve(eta_q, problem);
  // errors with 5 × 5 Gauss
  const auto q5 = fe::gauss_square(5);
  double eu = 0, eg = 0, ep = 0;
  for (int e = 0; e < grid.n_elements(); ++e)
    for (int q = 0; q < q5.size(); ++q) {
      const int i = grid.element_i(e), j = grid.element_j(e);
      const double detJ = 0.25 * grid.hx() * grid.hy(j);
      const auto v = stokes::evaluate(grid, sol, i, j, q5.xi[q], q5.eta[q]);
      const auto xy = grid.to_physical(i, j, q5.xi[q], q5.eta[q]);
      const auto u = Exact::u(xy[0], xy[1]);
      const auto g = Exact::grad(xy[0], xy[1]);
      const double w = q5.w[q] * detJ;
      eu += w * (std::pow(v.u - u[0], 2) + std::pow(v.v - u[1], 2));
      eg += w * (std::pow(v.dudx - g[0], 2) + std::pow(v.dudy - g[1], 2) + std::pow(v.dvdx - g[2], 2) +
                 std::pow(v.dvdy - g[3], 2));
      ep += w * std::pow(v.p - Exact::p(xy[0], xy[1]), 2);
    }
  return {std::sqrt(eu), std::sqrt(eg), std::sqrt(ep)};
}

void check_rates(bool variable_eta, double wall_fraction = 0) {
  const StokesErrors e1 = manufactured_errors(8, variable_eta, wall_fraction),
                     e2 = manufactured_errors(16, variable_eta, wall_fraction),
                     e3 = manufactured_errors(32, variable_eta, wall_fraction);
  const double r_u1 = std::log2(e1.u_l2 / e2.u_l2), r_u2 = std::log2(e2.u_l2 / e3.u_l2);
  const double r_g1 = std::log2(e1.u_h1 / e2.u_h1), r_g2 = std::log2(e2.u_h1 / e3.u_h1);
  const double r_p1 = std::log2(e1.p_l2 / e2.p_l2), r_p2 = std::log2(e2.p_l2 / e3.p_l2);
  std::printf("velocity L2 %.3e %.3e %.3e rates %.3f %.3f\n", e1.u_l2, e2.u_l2, e3.u_l2, r_u1, r_u2);
  std::printf("velocity H1 %.3e %.3e %.3e rates %.3f %.3f\n", e1.u_h1, e2.u_h1, e3.u_h1, r_g1, r_g2);
  std::printf("pressure L2 %.3e %.3e %.3e rates %.3f %.3f\n", e1.p_l2, e2.p_l2, e3.p_l2, r_p1, r_p2);
  EXPECT_NEAR(r_u2, 3.0, 0.2);
  EXPECT_NEAR(r_g2, 2.0, 0.2);
  EXPECT_NEAR(r_p2, 2.0, 0.2);
}

}  // namespace

TEST(StokesVerification, ManufacturedRatesConstantViscosity) { check_rates(false); }
TEST(StokesVerification, ManufacturedRatesVariableViscosity) { check_rates(true); }
// Graded rows (wall row h/4, growth toward the centre): the same rates, velocity L2 3, H1 2, pressure 2.
TEST(StokesVerification, ManufacturedRatesGradedRows) { check_rates(false, 0.25); }
TEST(StokesVerification, ManufacturedRatesGradedRowsVariableViscosity) { check_rates(true, 0.25); }

namespace {

stokes::Boundaries channel_walls(std::array<double, 2> top_velocity) {
  stokes::Boundaries b;
  b.bottom.segments = {{-1e300, 1e300, stokes::BcType::no_slip, {0, 0}}};
  b.top.segments = {
      {-1e300, 1e300,
       top_velocity == std::array<double, 2>{0, 0} ? stokes::BcType::no_slip : stokes::BcType::velocity,
       top_velocity}};
  return b;
}

double max_node_error(const mesh::Grid& g, const stokes::FlowSolution& s,
                      const std::function<double(double)>& exact_u) {
  double err = 0;
  for (int J = 0; J < g.n_q2_rows(); ++J)
    for (int I = 0; I < g.n_q2_cols(); ++I) {
      const int n = g.q2_node(I, J);
      const double y = g.q2_node_position(I, J)[1];
      err = std::max({err, std::abs(s.velocity[2 * n] - exact_u(y)), std::abs(s.velocity[2 * n + 1])});
    }
  return err;
}

stokes::FlowSolution solve_channel(const mesh::Grid& g, const rheology::FluidModel& fluid, double f,
                                   std::array<double, 2> top,
                                   linalg::Backend backend = linalg::Backend::mumps, double tol = 1e-12) {
  const auto bc = stokes::make_constraints(g, channel_walls(top), stokes::DryWalls::traction_free, {});
  stokes::StokesSystem sys(g, backend);
  const stokes::FlowProblem problem{.fluid = fluid, .bc = bc, .body_force = {{f, 0}, {}}};
  return stokes::solve_flow(sys, problem, {}, {tol, 200}).flow;
}

}  // namespace

TEST(StokesVerification, CouetteExactToRoundOff) {
  const mesh::Grid g(6, 5, 3.0, 1.0, true);
  const auto s = solve_channel(g, rheology::Newtonian{2.0}, 0.0, {1.5, 0});
  EXPECT_LT(max_node_error(g, s, [](double y) { return 1.5 * y; }), 1e-12);
}

// Quadratic profiles lie in Q2 on any rows: exact on graded rows too.
TEST(StokesVerification, CouetteAndPoiseuilleExactOnGradedRows) {
  for (const int ny : {7, 8}) {
    const mesh::Grid g(6, ny, 3.0, 1.0, true, 0.02);
    ASSERT_TRUE(g.graded());
    const auto c = solve_channel(g, rheology::Newtonian{2.0}, 0.0, {1.5, 0});
    EXPECT_LT(max_node_error(g, c, [](double y) { return 1.5 * y; }), 1e-12) << "Couette, ny " << ny;
    const double eta = 0.7, f = 3.0, H = 2.0;
    const mesh::Grid gp(8, ny, 4.0, H, true, 0.05);
    const auto p = solve_channel(gp, rheology::Newtonian{eta}, f, {0, 0});
    EXPECT_LT(max_node_error(gp, p, [&](double y) { return f / (2 * eta) * y * (H - y); }), 1e-12)
        << "Poiseuille, ny " << ny;
    for (double v : p.pressure) EXPECT_NEAR(v, 0.0, 1e-10);
  }
}

TEST(StokesVerification, PoiseuilleExactToRoundOff) {
  const double eta = 0.7, f = 3.0, H = 2.0;
  const mesh::Grid g(8, 6, 4.0, H, true);
  const auto s = solve_channel(g, rheology::Newtonian{eta}, f, {0, 0});
  EXPECT_LT(max_node_error(g, s, [&](double y) { return f / (2 * eta) * y * (H - y); }), 1e-12);
  // pressure uniform (mean zero) to round-off
  for (double p : s.pressure) EXPECT_NEAR(p, 0.0, 1e-10);
}

// Shear-thinning channel driven by f: shear stress τ(y) = f (H/2 − y), η(γ̇) γ̇ = |τ| solved per y,
// u(y) = ∫_0^y γ̇ sign(τ) ds by Gauss quadrature.
TEST(StokesVerification, CarreauYasudaChannelMatches1DQuadrature) {
  const rheology::CarreauYasuda cy{1.0, 0.2, 1.6, 0.2, 1.25};
  const double H = 1.0, f = 4.0;
  auto gamma_of_tau = [&](double tau) {
    double g = tau;  // Newton on η(γ)γ − τ, monotone increasing in γ
    for (int it = 0; it < 200; ++it) {
      const double r = cy(g) * g - tau, d = cy(g) + cy.derivative(g) * g;
      const double step = r / d;
      g = std::max(0.5 * g, g - step);
      if (std::abs(step) < 1e-15 * (1 + g)) break;
    }
    return g;
  };
  auto u_exact = [&](double y) {
    std::vector<double> p, w;
    fe::gauss_legendre(12, p, w);
    double u = 0;
    const int n_sub = 64;
    for (int s = 0; s < n_sub; ++s) {
      const double a = y * s / n_sub, b = y * (s + 1) / n_sub;
      for (int k = 0; k < 12; ++k) {
        const double yy = 0.5 * (a + b) + 0.5 * (b - a) * p[k];
        const double tau = f * (0.5 * H - yy);
        u += 0.5 * (b - a) * w[k] * std::copysign(gamma_of_tau(std::abs(tau)), tau);
      }
    }
    return u;
  };
  const mesh::Grid g(4, 32, 1.0, H, true);
  const auto s = solve_channel(g, cy, f, {0, 0}, linalg::Backend::mumps, 1e-10);
  const double uc = u_exact(0.5 * H);
  double worst = 0;
  for (int J = 0; J < g.n_q2_rows(); ++J) {
    const double y = g.q2_node_position(0, J)[1];
    worst = std::max(worst, std::abs(s.velocity[2 * g.q2_node(0, J)] - u_exact(y)));
  }
  std::printf("Carreau-Yasuda channel: centre u = %.6f (1D %.6f), max error %.2e of centre speed\n",
              s.velocity[2 * g.q2_node(0, g.ny())], uc, worst / uc);
  EXPECT_LT(worst / uc, 5e-3);
}

TEST(StokesVerification, BackendsAgree) {
  // Uniform viscosity: a well-conditioned system, both backends to 1e-10 relative.
  const mesh::Grid g(12, 6, 2.0, 1.0, true);
  const auto a = solve_channel(g, rheology::Newtonian{1.0}, 1.0, {0.3, 0}, linalg::Backend::mumps);
  const auto b = solve_channel(g, rheology::Newtonian{1.0}, 1.0, {0.3, 0}, linalg::Backend::umfpack);
  double d = 0, n = 0;
  for (std::size_t k = 0; k < a.velocity.size(); ++k) {
    d = std::max(d, std::abs(a.velocity[k] - b.velocity[k]));
    n = std::max(n, std::abs(a.velocity[k]));
  }
  EXPECT_LT(d / n, 1e-10);

  // The 1000:1 jump of a filling: fluid for x < 1.3, air beyond, traction-free outlet.
  const mesh::Grid g2(20, 5, 4.0, 1.0);
  stokes::Boundaries bnd;
  bnd.left.segments = {{-1e300, 1e300, stokes::BcType::velocity, {1, 0}}};
  bnd.right.segments = {{-1e300, 1e300, stokes::BcType::traction_free, {0, 0}}};
  bnd.bottom.segments = {{-1e300, 1.0, stokes::BcType::velocity, {1, 0}},
                         {1.0, 1e300, stokes::BcType::no_slip, {0, 0}}};
  bnd.top = bnd.bottom;
  const auto bc = stokes::make_constraints(g2, bnd, stokes::DryWalls::traction_free, {});
  ASSERT_FALSE(bc.pressure_nullspace);
  std::vector<double> phi(4 * g2.n_elements());
  for (int e = 0; e < g2.n_elements(); ++e) {
    const double xc = g2.element_center(e)[0];
    for (int k = 0; k < 4; ++k) phi[4 * e + k] = xc < 1.3 ? 1.0 : 0.0;
  }
  stokes::FlowSolution sol[2];
  int k = 0;
  for (auto backend : {linalg::Backend::mumps, linalg::Backend::umfpack}) {
    stokes::StokesSystem sys(g2, backend);
    sol[k++] =
        stokes::solve_flow(sys, {.fluid = rheology::Newtonian{1.0}, .phi = phi, .bc = bc}, {}, {}).flow;
  }
  d = n = 0;
  for (std::size_t i = 0; i < sol[0].velocity.size(); ++i) {
    d = std::max(d, std::abs(sol[0].velocity[i] - sol[1].velocity[i]));
    n = std::max(n, std::abs(sol[0].velocity[i]));
  }
  std::printf("backends, 1000:1 jump: max velocity difference %.2e relative\n", d / n);
  EXPECT_LT(d / n, 1e-8);
}
