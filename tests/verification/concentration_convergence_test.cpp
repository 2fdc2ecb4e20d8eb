// Convergence of the DG Q1 advection (L2 error ~ h², DESIGN Tests) and of TVD-RK3 (~ Δt³).
//
// Test problem: solid-body rotation u = (−y, x) on [−1, 1]² (linear, so the Q2 velocity is exact)
// of the C³ bump φ₀ = cos⁴(π r / (2 r₀)), r = |x − (0.4, 0)| < r₀ = 0.5, over a quarter turn.
// Its support stays inside the unit disk, so the inflow value φ_ext = 0 is exact.
// The bump lies in [0, 1] and touches 0 on a whole ring: the bound-preserving limiter
// (docs/limiter.md) acts there at every stage, and must keep the rate (≥ 1.9).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include "concentration/concentration.h"
#include "fe/Elements.h"

namespace {

using moldfill::mesh::Grid;
namespace conc = moldfill::concentration;

constexpr double r0 = 0.5, T = M_PI / 2;

double bump(double x, double y) {
  const double r = std::hypot(x - 0.4, y);
  return r < r0 ? std::pow(std::cos(M_PI * r / (2 * r0)), 4) : 0.0;
}
/// Exact solution at time t: φ₀ rotated back by the angle t.
double exact(double x, double y, double t) {
  return bump(std::cos(t) * x + std::sin(t) * y, -std::sin(t) * x + std::cos(t) * y);
}

/// Grid on [−1, 1]² is [0, 2]² shifted: physical x = grid x − 1.
struct Problem {
  Grid g;
  conc::DgAdvection op;
  conc::InflowFlux inflow;
  std::optional<conc::Bounds> bounds;
  /// wall_fraction > 0: graded rows, the wall row wall_fraction × the uniform one (the same mapping
  /// at every n).
  explicit Problem(int n, conc::DgAdvection::Form form = conc::DgAdvection::Form::conservative,
                   std::optional<conc::Bounds> b = std::nullopt, double wall_fraction = 0)
      : g(n, n, 2.0, 2.0, false,
          wall_fraction > 0 ? std::optional<double>(wall_fraction * 2.0 / n) : std::nullopt),
        op(g, form),
        bounds(b) {
    std::vector<double> s(2 * g.n_q2_nodes(), 0.0);
    for (int J = 0; J < g.n_q2_rows(); ++J)
      for (int I = 0; I < g.n_q2_cols(); ++I) {
        const auto x = g.q2_node_position(I, J);
        s[2 * g.q2_node(I, J)] = -(x[1] - 1);
        s[2 * g.q2_node(I, J) + 1] = x[0] - 1;
      }
    op.set_velocity(s);
    inflow = op.inflow_flux(conc::uniform_inflow(0.0));
  }
  /// L2 projection of φ(·, t), 4×4 Gauss per element.
  std::vector<double> project(double t) const {
    const auto q = moldfill::fe::gauss_square(4);
    std::vector<double> phi(4 * g.n_elements());
    for (int e = 0; e < g.n_elements(); ++e) {
      double r[4] = {};
      for (int p = 0; p < q.size(); ++p) {
        const auto x = g.to_physical(g.element_i(e), g.element_j(e), q.xi[p], q.eta[p]);
        const auto N = moldfill::fe::Q1::values(q.xi[p], q.eta[p]);
        for (int k = 0; k < 4; ++k) r[k] += q.w[p] * N[k] * exact(x[0] - 1, x[1] - 1, t);
      }
      // r holds reference-square integrals, whose mass matrix inverts to B⊗B, B = [[2,−1],[−1,2]].
      constexpr double B[2][2] = {{2, -1}, {-1, 2}};
      for (int k = 0; k < 4; ++k) {
        phi[4 * e + k] = 0;
        for (int l = 0; l < 4; ++l) phi[4 * e + k] += B[k % 2][l % 2] * B[k / 2][l / 2] * r[l];
      }
    }
    return phi;
  }
  /// ‖φ_h − φ(·, t)‖_L2, or ‖φ_h − ψ_h‖ when ref is given, 4×4 Gauss per element.
  double l2(const std::vector<double>& phi, double t, const std::vector<double>* ref = nullptr) const {
    const auto q = moldfill::fe::gauss_square(4);
    double sum = 0;
    for (int e = 0; e < g.n_elements(); ++e)
      for (int p = 0; p < q.size(); ++p) {
        const auto x = g.to_physical(g.element_i(e), g.element_j(e), q.xi[p], q.eta[p]);
        const auto N = moldfill::fe::Q1::values(q.xi[p], q.eta[p]);
        double f = 0, fr = 0;
        for (int k = 0; k < 4; ++k) {
          f += N[k] * phi[4 * e + k];
          if (ref) fr += N[k] * (*ref)[4 * e + k];
        }
        const double d = f - (ref ? fr : exact(x[0] - 1, x[1] - 1, t));
        sum += q.w[p] * 0.25 * g.hx() * g.hy(g.element_j(e)) * d * d;
      }
    return std::sqrt(sum);
  }
  /// Integrate to T with n_steps equal steps (each within the CFL limit: one substep).
  /// net_in: the boundary fluxes' time integral, net inflow (the volume identity's right-hand side).
  std::vector<double> run(int n_steps, double* net_in = nullptr) {
    auto phi = project(0);
    for (int n = 0; n < n_steps; ++n) {
      const auto r = conc::advance_field(op, inflow, phi, T / n_steps, bounds);
      EXPECT_EQ(r.n_substeps, 1);
      if (net_in) *net_in += r.flux.net_in();
    }
    return phi;
  }
};

TEST(ConcentrationConvergence, SpatialL2RateIsTwo) {
  std::vector<double> err;
  for (const int n : {20, 40, 80}) {
    Problem pb(n);
    // Δt = 1/4 of the CFL limit: the RK3 error (∝ Δt³) is far below the spatial one (∝ h²).
    const int n_steps = static_cast<int>(std::ceil(4 * T / pb.op.stable_dt()));
    err.push_back(pb.l2(pb.run(n_steps), T));
  }
  const double r1 = std::log2(err[0] / err[1]), r2 = std::log2(err[1] / err[2]);
  std::printf("DG Q1 rotation L2 errors %.3e %.3e %.3e, rates %.3f %.3f\n", err[0], err[1], err[2], r1, r2);
  EXPECT_NEAR(r2, 2.0, 0.2);
  EXPECT_NEAR(r1, 2.0, 0.3);
}

/// L2 errors at n = 20, 40, 80 (Δt = 1/4 of the step bound) and the range of φ at the end.
std::vector<double> spatial_errors(conc::DgAdvection::Form form, std::optional<conc::Bounds> b, double* lo,
                                   double* hi, double wall_fraction = 0, double* volume_drift = nullptr) {
  std::vector<double> err;
  *lo = 1, *hi = 0;
  for (const int n : {20, 40, 80}) {
    Problem pb(n, form, b, wall_fraction);
    const double dt_max = b ? std::min(pb.op.stable_dt(), pb.op.bound_dt()) : pb.op.stable_dt();
    const int n_steps = static_cast<int>(std::ceil(4 * T / dt_max));
    const auto phi0 = pb.project(0);
    double net_in = 0;
    const auto phi = pb.run(n_steps, &net_in);
    err.push_back(pb.l2(phi, T));
    // ∫φ changes by the boundary fluxes only (the numerical tails that reach the boundary), to round-off
    if (volume_drift)
      *volume_drift = std::max(
          *volume_drift, std::abs(conc::fluid_volume(pb.g, phi) - conc::fluid_volume(pb.g, phi0) - net_in));
    const auto [l, h] = conc::phi_range(phi);
    *lo = std::min(*lo, l), *hi = std::max(*hi, h);
  }
  return err;
}

TEST(ConcentrationConvergence, LimitedSpatialL2RateStaysAboveOnePointNine) {
  using F = conc::DgAdvection::Form;
  for (const auto& [form, b] :
       std::vector<std::pair<F, std::optional<conc::Bounds>>>{{F::conservative, conc::Bounds{0, 1}},
                                                              {F::mean_conservative, std::nullopt},
                                                              {F::mean_conservative, conc::Bounds{0, 1}}}) {
    double lo = 0, hi = 0;
    const auto err = spatial_errors(form, b, &lo, &hi);
    const double r1 = std::log2(err[0] / err[1]), r2 = std::log2(err[1] / err[2]);
    std::printf("form %d, limiter %d: L2 errors %.3e %.3e %.3e, rates %.3f %.3f, phi in [%.2e, 1 %+.2e]\n",
                static_cast<int>(form), b.has_value(), err[0], err[1], err[2], r1, r2, lo, hi - 1);
    EXPECT_GE(r2, 1.9);
    if (b) {
      EXPECT_GE(lo, -1e-12);
      EXPECT_LE(hi, 1 + 1e-12);
    }
  }
}

TEST(ConcentrationConvergence, TimeRateOfTvdRk3IsThree) {
  // Fixed h; the error against a run with Δt/64 of the CFL limit has the spatial error cancelled.
  Problem pb(32);
  const int n0 = static_cast<int>(std::ceil(T / pb.op.stable_dt()));
  const auto ref = pb.run(64 * n0);
  std::vector<double> err;
  for (const int m : {2, 4, 8}) {
    const auto phi = pb.run(m * n0);
    err.push_back(pb.l2(phi, T, &ref));
  }
  const double r1 = std::log2(err[0] / err[1]), r2 = std::log2(err[1] / err[2]);
  std::printf("TVD-RK3 errors %.3e %.3e %.3e (dt = %.4g/2,4,8), rates %.3f %.3f\n", err[0], err[1], err[2],
              T / n0, r1, r2);
  EXPECT_NEAR(r2, 3.0, 0.2);
  EXPECT_NEAR(r1, 3.0, 0.3);
}

}  // namespace

namespace {

// Graded rows (wall row a quarter of uniform): the same rates, the same bounds, the volume identity.
TEST(ConcentrationConvergence, GradedRowsKeepTheRatesBoundsAndVolume) {
  using F = conc::DgAdvection::Form;
  for (const auto& [form, b] : std::vector<std::pair<F, std::optional<conc::Bounds>>>{
           {F::conservative, std::nullopt}, {F::mean_conservative, conc::Bounds{0, 1}}}) {
    double lo = 0, hi = 0, drift = 0;
    const auto err = spatial_errors(form, b, &lo, &hi, 0.25, &drift);
    const double r1 = std::log2(err[0] / err[1]), r2 = std::log2(err[1] / err[2]);
    std::printf(
        "graded rows, form %d, limiter %d: L2 errors %.3e %.3e %.3e, rates %.3f %.3f, phi in [%.2e, 1 "
        "%+.2e], volume drift %.1e\n",
        static_cast<int>(form), b.has_value(), err[0], err[1], err[2], r1, r2, lo, hi - 1, drift);
    EXPECT_GE(r2, 1.9);
    EXPECT_LT(drift, 1e-12);
    if (b) {
      EXPECT_GE(lo, -1e-12);
      EXPECT_LE(hi, 1 + 1e-12);
    }
  }
}

}  // namespace
