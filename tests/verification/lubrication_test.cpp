// Lubrication of unresolved gaps (src/stokes/Lubrication.*) in whole solves and runs: the leading
// terms against the body-fitted resistances of tests/reference/bodyfitted (FreeFem++, results/*.txt:
// the resistance matrices K of a disk next to the wall and of the pair, gaps 0.5 R down to 0.01 R),
// a free disk carried by a plug flow between moving walls (lubrication relative to the walls' own
// velocity), a prescribed ring's reported load, and two free disks pressed together on the
// compressional axis of a shear over a long run with a small step: no overlap, without any repulsion.
#include "stokes/Lubrication.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "../common/test_util.h"
#include "sim/Simulation.h"

using namespace moldfill;
using stokes::BcType;
using test::disk;
using test::side;

namespace {

using std::numbers::pi;

const std::filesystem::path kResults =
    std::filesystem::path(MOLDFILL_SOURCE_DIR) / "tests/reference/bodyfitted/results";

/// "key value" lines of a body-fitted result file (README.md there).
std::map<std::string, double> read_result(const std::string& name) {
  std::ifstream in(kResults / name);
  std::map<std::string, double> m;
  std::string k;
  double v = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    if (s >> k >> v) m[k] = v;
  }
  return m;
}

std::string fmt_gap(double g) {
  std::ostringstream s;
  s << g;
  return s.str();
}

sim::Case couette(double R, int nx, int ny) {
  sim::Case c;
  c.name = "lubrication";
  c.length = 1, c.height = 1, c.nx = nx, c.ny = ny, c.periodic_x = true;
  c.fluid = rheology::Newtonian{1.0};
  c.boundaries.bottom = side(BcType::no_slip);
  c.boundaries.top = side(BcType::velocity, {1, 0});
  c.particles.given = true;
  c.particles.radius = R;
  c.time.end = 0;
  c.output.fields = c.output.figures = false;
  return c;
}

}  // namespace

// The resistance of the body-fitted references (level 3, K_ij = load i of unit motion j, so −K is the
// resistance) against the leading terms, gaps 0.1 R down to 0.01 R: for a disk next to the wall
// (R = 0.025) the squeeze (V), sliding (U) and spinning (ω) resistances; for the pair on the
// compressional axis the squeeze, shear (relative translation across), rolling (counter-rotation)
// and co-rotation modes, each with unit relative surface velocity g. The ratio reference / leading
// term must fall toward 1 as the gap closes (until within 0.5 %), and its extrapolation to a zero
// gap from the two smallest (with the order of the next term: ε for the squeeze, whose next term is
// O(ε^{-1/2}); √ε for the others, O(1)) must be 1 within 3 %. Measured (ratio at 0.01 R,
// extrapolated): wall squeeze 1.0099 (0.9994), sliding 0.9995 (0.9986), spin 1.0066 (0.9887); pair
// squeeze 1.0163 (0.9987), shear 1.0669 (1.0033), rolling 1.0235 (0.9800), co-rotation 1.0756
// (0.9900). A coefficient 5 % off fails.
TEST(LubricationRun, LeadingTermsMatchTheBodyFittedResistance) {
  const double a = 0.025, s2p = std::sqrt(2.0) * pi;
  struct Mode {
    const char* name;
    std::vector<double> v;  // the bodies' (U, V, ω), g = 1
    int order;              // 3: squeeze ((a*/δ)^{3/2}), 1: the others ((a*/δ)^{1/2})
    double coefficient;     // of (a*/δ)^{order/2}, with a* = a (wall) or a / 2 (pair)
  };
  auto check = [&](const char* what, const std::string& prefix, const std::vector<double>& gaps, int n,
                   double astar, const std::vector<Mode>& modes) {
    for (const Mode& m : modes) {
      std::vector<double> ratio;
      for (double g : gaps) {
        const auto res = read_result(prefix + fmt_gap(g) + "_L3.txt");
        ASSERT_TRUE(res.count("K_0_0")) << "missing " << prefix << g;
        double q = 0;
        for (int i = 0; i < 3 * n; ++i)
          for (int j = 0; j < 3 * n; ++j)
            q -= m.v[i] * res.at("K_" + std::to_string(i) + "_" + std::to_string(j)) * m.v[j];
        const double lead = m.coefficient * std::pow(astar / (g * a), 0.5 * m.order);
        ratio.push_back(q / lead);
        std::printf("%s %-11s gap %5.3g R: reference / leading term %.4f\n", what, m.name, g, q / lead);
      }
      for (std::size_t k = 1; k < ratio.size(); ++k)  // toward 1, until within 0.5 %
        EXPECT_TRUE(std::abs(ratio[k] - 1) < std::abs(ratio[k - 1] - 1) || std::abs(ratio[k] - 1) < 0.005)
            << what << " " << m.name << " gap " << gaps[k] << ": " << ratio[k] << " after " << ratio[k - 1];
      // extrapolation from the two smallest gaps e1 < e2, next term of relative order e or √e
      const std::size_t k = ratio.size() - 1;
      const double e1 = m.order == 3 ? gaps[k] : std::sqrt(gaps[k]),
                   e2 = m.order == 3 ? gaps[k - 1] : std::sqrt(gaps[k - 1]);
      const double zero = (ratio[k] * e2 - ratio[k - 1] * e1) / (e2 - e1);
      std::printf("%s %-11s extrapolated to a zero gap: %.4f\n", what, m.name, zero);
      EXPECT_NEAR(zero, 1.0, 0.03) << what << " " << m.name;
      EXPECT_NEAR(ratio[k], 1.0, m.order == 3 ? 2.5 * gaps[k] : 1.0 * std::sqrt(gaps[k]))
          << what << " " << m.name;
    }
  };
  // the loads of the formula: squeeze r_n, sliding 2 r_t (g_t and g_r both 1), spin 2 r_t a²
  check("wall", "a_gap", {0.1, 0.05, 0.02, 0.01}, 1, a,
        {{"squeeze", {0, 1, 0}, 3, 3 * s2p},
         {"sliding", {1, 0, 0}, 1, 2 * s2p},
         {"spin", {0, 0, 1}, 1, 2 * s2p * a * a}});
  const double r2 = std::sqrt(2.0), n[2] = {1 / r2, -1 / r2}, t[2] = {n[1], -n[0]};
  check("pair", "b_gap", {0.1, 0.05, 0.02, 0.01}, 2, a / 2,
        {{"squeeze", {-n[0] / 2, -n[1] / 2, 0, n[0] / 2, n[1] / 2, 0}, 3, 3 * s2p},
         {"shear", {t[0] / 2, t[1] / 2, 0, -t[0] / 2, -t[1] / 2, 0}, 1, s2p},
         {"rolling", {0, 0, -1 / (2 * a), 0, 0, 1 / (2 * a)}, 1, s2p},
         {"co-rotation", {0, 0, -1 / (2 * a), 0, 0, -1 / (2 * a)}, 1, s2p}});
}

// A free disk in the plug flow between two walls moving at (1, 0): it moves with them, unturned,
// however close to the wall — the lubrication acts on the velocity relative to the wall's.
TEST(LubricationRun, FreeDiskInAPlugFlowMovesWithTheWalls) {
  sim::Case c = couette(0.1, 20, 20);
  c.boundaries.bottom = side(BcType::velocity, {1, 0});
  c.particles.lubrication = {true, 0.5};
  c.particles.list = {disk(0.5, 0.1 + 0.01, 0.1)};  // gap 0.1 R
  sim::Simulation s(c);
  s.run({});
  const auto& P = s.state().particles;
  EXPECT_NEAR(P.u[0], 1.0, 1e-9);
  EXPECT_NEAR(P.v[0], 0.0, 1e-9);
  EXPECT_NEAR(P.omega[0], 0.0, 1e-9);
}

// A prescribed ring towed toward the wall: its reported load is that without lubrication plus the
// lubrication force (the flow is the same: a prescribed ring's rows do not change); a free ring's
// reported load stays zero while the lubrication slows it.
TEST(LubricationRun, PrescribedRingLoadIncludesTheLubrication) {
  const double R = 0.1, gap = 0.02;
  auto run = [&](bool lubricated, bool prescribed) {
    sim::Case c = couette(R, 20, 20);
    c.particles.lubrication = {lubricated, 0.5};
    sim::ParticleSpec p = disk(0.3, R + gap, R);
    if (prescribed) {
      p.motion = sim::Motion::prescribed;
      p.velocity = {0.5, -1};
      p.omega = 2;
    }
    c.particles.list = {p};
    sim::Simulation s(c);
    s.run({});
    return s.state().particles;
  };
  const auto off = run(false, true), on = run(true, true);
  const auto r = stokes::lubrication_resistance_below(R, 0, gap, 0.5);
  // n = (0, −1), t = (−1, 0): F_y = r_n (toward the wall at 1), F_x = −2 r_t U, T = −2 r_t R² ω
  EXPECT_NEAR(on.fy[0] - off.fy[0], r[0], 1e-9 * r[0]);
  EXPECT_NEAR(on.fx[0] - off.fx[0], -0.5 * (r[1] + r[2]), 1e-9 * r[0]);
  EXPECT_NEAR(on.torque[0] - off.torque[0], -2 * R * R * (r[1] + r[2]), 1e-9 * r[0]);
  EXPECT_GT(std::abs(on.fy[0] - off.fy[0]), 1e-2 * std::abs(off.fy[0]));
  const auto free_off = run(false, false), free_on = run(true, false);
  EXPECT_EQ(free_on.fx[0], 0.0);
  EXPECT_EQ(free_on.fy[0], 0.0);
  EXPECT_EQ(free_on.torque[0], 0.0);
  EXPECT_LT(std::abs(free_on.u[0]), 0.99 * std::abs(free_off.u[0]));
  EXPECT_LT(std::abs(free_on.omega[0]), 0.99 * std::abs(free_off.omega[0]));
}

namespace {

// The smallest surface gap of a pair over a run (every step is an output step).
struct GapWatch : sim::Observer {
  double min_gap = 1e300, last_gap = 0, last_t = 0;
  int overlaps = 0;
  void on_output(const sim::State& s) override {
    const auto& P = s.particles;
    const auto sep = particles::separation(P.centre(0), P.centre(1), 1.0);
    last_gap = particles::gap(P.shape(0), P.shape(1), sep);
    last_t = s.t;
    min_gap = std::min(min_gap, last_gap);
  }
  void on_step(const sim::StepStats& st) override { overlaps += st.overlaps; }
};

GapWatch pressed_pair(bool lubricated, double R, int n, double gap0, double dt, double end) {
  sim::Case c = couette(R, n, n);
  c.particles.lubrication = {lubricated, 0.5};
  const double d = 2 * R + gap0, s = d / (2 * std::sqrt(2.0));
  c.particles.list = {disk(0.5 - s, 0.5 + s, R), disk(0.5 + s, 0.5 - s, R)};  // on the compressional axis
  c.time.dt = dt, c.time.end = end;
  c.output.interval = dt;
  sim::Simulation sim(c);
  GapWatch w;
  sim.run({&w});
  return w;
}

}  // namespace

// Two free disks (R = 2 h, 16 points) on the compressional axis of a shear at a gap of 0.02 R are
// pressed together, then turned and drawn apart by the extensional axis: 400 steps of 0.01 to a
// strain of 4. Without lubrication they overlap (measured: in 134 of the steps, by up to 1.5e-2 R);
// with it the gap stays open, its smallest value near the start (1.6e-2 R), without any repulsion.
TEST(LubricationRun, FreePairPressedInShearDoesNotOverlap) {
  const double R = 0.1;
  const GapWatch w = pressed_pair(true, R, 20, 0.02 * R, 0.01, 4);
  std::printf("smallest gap %.3e R, %.3e R at t = %g, overlaps %d\n", w.min_gap / R, w.last_gap / R, w.last_t,
              w.overlaps);
  EXPECT_EQ(w.overlaps, 0);
  EXPECT_GT(w.min_gap, 0.01 * R);
  EXPECT_NEAR(w.last_t, 4.0, 1e-9);
  EXPECT_GT(w.last_gap, w.min_gap);  // drawn apart again
}
