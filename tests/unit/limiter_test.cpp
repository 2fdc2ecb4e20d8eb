// The bound-preserving limiter of φ (docs/limiter.md): the scaling on single elements, the mean
// condition (C) of its theorem, round-off means, and bounded transport in a cellular flow and in a
// filling through a field of rigid rings (a real Stokes solve).
#include "concentration/limiter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "../common/dg_util.h"
#include "concentration/concentration.h"
#include "io/case_file.h"
#include "sim/Simulation.h"

namespace {

using moldfill::mesh::Grid;
namespace conc = moldfill::concentration;
using Form = conc::DgAdvection::Form;

/// Counter-rotating unit cells ψ = 4 s(x) s(y), s(x) = ±(x − k)(k + 1 − x) on [k, k + 1] (C¹), plus
/// a throughflow (u0, 0): u = (u0 + 4 s(x) s'(y), −4 s'(x) s(y)). On a grid whose lines include
/// the integers u is piecewise Q2 and continuous, so its Q2 interpolant is exact and exactly
/// divergence-free: ∮_K u·n = 0 on every element. u·n = 0 on y = 0, 1; inflow u0 at x = 0.
std::array<double, 2> cellular(double x, double y, double u0) {
  auto s = [](double z, double& ds) {
    const double k = std::floor(z);
    const double sign = static_cast<long>(k) % 2 ? -1.0 : 1.0;
    ds = sign * (2 * k + 1 - 2 * z);
    return sign * (z - k) * (k + 1 - z);
  };
  double dsx = 0, dsy = 0;
  const double sx = s(std::min(x, 3.0 - 1e-15), dsx), sy = s(std::min(y, 1.0 - 1e-15), dsy);
  return {u0 + 4 * sx * dsy, -4 * dsx * sy};
}

double mean(const std::vector<double>& phi, int e) {
  return 0.25 * (phi[4 * e] + phi[4 * e + 1] + phi[4 * e + 2] + phi[4 * e + 3]);
}

/// L2 projection (4×4 Gauss) on Q1disc of the indicator of x + 0.6 y < c: a step across the grid
/// lines, its cell means the Gauss approximations of the filled fractions (in [0, 1]).
std::vector<double> step_profile(const Grid& g, double c) {
  static const double s[4] = {-0.861136311594053, -0.339981043584856, 0.339981043584856, 0.861136311594053};
  static const double w[4] = {0.347854845137454, 0.652145154862546, 0.652145154862546, 0.347854845137454};
  std::vector<double> phi(4 * g.n_elements());
  constexpr double B[2][2] = {{2, -1}, {-1, 2}};
  for (int e = 0; e < g.n_elements(); ++e) {
    double r[4] = {};
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const auto x = g.to_physical(g.element_i(e), g.element_j(e), s[a], s[b]);
        const double f = x[0] + 0.6 * x[1] < c ? 1.0 : 0.0;
        const double N[4] = {0.25 * (1 - s[a]) * (1 - s[b]), 0.25 * (1 + s[a]) * (1 - s[b]),
                             0.25 * (1 - s[a]) * (1 + s[b]), 0.25 * (1 + s[a]) * (1 + s[b])};
        for (int k = 0; k < 4; ++k) r[k] += w[a] * w[b] * N[k] * f;
      }
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l) phi[4 * e + k] += B[k % 2][l % 2] * B[k / 2][l / 2] * r[l];
  }
  return phi;
}

TEST(Limiter, ScalesOnlyElementsOutsideTheBoundsAndKeepsTheMean) {
  std::vector<double> phi = {0.1,  0.9, 0.3, 0.7,   // inside: untouched bit for bit
                             -0.2, 0.5, 0.6, 1.5,   // both bounds crossed
                             1.0,  1.0, 1.0, 1.3,   // mean 1.075 > 1 (a real excess: θ = 0)
                             0.0,  0.0, 1.0, 1.0};  // on the bounds: untouched
  const auto before = phi;
  EXPECT_EQ(conc::scale_to_bounds(phi, {0, 1}), 2);
  for (int k : {0, 1, 2, 3, 12, 13, 14, 15}) EXPECT_EQ(phi[k], before[k]);
  // θ = min((1 − 0.6)/(1.5 − 0.6), (0.6 − 0)/(0.6 + 0.2)) = 4/9: the maximum lands on 1.
  EXPECT_NEAR(mean(phi, 1), 0.6, 1e-15);
  EXPECT_NEAR(phi[7], 1.0, 1e-15);
  EXPECT_NEAR(phi[4], 0.6 - 4.0 / 9 * 0.8, 1e-15);
  EXPECT_NEAR(mean(phi, 2), 1.075, 1e-15);
  for (int k = 8; k < 12; ++k) EXPECT_DOUBLE_EQ(phi[k], 1.075);
}

TEST(Limiter, MeanOnABoundOrAHairOutsideGivesNoNan) {
  const double u = 1 + 4e-16, d = -3e-17;
  std::vector<double> phi = {1.2, 0.8,       1.0, 1.0,        // mean exactly 1: becomes 1
                             u,   u,         u,   u,          // constant above 1: 0/0 avoided
                             u,   1 + 2e-16, 1,   1 + 6e-16,  // mean above 1 by round-off
                             d,   d,         d,   2 * d,      // below 0 by round-off
                             0.3, -0.3,      0.0, 0.0};       // mean exactly 0: becomes 0
  const auto before = phi;
  conc::scale_to_bounds(phi, {0, 1});
  for (int e = 0; e < 5; ++e) {
    EXPECT_NEAR(mean(phi, e), mean(before, e), 1e-16) << "element " << e;
    for (int k = 0; k < 4; ++k) {
      EXPECT_TRUE(std::isfinite(phi[4 * e + k]));
      EXPECT_NEAR(phi[4 * e + k], std::clamp(mean(before, e), 0.0, 1.0), 1e-15) << e << " " << k;
    }
  }
  // Idempotent: a second pass changes nothing.
  const auto once = phi;
  conc::scale_to_bounds(phi, {0, 1});
  EXPECT_EQ(phi, once);
}

TEST(Limiter, ForwardEulerUnderTheBoundKeepsEveryMean) {
  // The theorem of docs/limiter.md §2 on random limited data and an exactly divergence-free
  // velocity, both forms; twice the bound breaks it (the condition is not vacuous).
  const Grid g(30, 10, 3.0, 1.0);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> coin(0, 1);
  for (const Form form : {Form::conservative, Form::mean_conservative}) {
    conc::DgAdvection op(g, form);
    op.set_velocity(
        moldfill::test::interpolate_velocity(g, [](double x, double y) { return cellular(x, y, 0.5); }));
    const auto inflow = op.inflow_flux(moldfill::test::filling_inflow());
    EXPECT_LT(op.bound_dt(), 1.5 * op.stable_dt());  // both bounds in play (a + b up to 2r)
    std::vector<double> phi(op.n_dofs()), L(op.n_dofs());
    double worst[2] = {0, 0};  // at bound_dt, at 2 bound_dt
    for (int trial = 0; trial < 20; ++trial) {
      for (auto& f : phi) f = coin(rng);  // vertex values on the bounds: the hardest data
      op.rhs(phi, inflow, L);
      for (const int factor : {1, 2}) {
        const double dt = factor * op.bound_dt();
        for (int e = 0; e < g.n_elements(); ++e) {
          double m = 0;
          for (int k = 0; k < 4; ++k) m += 0.25 * (phi[4 * e + k] + dt * L[4 * e + k]);
          worst[factor - 1] = std::max({worst[factor - 1], -m, m - 1});
        }
      }
    }
    const double worst_at_bound = worst[0], worst_at_twice = worst[1];
    std::printf("form %d: worst mean outside [0, 1]: %.2e at bound_dt, %.2e at 2 bound_dt\n",
                static_cast<int>(form), worst_at_bound, worst_at_twice);
    EXPECT_LT(worst_at_bound, 1e-14);
    EXPECT_GT(worst_at_twice, 1e-3);
  }
}

TEST(Limiter, RoundOffFluxResidualGivesNoDrift) {
  // φ ≡ 1 under a velocity with a random 1e-13 flux residual per element: the means leave 1 by
  // the residual (a mean a hair above 1, or below it), θ = 0 there. Checked against both bounds
  // (1 as the upper bound of [0, 1] and as the lower bound of [1, 2]): no NaN, and after 3000
  // steps the distance to 1 is within what the residual itself injects, T max_K |∮u·n|/|K|,
  // i.e. the limiter adds no drift of its own; the volume changes by the boundary fluxes only.
  const Grid g(20, 10, 2.0, 1.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1e-13, 1e-13);
  auto flow = moldfill::test::interpolate_velocity(g, [](double x, double y) { return cellular(x, y, 0.0); });
  for (auto& v : flow) v += d(rng);
  conc::DgAdvection op(g, Form::conservative);
  op.set_velocity(flow);
  const auto inflow = op.inflow_flux(conc::uniform_inflow(1.0));
  std::vector<double> one(op.n_dofs(), 1.0), L(op.n_dofs());
  op.rhs(one, inflow, L);
  double residual = 0;  // max_K |∮u·n| / |K| = max_K |mean of L(1)|
  for (int e = 0; e < g.n_elements(); ++e) residual = std::max(residual, std::abs(mean(L, e)));
  const double dt = 0.01, T = 30;
  for (const std::optional<conc::Bounds> b :
       {std::optional(conc::Bounds{0, 1}), std::optional(conc::Bounds{1, 2}),
        std::optional<conc::Bounds>()}) {
    std::vector<double> phi = one;
    const double v0 = conc::fluid_volume(g, phi);
    double net_in = 0;
    long limited = 0;
    for (int n = 0; n < 3000; ++n) {
      const auto r = conc::advance_field(op, inflow, phi, dt, b);
      limited += r.n_limited;
      net_in += r.flux.net_in();
    }
    double worst = 0;
    for (const double f : phi) {
      ASSERT_TRUE(std::isfinite(f));
      worst = std::max(worst, std::abs(f - 1));
    }
    std::printf(
        "bounds [%g, %g]: max|phi - 1| %.2e after t = %g (residual bound %.2e), %ld element stages "
        "limited, volume change - net inflow %.1e\n",
        b ? b->lo : -1.0 / 0.0, b ? b->hi : 1.0 / 0.0, worst, T, T * residual, limited,
        conc::fluid_volume(g, phi) - v0 - net_in);
    if (!b) continue;       // the unlimited scheme, for comparison
    EXPECT_GT(limited, 0);  // the round-off case is exercised
    EXPECT_LE(worst, 1.01 * T * residual);
    EXPECT_NEAR(conc::fluid_volume(g, phi) - v0, net_in, 1e-12);
  }
}

TEST(Limiter, MeanConservativeFormIsStableAtTheCflFactor) {
  // The extra zero-order term ∫(w − w̄) φ ∇·u_h must not move the linear stability limit below the
  // step's C = 1: 1500 unlimited RK3 steps at 1.15 stable_dt from random data, in the Q2 interpolant
  // of sin πx cos πy (not divergence-free pointwise, unlike the polynomial cells) with a throughflow.
  const Grid g(24, 24, 1.0, 1.0);
  const auto flow = moldfill::test::interpolate_velocity(g, [](double x, double y) {
    return std::array<double, 2>{0.3 + std::sin(M_PI * x) * std::cos(M_PI * y),
                                 -std::cos(M_PI * x) * std::sin(M_PI * y)};
  });
  for (const Form form : {Form::conservative, Form::mean_conservative}) {
    conc::DgAdvection op(g, form);
    op.set_velocity(flow);
    const auto inflow = op.inflow_flux(conc::uniform_inflow(0.0));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(-1, 1);
    std::vector<double> phi(op.n_dofs());
    for (auto& f : phi) f = d(rng);
    for (int n = 0; n < 1500; ++n) conc::rk3_step(op, inflow, phi, 1.15 * op.stable_dt());
    const auto [lo, hi] = conc::phi_range(phi);
    EXPECT_LT(std::max(-lo, hi), 10) << static_cast<int>(form);
  }
}

struct Range {
  double lo = 1e300, hi = -1e300;
};

/// The step profile through the cellular flow with throughflow to t = 2; the range of φ over all
/// steps and the worst volume-identity error of a step.
Range cellular_run(bool limit, Form form, double& worst_identity) {
  const Grid g(60, 20, 3.0, 1.0);
  conc::DgAdvection op(g, form);
  op.set_velocity(
      moldfill::test::interpolate_velocity(g, [](double x, double y) { return cellular(x, y, 0.5); }));
  const auto inflow = op.inflow_flux(moldfill::test::filling_inflow());
  auto phi = step_profile(g, 0.83);
  if (limit) conc::scale_to_bounds(phi, {0, 1});
  Range r;
  worst_identity = 0;
  for (int n = 0; n < 100; ++n) {
    const double v0 = conc::fluid_volume(g, phi);
    const auto s =
        conc::advance_field(op, inflow, phi, 0.02, limit ? std::optional(conc::Bounds{0, 1}) : std::nullopt);
    worst_identity = std::max(worst_identity, std::abs(conc::fluid_volume(g, phi) - v0 - s.flux.net_in()));
    const auto [lo, hi] = conc::phi_range(phi);
    r.lo = std::min(r.lo, lo);
    r.hi = std::max(r.hi, hi);
  }
  return r;
}

TEST(Limiter, StepProfileInACellularFlowStaysInZeroOne) {
  for (const Form form : {Form::conservative, Form::mean_conservative}) {
    double identity = 0, identity_free = 0;
    const Range lim = cellular_run(true, form, identity), free = cellular_run(false, form, identity_free);
    std::printf("form %d: limited [%.3e, 1 + %.3e] (identity %.1e), unlimited [%.3f, %.3f]\n",
                static_cast<int>(form), lim.lo, lim.hi - 1, identity, free.lo, free.hi);
    EXPECT_GT(lim.lo, -1e-12);
    EXPECT_LT(lim.hi, 1 + 1e-12);
    EXPECT_LT(identity, 1e-12);
    EXPECT_LT(free.lo, -0.01);  // without the limiter the step over- and undershoots
    EXPECT_GT(free.hi, 1.01);
  }
}

/// Records φ's range and the volume identity at every output (every step).
struct IdentityRecorder : moldfill::sim::Observer {
  const moldfill::sim::Simulation* sim = nullptr;
  Range range;
  double worst_identity = 0, lost = 0;
  void on_output(const moldfill::sim::State& s) override {
    const auto [lo, hi] = conc::phi_range(s.phi);
    range.lo = std::min(range.lo, lo);
    range.hi = std::max(range.hi, hi);
    const double expected = s.initial_volume + sim->flow_rate() * s.t - s.fluid_lost;
    worst_identity = std::max(worst_identity, std::abs(s.front.fluid_volume - expected));
    lost = s.fluid_lost;
  }
};

IdentityRecorder ring_filling(bool limit) {
  // A real Stokes solve with 12 free rings (R = h) carried to the front; the outlet is reached,
  // so fluid_lost is exercised too.
  const std::string yaml = R"(
name: limiter-rings
domain: {length: 2.5, height: 0.5}
mesh: {nx: 50, ny: 10}
fluid: {model: newtonian, viscosity: 1}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 0.3, initial_fill_length: 1.0, dry_walls: free_slip}
particles:
  radius: 0.05
  collocation_points: 8
  random: {count: 12, region: [0.35, 0.95], seed: 4, min_gap: 0.01}
time: {dt: 0.01, end: 1.8}
output: {interval: 0.01, fields: false, figures: false}
)";
  auto c = moldfill::io::parse_case(yaml, "limiter-rings");
  c.solver.phi_limiter = limit;
  moldfill::sim::Simulation sim(c);
  IdentityRecorder rec;
  rec.sim = &sim;
  sim.run({&rec});
  return rec;
}

TEST(Limiter, FillingThroughAFieldOfRingsStaysInZeroOne) {
  const auto lim = ring_filling(true), free = ring_filling(false);
  std::printf(
      "rings: limited [%.3e, 1 + %.3e], identity %.1e, lost %.4f; unlimited [%.3f, %.3f], identity %.1e\n",
      lim.range.lo, lim.range.hi - 1, lim.worst_identity, lim.lost, free.range.lo, free.range.hi,
      free.worst_identity);
  EXPECT_GT(lim.range.lo, -1e-12);
  EXPECT_LT(lim.range.hi, 1 + 1e-12);
  EXPECT_LT(lim.worst_identity, 1e-12);
  EXPECT_GT(lim.lost, 0.01);  // the front has left through the outlet
  EXPECT_TRUE(free.range.lo < -0.01 || free.range.hi > 1.01);
}

}  // namespace
