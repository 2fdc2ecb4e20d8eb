// The energy equation's operators against exact solutions (docs/method.md §7): transient conduction
// in a slab (series), the order of the time splitting, the Graetz problem with axial conduction
// (plug flow: exact series; Poiseuille flow: a far-refined reference), and the energy identity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "../common/dg_util.h"
#include "concentration/concentration.h"
#include "fe/Elements.h"
#include "thermal/energy.h"

namespace moldfill {
namespace {

using mesh::Side;
using thermal::WallPoint;
constexpr double pi = std::numbers::pi;

/// θ(x, y) at a point (upper/right element on edges).
double value_at(const mesh::Grid& g, const std::vector<double>& th, double x, double y) {
  const auto loc = g.locate(x, y);
  const auto N = fe::Q1::values(loc.xi, loc.eta);
  const int e = g.element(loc.i, loc.j);
  double v = 0;
  for (int k = 0; k < 4; ++k) v += N[k] * th[4 * e + k];
  return v;
}

// Slab 0 < y < 1 at θ = 1, the wall y = 0 at θ = 0 from t = 0, y = 1 insulated:
//   θ = Σ_{n odd} 4/(nπ) sin(nπy/2) exp(−(nπ/2)² t/Pe).
double slab_exact(double y, double t, double pe) {
  double s = 0;
  for (int n = 1; n < 400; n += 2)
    s += 4 / (n * pi) * std::sin(n * pi * y / 2) * std::exp(-std::pow(n * pi / 2, 2) * t / pe);
  return s;
}

/// The slab by backward Euler steps of the SIPG operator alone (u = 0): the error at t_end.
double slab_error(int ny, double dt, double t_end, double pe) {
  const mesh::Grid g(2, ny, 2.0 / ny, 1.0);
  thermal::EnergyOperator op(g);
  const thermal::Materials mat(g);
  const thermal::WallCondition wall = [](Side s, double) {
    return s == Side::bottom ? WallPoint{WallPoint::dirichlet, 0.0} : WallPoint{};
  };
  op.assemble(mat, wall, pe, dt);
  std::vector<double> th(op.n_dofs(), 1.0), b(op.n_dofs());
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int s = 0; s < n; ++s) {
    op.mass_times(th, b);
    for (std::size_t k = 0; k < b.size(); ++k) b[k] = b[k] / dt + op.dirichlet_rhs()[k];
    op.solve(b);
    th = b;
  }
  return test::q1disc_rms_error(g, th, [&](double, double y) { return slab_exact(y, t_end, pe); });
}

TEST(ThermalSlab, SipgDiffusionConvergesAtSecondOrderInH) {
  // Δt ∝ h² so that backward Euler's O(Δt) error falls as h² too
  const double pe = 1, t_end = std::getenv("SLAB_T") ? std::atof(std::getenv("SLAB_T")) : 0.1;
  double prev = 0;
  for (const int ny : {8, 16, 32, 64}) {
    const double h = 1.0 / ny, e = slab_error(ny, 0.1 * h * h, t_end, pe);
    if (prev > 0) {
      const double rate = std::log2(prev / e);
      std::printf("slab ny = %d: L2 error %.3e, rate %.3f\n", ny, e, rate);
      EXPECT_GT(rate, 1.85) << "ny = " << ny;
      EXPECT_LT(rate, 2.3) << "ny = " << ny;
    } else {
      std::printf("slab ny = %d: L2 error %.3e\n", ny, e);
    }
    prev = e;
  }
  EXPECT_LT(prev, 2e-4);
}

TEST(ThermalSlab, BackwardEulerIsFirstOrderInDt) {
  // a fine mesh (its spatial error 1e-5) and Δt from 0.02 to 0.0025: the error falls like Δt
  const double pe = 1, t_end = 0.1;
  double prev = 0;
  for (const double dt : {0.02, 0.01, 0.005, 0.0025}) {
    const double e = slab_error(128, dt, t_end, pe);
    if (prev > 0) {
      const double rate = std::log2(prev / e);
      std::printf("slab dt = %g: L2 error %.3e, rate %.3f\n", dt, e, rate);
      EXPECT_GT(rate, 0.85) << "dt = " << dt;
      EXPECT_LT(rate, 1.15) << "dt = " << dt;
    }
    prev = e;
  }
}

// Advection + diffusion, periodic in x: θ = ½ + ¼ sin(2πx) under u = (1, 0) and diffusion 1/Pe,
// exact θ = ½ + ¼ exp(−4π² t/Pe) sin(2π(x − t)) (inside the limiter's [0, 1]). The split step (TVD-RK3
// transport, then backward Euler diffusion): its error in Δt on a fixed mesh, by differences of successive
// halvings.
std::vector<double> advect_diffuse(int nx, double dt, double t_end, double pe) {
  const mesh::Grid g(nx, 2, 1.0, 2.0 / nx, true);
  concentration::DgAdvection adv(g, concentration::DgAdvection::Form::mean_conservative);
  adv.set_velocity(test::interpolate_velocity(g, [](double, double) { return std::array<double, 2>{1, 0}; }));
  const auto inflow = adv.inflow_flux(concentration::uniform_inflow(0));
  thermal::EnergyOperator op(g);
  const thermal::Materials mat(g);
  thermal::ThermalSpec spec;
  spec.peclet = pe;
  const thermal::WallCondition wall = [](Side, double) { return WallPoint{}; };
  // the L2 projection of the initial field (tensor: 1D projection of sin in x, exact in y)
  std::vector<double> th(4 * g.n_elements());
  const double h = g.hx(), k = 2 * pi;
  for (int e = 0; e < g.n_elements(); ++e) {
    const double x0 = g.element_i(e) * h;
    // ∫ sin(kx) ℓ0, ∫ sin(kx) ℓ1 on [x0, x0 + h] then M⁻¹ (1D: (2/h)[[2,−1],[−1,2]])
    auto F = [&](double x) { return -std::cos(k * x) / k; };
    auto G = [&](double x) { return (std::sin(k * x) / (k * k) - x * std::cos(k * x) / k); };  // ∫ x sin
    const double I0 = F(x0 + h) - F(x0), I1 = G(x0 + h) - G(x0);
    const double b1 = (I1 - x0 * I0) / h, b0 = I0 - b1;
    const double a0 = (2 / h) * (2 * b0 - b1), a1 = (2 / h) * (-b0 + 2 * b1);
    for (int j = 0; j < 2; ++j) th[4 * e + 2 * j] = 0.5 + 0.25 * a0, th[4 * e + 2 * j + 1] = 0.5 + 0.25 * a1;
  }
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int s = 0; s < n; ++s) thermal::advance_energy(adv, inflow, op, mat, mat, wall, spec, {}, th, dt);
  return th;
}

TEST(ThermalSplitting, TransportThenImplicitDiffusionIsFirstOrderInDt) {
  const double pe = 10, t_end = 0.4;
  const int nx = 64;
  const mesh::Grid g(nx, 2, 1.0, 2.0 / nx, true);
  std::vector<std::vector<double>> runs;
  for (const double dt : {0.04, 0.02, 0.01, 0.005}) runs.push_back(advect_diffuse(nx, dt, t_end, pe));
  std::vector<double> d;
  for (std::size_t r = 0; r + 1 < runs.size(); ++r)
    d.push_back(test::q1disc_rms_error(g, runs[r],
                                       [&](double x, double y) { return value_at(g, runs[r + 1], x, y); }));
  for (std::size_t r = 0; r + 1 < d.size(); ++r) {
    const double rate = std::log2(d[r] / d[r + 1]);
    std::printf("split step: ||θ_dt − θ_dt/2|| %.3e -> %.3e, order %.3f\n", d[r], d[r + 1], rate);
    EXPECT_GT(rate, 0.85);
    EXPECT_LT(rate, 1.2);
  }
  // and against the exact solution at the finest Δt (spatial + temporal error)
  const double e = test::q1disc_rms_error(g, runs.back(), [&](double x, double) {
    return 0.5 + 0.25 * std::exp(-4 * pi * pi * t_end / pe) * std::sin(2 * pi * (x - t_end));
  });
  std::printf("split step at dt = 0.005 against the exact solution: L2 error %.3e\n", e);
  EXPECT_LT(e, 5e-3);
}

TEST(ThermalTransport, ConstantThetaStaysConstantInADivergenceFreeFlow) {
  // a cellular flow, Q2-interpolated (∫_K ∇·u_h = 0 per element, not pointwise), insulated walls
  const mesh::Grid g(16, 16, 1.0, 1.0);
  concentration::DgAdvection adv(g, concentration::DgAdvection::Form::mean_conservative);
  adv.set_velocity(test::interpolate_velocity(g, [](double x, double y) {
    return std::array<double, 2>{std::sin(pi * x) * std::cos(pi * y), -std::cos(pi * x) * std::sin(pi * y)};
  }));
  const auto inflow = adv.inflow_flux(concentration::uniform_inflow(0.7));
  thermal::EnergyOperator op(g);
  const thermal::Materials mat(g);
  thermal::ThermalSpec spec;
  spec.peclet = 100;
  const thermal::WallCondition wall = [](Side, double) { return WallPoint{}; };
  std::vector<double> th(op.n_dofs(), 0.7);
  for (int s = 0; s < 20; ++s) thermal::advance_energy(adv, inflow, op, mat, mat, wall, spec, {}, th, 0.01);
  double worst = 0;
  for (const double v : th) worst = std::max(worst, std::abs(v - 0.7));
  EXPECT_LT(worst, 1e-12);
}

// ---- the Graetz problem with axial conduction ----------------------------------------------------
// A channel 0 < y < 1, 0 < x < L: fluid enters at θ = 1 (x = 0), the walls are at θ = 0, the outlet has
// no diffusive flux; steady:  Pe u θ_x = θ_xx + θ_yy. The analytic velocity drives the operator.

struct Graetz {
  mesh::Grid g;
  std::vector<double> theta;
};
Graetz graetz(int ny, double L, double pe, const std::function<double(double)>& u) {
  mesh::Grid g(static_cast<int>(std::lround(L * ny)), ny, L, 1.0);
  concentration::DgAdvection adv(g, concentration::DgAdvection::Form::mean_conservative);
  adv.set_velocity(test::interpolate_velocity(g, [&](double, double y) {
    return std::array<double, 2>{u(y), 0};
  }));
  std::array<double, 4> ext{};
  ext[static_cast<int>(Side::left)] = 1;
  const auto inflow = adv.inflow_flux(concentration::side_inflow(ext));
  thermal::EnergyOperator op(g);
  const thermal::Materials mat(g);
  thermal::ThermalSpec spec;
  spec.peclet = pe;
  const thermal::WallCondition wall = [](Side s, double) {
    if (s == Side::left) return WallPoint{WallPoint::dirichlet, 1.0};
    if (s == Side::right) return WallPoint{};
    return WallPoint{WallPoint::dirichlet, 0.0};
  };
  std::vector<double> th(op.n_dofs(), 0.0);
  const auto budget = thermal::solve_steady_energy(adv, inflow, op, mat, wall, spec, {}, th);
  // the steady budget closes: what enters by the inlet leaves by the walls and the outlet
  EXPECT_LT(std::abs(budget.advected + budget.diffused), 1e-10) << budget.advected << " " << budget.diffused;
  return {g, th};
}

/// θ on the centre line and the bulk (cup-mixing) θ ∫uθ dy / ∫u dy on the line x.
std::array<double, 2> centre_and_bulk(const Graetz& G, double x, const std::function<double(double)>& u) {
  std::vector<double> s, w;
  fe::gauss_legendre(5, s, w);
  double num = 0, den = 0;
  for (int j = 0; j < G.g.ny(); ++j) {
    const double h = G.g.hy(j), y0 = j * h;
    for (std::size_t q = 0; q < s.size(); ++q) {
      const double y = y0 + 0.5 * h * (1 + s[q]), wq = 0.5 * h * w[q];
      num += wq * u(y) * value_at(G.g, G.theta, x, y);
      den += wq * u(y);
    }
  }
  return {value_at(G.g, G.theta, x, 0.5), num / den};
}

// Plug flow u = 1: θ = Σ_{n odd} 4/(nπ) sin(nπy) X_n(x), X_n = (ρ e^{r x} + e^{s x})/(1 + ρ), r > 0 > s
// the roots of μ² − Pe μ − (nπ)² = 0, ρ = (−s/r) e^{(s − r) L} (X_n(0) = 1, X_n'(L) = 0).
std::array<double, 2> plug_exact(double x, double L, double pe) {
  double centre = 0, bulk = 0;
  for (int n = 1; n < 2001; n += 2) {
    const double k = n * pi, d = std::sqrt(pe * pe + 4 * k * k), r = 0.5 * (pe + d), s = 0.5 * (pe - d);
    const double rho_e = (-s / r) * std::exp(s * L + r * (x - L)), rho = (-s / r) * std::exp((s - r) * L);
    const double X = (rho_e + std::exp(s * x)) / (1 + rho);
    centre += 4 / k * std::sin(k / 2) * X;
    bulk += 4 / k * (2 / k) * X;  // ∫₀¹ sin(nπy) dy = 2/(nπ) for odd n
  }
  return {centre, bulk};
}

TEST(ThermalGraetz, PlugFlowWithAxialConductionMatchesTheSeries) {
  const double pe = 10, L = 2;
  const auto u = [](double) { return 1.0; };
  std::vector<double> worst;
  for (const int ny : {8, 16, 32}) {
    const auto G = graetz(ny, L, pe, u);
    double e = 0;
    for (const double x : {0.25, 0.5, 1.0, 1.5}) {
      const auto h = centre_and_bulk(G, x, u), ex = plug_exact(x, L, pe);
      e = std::max({e, std::abs(h[0] - ex[0]), std::abs(h[1] - ex[1])});
      if (ny == 32)
        std::printf("plug x = %.2f: centre %.6f (series %.6f), bulk %.6f (series %.6f)\n", x, h[0], ex[0],
                    h[1], ex[1]);
    }
    worst.push_back(e);
    std::printf("plug ny = %d: worst error %.3e\n", ny, e);
  }
  EXPECT_LT(worst.back(), 2e-3);
  EXPECT_GT(std::log2(worst[1] / worst[2]), 1.5);
}

TEST(ThermalGraetz, PoiseuilleFlowConvergesToAFarRefinedReference) {
  // u = 6 y (1 − y) (mean 1); the reference is the same operator on a mesh 8 times finer
  const double pe = 10, L = 2;
  const auto u = [](double y) { return 6 * y * (1 - y); };
  const auto ref = graetz(64, L, pe, u);
  const double xs[] = {0.25, 0.5, 1.0, 1.5};
  std::vector<double> worst;
  for (const int ny : {8, 16}) {
    const auto G = graetz(ny, L, pe, u);
    double e = 0;
    for (const double x : xs) {
      const auto h = centre_and_bulk(G, x, u), r = centre_and_bulk(ref, x, u);
      e = std::max({e, std::abs(h[0] - r[0]), std::abs(h[1] - r[1])});
      if (ny == 16)
        std::printf("Poiseuille x = %.2f: centre %.6f (ref %.6f), bulk %.6f (ref %.6f)\n", x, h[0], r[0],
                    h[1], r[1]);
    }
    worst.push_back(e);
    std::printf("Poiseuille ny = %d: worst difference to ny = 64: %.3e\n", ny, e);
  }
  EXPECT_LT(worst.back(), 3e-3);
  EXPECT_GT(std::log2(worst[0] / worst[1]), 1.5);
  // the reference itself: the bulk temperature falls along the channel, below the plug flow's
  const auto r1 = centre_and_bulk(ref, 1.0, u);
  EXPECT_LT(r1[1], centre_and_bulk(ref, 0.5, u)[1]);
}

}  // namespace
}  // namespace moldfill
