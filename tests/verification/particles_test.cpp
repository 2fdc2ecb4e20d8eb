// Exact-physics verification of the rigid-ring particles (docs/method.md §1, §2): a free disk in simple
// shear, disks in a plug flow, a disk on the centre line of Poiseuille flow, mirror symmetry, a prescribed
// rotating disk's torque, force-freeness from the traction on a contour, a near contact.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "../common/test_util.h"
#include "sim/Simulation.h"

using namespace moldfill;
using stokes::BcType;
using test::disk;
using test::side;

namespace {

sim::Case base_case(double L, double H, int nx, int ny, bool periodic) {
  sim::Case c;
  c.name = "test";
  c.length = L, c.height = H, c.nx = nx, c.ny = ny, c.periodic_x = periodic;
  c.fluid = rheology::Newtonian{1.0};
  c.time.end = 0;
  c.output.fields = c.output.figures = false;
  c.particles.given = true;
  return c;
}

sim::State solve(const sim::Case& c) {
  sim::Simulation s(c);
  s.run({});
  return s.state();
}

// Couette cell: bottom at −γ̇H/2, top at +γ̇H/2, periodic in x: u = γ̇ (y − H/2).
sim::Case shear_case(int n, double R, int m = 0) {
  auto c = base_case(2.0, 1.0, 2 * n, n, true);
  c.boundaries.bottom = side(BcType::velocity, {-0.5, 0});
  c.boundaries.top = side(BcType::velocity, {0.5, 0});
  c.particles.list = {disk(1.0, 0.5, R)};
  if (m) c.particles.collocation_points = m;
  return c;
}

// Traction σ·n integrated on a circle of radius rc around (x0, y0): force and torque.
std::array<double, 3> contour_load(const sim::Case& c, const sim::State& s, double x0, double y0, double rc) {
  const mesh::Grid g(c.nx, c.ny, c.length, c.height, c.periodic_x);
  const int n = 720;
  std::array<double, 3> F{0, 0, 0};
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * (k + 0.5) / n, nx = std::cos(a), ny = std::sin(a);
    const double x = x0 + rc * nx, y = y0 + rc * ny;
    const auto v = stokes::evaluate(g, s.flow, g.wrap_x(x), y);
    const double eta = 1.0;  // Newtonian test fluid
    const double sxx = -v.p + 2 * eta * v.dudx, syy = -v.p + 2 * eta * v.dvdy, sxy = eta * (v.dudy + v.dvdx);
    const double tx = sxx * nx + sxy * ny, ty = sxy * nx + syy * ny;
    const double ds = 2 * M_PI * rc / n;
    F[0] += tx * ds, F[1] += ty * ds;
    F[2] += ((x - x0) * ty - (y - y0) * tx) * ds;
  }
  return F;
}

}  // namespace

// ω = −γ̇/2 exactly in unbounded shear; between the walls of the cell the deviation is a
// confinement effect δ = 1 + 2ω/γ̇ ≈ c (R/H)² (measured c ≈ 2.25 at R/H = 0.025 … 0.1, independent
// of h). The test requires δ < 3 (R/H)² and the quadratic scaling: δ(0.1)/δ(0.05) = 4 ± 0.5.
TEST(ParticleVerification, FreeDiskInSimpleShearTurnsAtHalfTheShearRate) {
  std::array<double, 2> dev{};
  int k = 0;
  for (double R : {0.05, 0.1}) {
    std::vector<double> om;
    for (int n : {20, 40}) {
      const auto s = solve(shear_case(n, R));
      const auto& P = s.particles;
      std::printf("R/H = %.2f, h = 1/%d: omega = %.6f, 1 + 2 omega = %.5f, U = (%.1e, %.1e)\n", R, n,
                  P.omega[0], 1 + 2 * P.omega[0], P.u[0], P.v[0]);
      EXPECT_LT(std::abs(1 + 2 * P.omega[0]), 3 * R * R);
      // centrosymmetric set-up: the disk moves with the local fluid (at rest) to round-off
      EXPECT_LT(std::abs(P.u[0]), 1e-10);
      EXPECT_LT(std::abs(P.v[0]), 1e-10);
      om.push_back(P.omega[0]);
    }
    EXPECT_LT(std::abs(om[1] - om[0]), 2e-3);  // h-converged to 0.2 % of γ̇/2
    dev[k++] = 1 + 2 * om[1];
  }
  EXPECT_NEAR(dev[1] / dev[0], 4.0, 0.5);
}

TEST(ParticleVerification, DisksInPlugFlowMoveWithItAndDisturbNothing) {
  auto c = base_case(2.0, 1.0, 40, 20, false);
  const std::array<double, 2> U{1.0, 0.3};
  c.boundaries.bottom = c.boundaries.top = c.boundaries.left = c.boundaries.right = side(BcType::velocity, U);
  c.particles.list = {disk(0.6, 0.4, 0.1), disk(1.3, 0.55, 0.08), disk(1.6, 0.3, 0.05)};
  const auto s = solve(c);
  for (int i = 0; i < s.particles.size(); ++i) {
    EXPECT_NEAR(s.particles.u[i], U[0], 1e-10);
    EXPECT_NEAR(s.particles.v[i], U[1], 1e-10);
    EXPECT_NEAR(s.particles.omega[i], 0.0, 1e-10);
  }
  double worst = 0;
  for (std::size_t k = 0; k < s.flow.velocity.size(); ++k)
    worst = std::max(worst, std::abs(s.flow.velocity[k] - U[k % 2]));
  EXPECT_LT(worst, 1e-10);
}

TEST(ParticleVerification, DiskOnPoiseuilleCentreLineDoesNotTurnAndLags) {
  auto c = base_case(2.0, 1.0, 40, 20, true);
  c.boundaries.bottom = c.boundaries.top = side(BcType::no_slip);
  c.body_force = {8.0, 0};  // u = 4 y (1 − y), centre speed 1
  c.particles.list = {disk(1.0, 0.5, 0.1)};
  const auto s = solve(c);
  const auto& P = s.particles;
  std::printf("Poiseuille centre line: U = %.6f (centre speed 1), V = %.1e, omega = %.1e\n", P.u[0], P.v[0],
              P.omega[0]);
  EXPECT_LT(std::abs(P.omega[0]), 1e-10);
  EXPECT_LT(std::abs(P.v[0]), 1e-10);
  EXPECT_LT(P.u[0], 1.0);
  EXPECT_GT(P.u[0], 0.9);  // the lag is set by the curvature over the disk: O((R/H)²)
}

TEST(ParticleVerification, MirrorImageDisksMoveSymmetrically) {
  auto c = base_case(2.0, 1.0, 40, 20, true);
  c.boundaries.bottom = c.boundaries.top = side(BcType::no_slip);
  c.body_force = {8.0, 0};
  c.particles.list = {disk(0.83, 0.5 - 0.21, 0.08), disk(0.83, 0.5 + 0.21, 0.08)};
  const auto s = solve(c);
  const auto& P = s.particles;
  EXPECT_NEAR(P.u[0], P.u[1], 1e-10);
  EXPECT_NEAR(P.v[0], -P.v[1], 1e-10);
  EXPECT_NEAR(P.omega[0], -P.omega[1], 1e-10);
  EXPECT_LT(P.omega[0], 0);  // below the centre line du/dy > 0: ω ≈ −(du/dy)/2 < 0
}

// A disk of radius R turning at ω at the centre of a closed square box of half-width a: the
// torque of the fluid on it is T = −4πηR²ω / (1 − (R/b)²) for a concentric circular container of
// radius b (Landau & Lifshitz, Fluid Mechanics §18, rotating cylinders); the square lies between
// the inscribed b = a and circumscribed b = √2 a circles, so with R/a = 0.1 the exact torque lies
// within [−4πηR²ω/(1 − 0.01), −4πηR²ω/(1 − 0.005)]. The bare ring (collocation_retraction: 0, the
// points at R) converges into that band at first order: it acts as a disk of radius R + O(h). With
// the default retraction (docs/decisions.md "Ring radius") the error is within 3 % of the band's
// middle on each mesh (the centre is a grid node, at R = h the position of an element where the
// torque is lowest; tests/verification/ring_radius_test.cpp checks the mean over positions).
TEST(ParticleVerification, PrescribedRotatingDiskTorque) {
  const double R = 0.1, a = 1.0, om = 1.0;
  const double t_in = -4 * M_PI * R * R * om / (1 - 0.01), t_out = -4 * M_PI * R * R * om / (1 - 0.005);
  const double mid = 0.5 * (t_in + t_out);
  for (const std::optional<double> alpha : {std::optional<double>(0.0), std::optional<double>()}) {
    std::vector<double> err;
    for (int n : {20, 40, 80}) {
      auto c = base_case(2 * a, 2 * a, n, n, false);
      c.boundaries.bottom = c.boundaries.top = c.boundaries.left = c.boundaries.right = side(BcType::no_slip);
      auto p = disk(a, a, R);
      p.motion = sim::Motion::prescribed;
      p.omega = om;
      c.particles.list = {p};
      c.particles.collocation_retraction = alpha;
      const auto s = solve(c);
      const double T = s.particles.torque[0];
      std::printf("%s: h = %.4f (R/h = %.1f), M = %d: torque = %.6f, band [%.6f, %.6f], F = (%.1e, %.1e)\n",
                  alpha ? "alpha 0" : "default alpha", 2 * a / n, R * n / (2 * a), s.particles.n_points[0], T,
                  t_in, t_out, s.particles.fx[0], s.particles.fy[0]);
      err.push_back((T - mid) / mid);
      EXPECT_LT(std::abs(s.particles.fx[0]), 1e-10);
    }
    if (alpha) {
      // measured +11.6 %, +6.9 %, +3.3 %: over-resisted, first order in h
      EXPECT_GT(err[2], 0);
      EXPECT_GT(std::log2(err[1] / err[2]), 0.7);
      EXPECT_LT(err[2], 0.05);
    } else {
      for (double e : err) EXPECT_LT(std::abs(e), 0.03);
    }
  }
}

TEST(ParticleVerification, TowedDiskFeelsDragAgainstItsMotion) {
  auto c = base_case(2.0, 2.0, 40, 40, false);
  c.boundaries.bottom = c.boundaries.top = c.boundaries.left = c.boundaries.right = side(BcType::no_slip);
  auto p = disk(1.0, 1.0, 0.1);
  p.motion = sim::Motion::prescribed;
  p.velocity = {1.0, 0};
  c.particles.list = {p};
  const auto s = solve(c);
  EXPECT_LT(s.particles.fx[0], 0);  // docs/method.md §1 sign check
  EXPECT_NEAR(s.particles.fy[0], 0, 1e-10);
  EXPECT_NEAR(s.particles.torque[0], 0, 1e-10);
}

// Force-freeness independent of the multipliers: the traction on circles outside the ring.
TEST(ParticleVerification, FreeDiskIsForceAndTorqueFreeOnAContour) {
  std::vector<double> worst;
  for (int n : {20, 40}) {
    auto c = base_case(2.0, 1.0, 2 * n, n, true);
    c.boundaries.bottom = side(BcType::no_slip);
    c.boundaries.top = side(BcType::velocity, {1.0, 0});
    c.particles.list = {disk(0.93, 0.41, 0.1)};
    const auto s = solve(c);
    double w = 0;
    for (double rc : {1.5, 2.0}) {
      const auto F = contour_load(c, s, s.particles.x[0], s.particles.y[0], rc * 0.1);
      // scale: the load on a fixed disk in this flow, 4πηRγ̇-ish ~ η γ̇ (2πR)
      w = std::max({w, std::abs(F[0]), std::abs(F[1]), std::abs(F[2]) / 0.1});
    }
    std::printf("h = 1/%d: contour |F|, |T|/R <= %.2e (scale 2 pi R eta gamma = %.3f)\n", n, w,
                2 * M_PI * 0.1);
    worst.push_back(w);
  }
  // measured 8.3e-3, 1.7e-3 (and 2.5e-4 at h = 1/80): 1 % of the load scale at h = 1/40
  EXPECT_LT(worst[1], 0.5 * worst[0]);
  EXPECT_LT(worst[1], 0.01 * 2 * M_PI * 0.1);
}

namespace {
struct Recorder : sim::Observer {
  std::vector<sim::StepStats> steps;
  std::vector<particles::ParticleSet> states;
  void on_output(const sim::State& s) override { states.push_back(s.particles); }
  void on_step(const sim::StepStats& st) override { steps.push_back(st); }
};
}  // namespace

// Two free disks carried towards each other by a shear flow, placed point-symmetrically about
// the cell's centre: the gap closes below one element, the run goes on, the rank rule drops what
// it must, and the motion stays point-symmetric (U₁ = −U₂, ω₁ = ω₂) to round-off.
TEST(ParticleVerification, NearContactInShearKeepsRunningAndSymmetric) {
  auto c = shear_case(20, 0.1);  // h = 0.05, R = 2h
  c.particles.list = {disk(0.75, 0.555, 0.1), disk(1.25, 0.445, 0.1)};
  c.time.dt = 0.05;
  c.time.end = 6.0;
  c.output.interval = 0.05;
  sim::Simulation s(c);
  Recorder rec;
  s.run({&rec});
  double min_gap = 1e9, worst_asym = 0;
  long dropped = 0;
  for (const auto& P : rec.states) {
    const double gap = std::hypot(P.x[1] - P.x[0], P.y[1] - P.y[0]) - 0.2;
    min_gap = std::min(min_gap, gap);
    worst_asym = std::max({worst_asym, std::abs(P.u[0] + P.u[1]), std::abs(P.v[0] + P.v[1]),
                           std::abs(P.omega[0] - P.omega[1])});
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(std::isfinite(P.u[i]) && std::isfinite(P.v[i]) && std::isfinite(P.omega[i]));
      EXPECT_LT(std::abs(P.u[i]), 1.0);
    }
  }
  for (const auto& st : rec.steps) dropped += st.dropped_points;
  std::printf("near contact: min gap %.4f (h = 0.05), dropped points over the run %ld, asymmetry %.1e\n",
              min_gap, dropped, worst_asym);
  EXPECT_LT(min_gap, 0.05);
  EXPECT_LT(worst_asym, 1e-9);
  EXPECT_EQ(static_cast<int>(rec.states.size()), 121);
}

// Convergence of a free disk's velocity with h: a disk off the centre line of Poiseuille flow.
TEST(ParticleVerification, FreeDiskVelocityConvergesWithRefinement) {
  std::vector<std::array<double, 3>> v;
  for (int n : {10, 20, 40}) {
    auto c = base_case(2.0, 1.0, 2 * n, n, true);
    c.boundaries.bottom = c.boundaries.top = side(BcType::no_slip);
    c.body_force = {8.0, 0};
    c.particles.list = {disk(1.0, 0.3, 0.1)};
    c.particles.collocation_points = 16;
    const auto s = solve(c);
    v.push_back({s.particles.u[0], s.particles.v[0], s.particles.omega[0]});
    std::printf("h = 1/%d: U = %.6f, V = %.2e, omega = %.6f\n", n, v.back()[0], v.back()[1], v.back()[2]);
  }
  const double d1 = std::abs(v[1][0] - v[0][0]), d2 = std::abs(v[2][0] - v[1][0]);
  const double w1 = std::abs(v[1][2] - v[0][2]), w2 = std::abs(v[2][2] - v[1][2]);
  std::printf("successive differences: U %.2e %.2e (rate %.2f), omega %.2e %.2e (rate %.2f)\n", d1, d2,
              std::log2(d1 / d2), w1, w2, std::log2(w1 / w2));
  EXPECT_LT(d2, d1);
  EXPECT_LT(w2, w1);
}

// With a shear-thinning fluid (inside the Picard loop): in a plug flow γ̇ = 0 everywhere, so the
// disks must still move with the plug and leave it undisturbed to round-off.
TEST(ParticleVerification, ShearThinningPlugFlowWithDisks) {
  auto c = base_case(2.0, 1.0, 40, 20, false);
  c.fluid = rheology::CarreauYasuda{1.0, 0.2, 1.6, 0.2, 1.25};
  c.solver.picard_tol = 1e-10;
  const std::array<double, 2> U{0.7, -0.2};
  c.boundaries.bottom = c.boundaries.top = c.boundaries.left = c.boundaries.right = side(BcType::velocity, U);
  c.particles.list = {disk(0.6, 0.4, 0.1), disk(1.4, 0.6, 0.08)};
  const auto s = solve(c);
  for (int i = 0; i < s.particles.size(); ++i) {
    EXPECT_NEAR(s.particles.u[i], U[0], 1e-10);
    EXPECT_NEAR(s.particles.v[i], U[1], 1e-10);
    EXPECT_NEAR(s.particles.omega[i], 0.0, 1e-10);
  }
}

// A Carreau-Yasuda Couette cell: the disk still turns with the local vorticity (ω ≈ −γ̇/2 up to the
// confinement correction) and the Picard loop converges with the rings in the system.
TEST(ParticleVerification, ShearThinningCouetteDiskTurns) {
  auto c = shear_case(20, 0.05);
  c.fluid = rheology::CarreauYasuda{1.0, 0.2, 1.6, 0.2, 1.25};
  const auto s = solve(c);
  std::printf("Carreau-Yasuda shear: omega = %.5f\n", s.particles.omega[0]);
  EXPECT_NEAR(s.particles.omega[0], -0.5, 0.5 * 0.03);
  EXPECT_LT(std::abs(s.particles.u[0]), 1e-10);
}

// The optional repulsion: two free disks closer than its range in fluid at rest move apart,
// symmetrically, and the hydrodynamic load balances the repulsion.
TEST(ParticleVerification, RepulsionPushesNearDisksApart) {
  auto c = base_case(2.0, 1.0, 40, 20, false);
  c.boundaries.bottom = c.boundaries.top = c.boundaries.left = c.boundaries.right = side(BcType::no_slip);
  c.particles.list = {disk(0.89, 0.5, 0.1), disk(1.11, 0.5, 0.1)};  // gap 0.02
  c.particles.repulsion = {true, 0.05, 2.0};
  const auto s = solve(c);
  const auto& P = s.particles;
  EXPECT_LT(P.u[0], 0);
  EXPECT_GT(P.u[1], 0);
  EXPECT_NEAR(P.u[0], -P.u[1], 1e-10);
  EXPECT_NEAR(P.v[0], 0, 1e-10);
  const double f = 2.0 * std::pow(1 - 0.02 / 0.05, 2);  // the law: strength (1 − gap/range)²
  EXPECT_NEAR(P.fx[1], -f, 1e-8 * f);                   // load + repulsion = 0
  EXPECT_NEAR(P.fx[0], f, 1e-8 * f);
}

// More points than the Q2 velocity can carry: 32 and 64 points on a disk of radius h pass the
// per-element rank test but leave the constraint rows (with the divergence rows) dependent. The
// cluster rule drops points until they are independent; the disk then moves as with 16 points.
// The points stay at R (collocation_retraction: 0) in all three: the subject is the rank rule, and
// with the default α the 16-point ring (α = 0.13) and the thinned 32- and 64-point rings would not
// be the same ring.
TEST(ParticleVerification, TooManyPointsForTheMeshAreDroppedNotSolvedSingular) {
  std::vector<std::array<double, 4>> v;
  for (int m : {16, 32, 64}) {
    auto c = base_case(2.0, 1.0, 20, 10, true);  // h = 0.1 = R
    c.boundaries.bottom = c.boundaries.top = side(BcType::no_slip);
    c.body_force = {8.0, 0};
    c.particles.list = {disk(1.03, 0.31, 0.1)};
    c.particles.collocation_points = m;
    c.particles.collocation_retraction = 0.0;
    const auto s = solve(c);
    v.push_back({s.particles.u[0], s.particles.v[0], s.particles.omega[0],
                 static_cast<double>(s.totals.dropped_points_max)});
    std::printf("M = %d: U = %.6f, V = %.2e, omega = %.6f, dropped %d\n", m, v.back()[0], v.back()[1],
                v.back()[2], s.totals.dropped_points_max);
  }
  EXPECT_EQ(v[0][3], 0);  // 16 points on R = h: independent, nothing dropped
  EXPECT_GT(v[1][3], 0);
  EXPECT_GT(v[2][3], 32);
  for (int k : {1, 2}) {
    EXPECT_NEAR(v[k][0], v[0][0], 0.02 * std::abs(v[0][0]));
    EXPECT_NEAR(v[k][2], v[0][2], 0.05 * std::abs(v[0][2]));
    EXPECT_LT(std::abs(v[k][1]), 0.05 * std::abs(v[0][0]));
  }
}
