// The energy equation coupled to the flow, through whole cases (docs/method.md §7): steady Couette
// with viscous heating (the exact parabola), the Nahme problem (the exponential shift) against an
// independent shooting solution, and the energy identity in closed and open set-ups.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "../common/dg_util.h"
#include "fe/Elements.h"
#include "io/case_file.h"
#include "io/output_writer.h"
#include "sim/Simulation.h"
#include "thermal/energy.h"

namespace moldfill {
namespace {

sim::Simulation run_text(const std::string& yaml) {
  sim::Simulation s(io::parse_case(yaml, "test"));
  s.run({});
  return s;
}

std::string couette(int ny, double br, double b) {
  return "name: couette\ndomain: {length: " + std::to_string(2.0 / ny) +
         ", height: 1, periodic_x: true}\nmesh: {nx: 2, ny: " + std::to_string(ny) +
         "}\nfluid: {model: newtonian, viscosity: 1}\n"
         "boundaries:\n  bottom: {type: no_slip, thermal: {type: temperature, value: 0}}\n"
         "  top: {type: velocity, value: [1, 0], thermal: {type: temperature, value: 0}}\n"
         "thermal: {peclet: 1, brinkman: " +
         std::to_string(br) + (b > 0 ? ", shift: {model: exponential, b: " + std::to_string(b) + "}" : "") +
         "}\ntime: {dt: 0.01, end: 0}\nsolver: {picard_tol: 1.0e-10}\noutput: {fields: false, figures: "
         "false}\n";
}

TEST(ThermalCouette, ViscousHeatingGivesTheExactParabolaAtSecondOrder) {
  // η = 1, γ̇ = 1, walls at θ = 0: θ'' = −Br, θ = (Br/2) y (1 − y)
  const double br = 8;
  double prev = 0;
  for (const int ny : {8, 16, 32}) {
    const auto s = run_text(couette(ny, br, 0));
    const double e = test::q1disc_rms_error(s.grid(), s.state().theta,
                                            [&](double, double y) { return 0.5 * br * y * (1 - y); });
    const auto& E = s.state().energy;
    // the steady budget: heating Br ∫γ̇²η = Br |Ω| leaves through the two walls
    EXPECT_NEAR(E.heating, br * s.grid().length(), 1e-12 * br);
    EXPECT_NEAR(E.advected + E.diffused + E.heating, 0, 1e-11);
    if (prev > 0) {
      std::printf("Couette ny = %d: rms error %.3e, rate %.3f\n", ny, e, std::log2(prev / e));
      EXPECT_GT(std::log2(prev / e), 1.9);
    }
    prev = e;
  }
  EXPECT_LT(prev, 2e-3);
}

// The Nahme problem: Couette flow of a Newtonian melt with η = exp(−b (θ − 1)), walls at θ = 0:
//   τ = η(θ) u' (constant),  θ'' = −Br τ² / η(θ),  ∫₀¹ τ/η dy = 1 (the top wall at speed 1).
// Shooting from the mid-gap (symmetric about y = ½): θ(½) = m, θ'(½) = 0, integrate θ'' = −G e^{b(θ−1)}
// (G = Br τ²) to the wall; G(m) by bisection so that θ(0) = 0 (θ(0) falls as G grows), then m by
// bisection so that 2 τ ∫₀^½ e^{b(θ−1)} dy = 1 (it grows with m); RK4 with 4000 steps.
struct Nahme {
  double tau = 0, theta_mid = 0;
};
Nahme nahme_shooting(double br, double b) {
  // θ at the wall and ∫ e^{b(θ−1)} over the half gap
  auto from_mid = [&](double m, double G, double& fluidity) {
    const int n = 4000;
    const double h = 0.5 / n;
    double th = m, d = 0, I = 0;
    auto f = [&](double t) { return -G * std::exp(b * (t - 1)); };
    auto e = [&](double t) { return std::exp(b * (t - 1)); };
    for (int k = 0; k < n; ++k) {
      const double k1t = d, k1d = f(th), k1i = e(th);
      const double k2t = d + 0.5 * h * k1d, k2d = f(th + 0.5 * h * k1t), k2i = e(th + 0.5 * h * k1t);
      const double k3t = d + 0.5 * h * k2d, k3d = f(th + 0.5 * h * k2t), k3i = e(th + 0.5 * h * k2t);
      const double k4t = d + h * k3d, k4d = f(th + h * k3t), k4i = e(th + h * k3t);
      th += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
      d += h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
      I += h / 6 * (k1i + 2 * k2i + 2 * k3i + k4i);
    }
    fluidity = I;
    return th;
  };
  auto G_of = [&](double m) {
    double lo = 0, hi = 1, I = 0;
    while (from_mid(m, hi, I) > 0) hi *= 2;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (from_mid(m, mid, I) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  auto F = [&](double m, double& tau) {
    const double G = G_of(m);
    double I = 0;
    from_mid(m, G, I);
    tau = std::sqrt(G / br);
    return 2 * tau * I;
  };
  double lo = 1e-6, hi = 1, tau = 0;
  while (F(hi, tau) < 1) hi *= 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (F(mid, tau) < 1 ? lo : hi) = mid;
  }
  const double m = 0.5 * (lo + hi);
  F(m, tau);
  return {tau, m};
}

TEST(ThermalCouette, NahmeProblemMatchesTheShootingSolution) {
  const double br = 0.1, b = 3;
  const Nahme ref = nahme_shooting(br, b);
  std::printf(
      "Nahme (Br = %g, b = %g) by shooting: wall shear stress %.8f, mid-gap θ %.8f (isothermal η(0): %.4f)\n",
      br, b, ref.tau, ref.theta_mid, std::exp(b));
  ASSERT_GT(ref.theta_mid, 0.1);  // a real coupling: the shift changes τ by far more than the tolerance
  ASSERT_LT(ref.tau, 0.9 * std::exp(b));
  const auto s = run_text(couette(64, br, b));
  const auto& g = s.grid();
  const auto wall = io::sample_point(s.config(), g, s.state(), 0.5 * g.length(), 0.0);
  const auto mid = io::sample_point(s.config(), g, s.state(), 0.5 * g.length(), 0.5);
  const double tau = wall.viscosity * wall.shear_rate;
  std::printf("Nahme on 2 x 64: wall shear stress %.8f (rel. error %.2e), mid-gap θ %.8f (rel. error %.2e)\n",
              tau, tau / ref.tau - 1, mid.temperature, mid.temperature / ref.theta_mid - 1);
  EXPECT_NEAR(tau / ref.tau, 1, 1e-3);
  EXPECT_NEAR(mid.temperature / ref.theta_mid, 1, 1e-3);
}

/// ∫c*θ now − (∫c*θ₀ + the budget's terms), and the largest term (its scale).
std::pair<double, double> identity_error(const sim::Simulation& s) {
  const auto& E = s.state().energy;
  const double err =
      s.energy_now() - (s.state().initial_energy + E.advected + E.diffused + E.heating + E.capacity);
  const double scale = std::max(
      {std::abs(s.state().initial_energy), std::abs(E.advected), std::abs(E.diffused), std::abs(E.heating)});
  return {err, scale};
}

TEST(ThermalIdentity, ClosedChannelWithHeatingIsExactToRoundOff) {
  // no fluid crosses the boundary: plates at y = 0 (cold) and y = 1 (moving, insulated), periodic in
  // x, a pressure-free shear with a body force making it non-uniform; viscous heating; c* = 1
  const auto s = run_text(
      "name: closed\ndomain: {length: 1, height: 1, periodic_x: true}\nmesh: {nx: 8, ny: 12}\n"
      "fluid: {model: newtonian, viscosity: 1}\nbody_force: [2, 0]\n"
      "boundaries:\n  bottom: {type: no_slip, thermal: {type: temperature, value: 0}}\n"
      "  top: {type: velocity, value: [1, 0]}\n"
      "thermal: {peclet: 50, brinkman: 2}\ntime: {dt: 0.01, end: 0.3}\noutput: {fields: false, figures: "
      "false}\n");
  const auto [err, scale] = identity_error(s);
  const auto& E = s.state().energy;
  std::printf("closed: initial %.6f advected %.3e diffused %.6f heating %.6f capacity %.3e error %.3e\n",
              s.state().initial_energy, E.advected, E.diffused, E.heating, E.capacity, err);
  EXPECT_LT(std::abs(E.capacity), 1e-12 * scale);  // c* = 1: only the round-off of two quadratures
  EXPECT_LT(std::abs(E.advected), 1e-13);          // no fluid crosses a wall
  EXPECT_GT(E.heating, 1e-3);
  EXPECT_LT(E.diffused, -1e-3);
  EXPECT_LT(std::abs(err), 1e-13 * scale);
}

TEST(ThermalIdentity, OpenChannelIsExactToRoundOff) {
  // hot fluid enters on the left (plug velocity, θ = 1), cold walls, traction-free outflow on the right
  const auto s = run_text(
      "name: channel\ndomain: {length: 3, height: 1}\nmesh: {nx: 24, ny: 8}\n"
      "fluid: {model: newtonian, viscosity: 1}\n"
      "boundaries:\n  bottom: {type: no_slip, thermal: {type: temperature, value: 0}}\n"
      "  top: {type: no_slip, thermal: {type: temperature, value: 0}}\n"
      "  left: {type: velocity, value: [1, 0], thermal: {type: temperature, value: 1}}\n"
      "  right: {type: traction_free, thermal: {type: outflow}}\n"
      "thermal: {peclet: 20, brinkman: 0.5}\ntime: {dt: 0.02, end: 1}\noutput: {fields: false, figures: "
      "false}\n");
  const auto [err, scale] = identity_error(s);
  const auto& E = s.state().energy;
  std::printf("open: initial %.6f advected %.6f diffused %.6f heating %.6f error %.3e\n",
              s.state().initial_energy, E.advected, E.diffused, E.heating, err);
  EXPECT_LT(std::abs(E.capacity), 1e-12 * scale);  // c* = 1: only the round-off of two quadratures
  EXPECT_GT(E.advected, 1e-3);  // the inlet brings 1 per unit time, the outflow takes less (cold walls)
  EXPECT_LT(std::abs(err), 1e-13 * scale);
}

TEST(ThermalIdentity, CapacityChangeTermConvergesInAFilling) {
  // a filling without particles, air of capacity 1e-3: the capacity term (mostly the (1 − c*) part of
  // the warmed air leaving through the outlet, which the advected term counts at c* = 1) under
  // refinement of h and Δt together
  std::vector<double> cap, err;
  for (const int k : {1, 2, 4}) {
    const auto s =
        run_text("name: fill\ndomain: {length: 3, height: 1}\nmesh: {nx: " + std::to_string(24 * k) +
                 ", ny: " + std::to_string(8 * k) +
                 "}\nfluid: {model: newtonian, viscosity: 1}\n"
                 "filling: {inlet_velocity: 1, buffer_length: 0.5}\n"
                 "thermal: {peclet: 20, brinkman: 0.2}\ntime: {dt: " +
                 std::to_string(0.04 / k) + ", end: 0.6}\noutput: {fields: false, figures: false}\n");
    const auto [e, scale] = identity_error(s);
    cap.push_back(s.state().energy.capacity);
    err.push_back(e / scale);
    std::printf("filling %d x %d: capacity term %.6e, identity error %.2e (relative)\n", 24 * k, 8 * k,
                cap.back(), err.back());
  }
  for (const double e : err) EXPECT_LT(std::abs(e), 1e-12);  // round-off over 15-150 steps
  const double d1 = std::abs(cap[1] - cap[0]), d2 = std::abs(cap[2] - cap[1]);
  std::printf("capacity term differences %.3e, %.3e (ratio %.2f)\n", d1, d2, d1 / d2);
  EXPECT_LT(d2, 0.7 * d1);
}

}  // namespace
}  // namespace moldfill
