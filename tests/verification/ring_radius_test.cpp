// The ring's hydrodynamic radius (particles.collocation_retraction, docs/method.md "Ring radius",
// docs/decisions.md): the torque on a disk turned at a prescribed ω and the drag of a towed disk
// against the body-fitted references of tests/reference/bodyfitted (FreeFem++ Taylor–Hood P2/P1,
// problem (c): a disk of R = 0.025 at the centre of the periodic cell [0, 1]², both walls at rest).
// The ring acts on the flow through the elements its points lie in, so its torque depends on where
// its centre sits in an element: every check takes the centre at the grid node (0.5, 0.5) and at
// offsets drawn in one element from a fixed seed (those of bench/ring_radius), and compares the
// mean (the hydrodynamic radius) and every single position.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "../common/test_util.h"
#include "particles/retraction.h"
#include "sim/Simulation.h"

using namespace moldfill;
using stokes::BcType;

namespace {

const std::string kDir = std::string(MOLDFILL_SOURCE_DIR) + "/tests/reference/bodyfitted/";
constexpr double kR = 0.025;

/// The converged torque of reference (c) (references.json: rotating_disk.torque).
double reference_torque() {
  std::ifstream in(kDir + "references.json");
  const auto j = nlohmann::json::parse(in);
  return j.at("rotating_disk").at("torque").at("value").get<double>();
}

/// A value of a "key value" results file of the references (results/c_L3.txt: the finest level).
double reference_value(const std::string& file, const std::string& key) {
  std::ifstream in(kDir + "results/" + file);
  std::string k;
  double v = 0;
  while (in >> k) {
    if (k == key && in >> v) return v;
    in.ignore(1 << 20, '\n');
  }
  ADD_FAILURE() << key << " not found in " << file;
  return 0;
}

struct Load {
  double fx = 0, torque = 0;
  int points = 0;
};

/// One steady solve of the cell with nx = ny = n: the disk at (x, y) turned at ω = 1 or towed at
/// (1, 0); alpha: particles.collocation_retraction (nullopt: the default).
Load solve(int n, double x, double y, bool tow, std::optional<double> alpha) {
  sim::Case c;
  c.name = "ring-radius";
  c.length = c.height = 1, c.nx = c.ny = n, c.periodic_x = true;
  c.fluid = rheology::Newtonian{1.0};
  c.time.end = 0;
  c.output.fields = c.output.figures = false;
  c.boundaries.bottom = c.boundaries.top = test::side(BcType::no_slip);
  c.particles.given = true;
  c.particles.radius = kR;
  c.particles.collocation_retraction = alpha;
  auto p = test::disk(x, y, kR);
  p.motion = sim::Motion::prescribed;
  p.velocity = {tow ? 1.0 : 0.0, 0};
  p.omega = tow ? 0.0 : 1.0;
  c.particles.list = {p};
  sim::Simulation s(c);
  s.run({});
  const auto& P = s.state().particles;
  return {P.fx[0], P.torque[0], P.n_points[0]};
}

/// The centres: the node (0.5, 0.5) and `extra` offsets in [0, h)² from a fixed seed.
std::vector<std::array<double, 2>> centres(int n, int extra) {
  const double h = 1.0 / n;
  std::vector<std::array<double, 2>> c{{0.5, 0.5}};
  std::mt19937_64 rng(18);
  for (int k = 0; k < extra; ++k) {
    const double a = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double b = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    c.push_back({0.5 + a * h, 0.5 + b * h});
  }
  return c;
}

struct Errors {
  double mean = 0, worst = 0;  // relative errors: of the mean, and the largest in magnitude
  int points = 0;              // M
};

Errors errors(int n, int extra, bool tow, std::optional<double> alpha, double ref) {
  Errors e;
  std::vector<double> v;
  for (const auto& x : centres(n, extra)) {
    const Load l = solve(n, x[0], x[1], tow, alpha);
    e.points = l.points;
    const double r = ((tow ? l.fx : l.torque) - ref) / ref;
    v.push_back(r);
    if (std::abs(r) > std::abs(e.worst)) e.worst = r;
  }
  for (double r : v) e.mean += r / static_cast<double>(v.size());
  return e;
}

void expect_torque(int n, int extra, double mean_bound, double worst_bound, double old_mean_above) {
  const double ref = reference_torque();
  const Errors now = errors(n, extra, false, std::nullopt, ref);
  const Errors old = errors(n, extra, false, 0.0, ref);
  std::printf(
      "R/h_x = %g, M = %d, alpha = %.4f: torque error mean %+.2f %%, worst %+.2f %%; alpha = 0: "
      "mean %+.2f %%, worst %+.2f %%\n",
      kR * n, now.points, particles::default_collocation_retraction(kR * n, now.points), 100 * now.mean,
      100 * now.worst, 100 * old.mean, 100 * old.worst);
  EXPECT_LT(std::abs(now.mean), mean_bound);
  EXPECT_LT(std::abs(now.worst), worst_bound);
  EXPECT_GT(old.mean, old_mean_above);  // the bare ring (explicit 0) is the over-resisted one of before
}

}  // namespace

// R = h_x (mesh 40 × 40, the default M = 8): the mean over the centres within 2 % of the body-fitted
// torque (the bare ring: +13.5 %, +11.3 % at the node), every centre within 4 % (the spread of the
// position within an element, ±2.3 %, docs/decisions.md).
TEST(RingRadius, TorqueOfATurnedDiskAtROneElement) { expect_torque(40, 8, 0.02, 0.04, 0.10); }

// R = 2 h_x (mesh 80 × 80, M = 16), the node and four offsets: the same bounds (the bare ring: +6.7 %).
TEST(RingRadius, TorqueOfATurnedDiskAtRTwoElements) { expect_torque(80, 4, 0.02, 0.04, 0.05); }

// The drag of a disk towed at (1, 0) depends on the radius only logarithmically; the retraction
// must not make it worse: the reference is the same cell's K_0_0 (results/c_L3.txt, −2.83310; the
// finer levels differ by 1e-5 relative). R = h_x, M = 8: mean and worst error at most those of the
// bare ring (+1.8 % / +2.0 %), and within 1 %.
TEST(RingRadius, DragOfATowedDiskIsNoWorse) {
  const double ref = reference_value("c_L3.txt", "K_0_0");
  const Errors now = errors(40, 8, true, std::nullopt, ref);
  const Errors old = errors(40, 8, true, 0.0, ref);
  std::printf(
      "towed, R/h_x = 1: drag error mean %+.2f %%, worst %+.2f %%; alpha = 0: mean %+.2f %%, worst %+.2f "
      "%%\n",
      100 * now.mean, 100 * now.worst, 100 * old.mean, 100 * old.worst);
  EXPECT_LE(std::abs(now.mean), std::abs(old.mean));
  EXPECT_LE(std::abs(now.worst), std::abs(old.worst));
  EXPECT_LT(std::abs(now.mean), 0.01);
  EXPECT_LT(std::abs(now.worst), 0.01);
}

// The default α: the measured table of docs/decisions.md, in its range and bounded so that the points
// stay inside the disk; an explicit 0 gives the points at R.
TEST(RingRadius, DefaultRetractionIsTheMeasuredTable) {
  EXPECT_NEAR(particles::default_collocation_retraction(1.0, 8), 0.07, 0.01);  // R = h, default M
  for (double ratio : {0.1, 0.5, 1.0, 1.3, 2.0, 2.5, 3.0, 4.0, 8.0})
    for (int m : {3, 4, 8, 16, 24, 32, 64, 200}) {
      const double a = particles::default_collocation_retraction(ratio, m);
      EXPECT_TRUE(std::isfinite(a));
      EXPECT_LE(std::abs(a), 0.5 * ratio) << ratio << " " << m;  // inset at most R / 2
      EXPECT_LT(std::abs(a), 0.2) << ratio << " " << m;
    }
  EXPECT_EQ(particles::collocation_inset(0.0, kR, 0.025, 8), 0.0);
  EXPECT_EQ(particles::collocation_inset(0.25, kR, 0.02, 8), 0.005);
}
