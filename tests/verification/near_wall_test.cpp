// Particles next to a no-slip wall and next to each other on the paper cases' numerics (graded rows
// 0.005 at the walls growing to the paper's 0.025 in the core, h_x = 0.025, 8 collocation points
// retracted by the default α, lubrication below 0.15 R; docs/decisions.md "The paper cases'
// numerics"), against the body-fitted references of tests/reference/bodyfitted/references.json
// (FreeFem++ Taylor–Hood P2/P1 on meshes refined to the disk, three levels; README.md there): a
// free disk of R = 0.025 in the periodic Couette cell [0, 1]² (bottom at rest, top at (1, 0)) at
// gaps 0.5, 0.25 and 0.1 R from the bottom wall, a free pair on the compressional axis, and 30
// free disks (the suspension's wall-stress increment). The references do not depend on x (periodic
// cell); each configuration is solved at 8 or 4 positions along one element and the mean error is held,
// since a particle crossing elements sees that mean: the spread over the positions is printed.
// Each check is also run on the paper's own numerics (uniform 40 × 40, 16 points, no retraction,
// no lubrication; at 1 or 2 positions), where it must fail: this shows the test can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/test_util.h"
#include "particles/geometry.h"
#include "sim/Simulation.h"
#include "stokes/Solution.h"

using namespace moldfill;
using nlohmann::json;
using stokes::BcType;
using test::disk;
using test::side;

namespace {

const json& refs() {
  static const json j = [] {
    std::ifstream in(std::string(MOLDFILL_SOURCE_DIR) + "/tests/reference/bodyfitted/references.json");
    return json::parse(in);
  }();
  return j;
}
double val(const json& q) { return q.at("value").get<double>(); }

struct Numerics {
  const char* name;
  int ny;
  double wall_cell;  // 0: uniform rows
  int points;
  std::optional<double> alpha;  // nullopt: the default
  bool lubrication;
};
constexpr int kNx = 40;  // h_x = 0.025 = R: the paper's
const Numerics kNew{
    "new (40 x 82 graded, 8 points, default alpha, lubrication 0.15)", 82, 0.005, 8, {}, true};
const Numerics kPaper{"paper (40 x 40, 16 points, alpha 0, no lubrication)", 40, 0, 16, 0.0, false};
constexpr int kShifts = 4;      // positions along an element: pair and suspension
constexpr int kDiskShifts = 8;  // the single disk (its errors at 0.25 R lie within 1 % of the bound)

struct Disk {
  double x, y;
};

/// The steady free motions (U, V, ω of each disk) and ∫ γ̇² of the sheared cell.
struct Motion {
  std::vector<double> u, v, omega;
  double strain_energy = 0;
};

sim::Case cell(const Numerics& n, const std::vector<Disk>& disks) {
  sim::Case c;
  c.name = "near-wall";
  c.length = 1, c.height = 1, c.nx = kNx, c.ny = n.ny, c.periodic_x = true;
  if (n.wall_cell > 0) c.wall_cell = n.wall_cell;
  c.fluid = rheology::Newtonian{1.0};
  c.boundaries.bottom = side(BcType::no_slip);
  c.boundaries.top = side(BcType::velocity, {1, 0});
  c.particles.given = true;
  c.particles.radius = 0.025;
  c.particles.collocation_points = n.points;
  c.particles.collocation_retraction = n.alpha;
  c.particles.lubrication = {n.lubrication, 0.15};
  for (const Disk& d : disks) c.particles.list.push_back(disk(d.x, d.y, 0.025));
  c.time.end = 0;
  c.output.fields = c.output.figures = false;
  return c;
}

Motion solve(const Numerics& n, const std::vector<Disk>& disks) {
  sim::Simulation s(cell(n, disks));
  s.run({});
  const auto& P = s.state().particles;
  return {P.u, P.v, P.omega, stokes::strain_rate_energy(s.grid(), s.state().flow)};
}

/// Mean, least and largest of the relative error (%) of one quantity over the shifts.
struct Err {
  int n = kShifts;
  double mean = 0, lo = 1e300, hi = -1e300;
  void add(double e) { mean += e / n, lo = std::min(lo, e), hi = std::max(hi, e); }
};
double pct(double v, double ref) { return 100 * (v - ref) / ref; }

struct DiskErrors {
  Err u, omega;
};
DiskErrors free_disk(const Numerics& n, const json& c, int shifts) {
  DiskErrors e{{shifts}, {shifts}};
  for (int k = 0; k < shifts; ++k) {
    const Motion m = solve(n, {{c.at("x").get<double>() + k * (1.0 / kNx) / shifts, c.at("y")}});
    e.u.add(pct(m.u[0], val(c.at("U")))), e.omega.add(pct(m.omega[0], val(c.at("omega"))));
  }
  return e;
}

const json& wall_case(double gap_over_r) {
  for (const json& c : refs().at("single_disk_wall"))
    if (std::abs(c.at("gap_over_R").get<double>() - gap_over_r) < 1e-12) return c;
  throw std::runtime_error("no reference at this gap");
}

}  // namespace

// A free disk at gaps 0.5 R and 0.25 R: U and ω within 5 % (mean over the positions). Measured (8
// positions, bench/near_wall --shifts 8): U +1.5 % [0.5, 3.4], ω −3.5 % [−8.1, −1.2] at 0.5 R;
// U +4.5 % [1.0, 7.4], ω +3.6 % [−8.9, 10.8] at 0.25 R. The paper's numerics: U −29 / −69 %,
// ω −76 / −51 % (the disk locked to the wall row). At 0.1 R (below what the rows resolve, where
// the lubrication acts): U −1.8 %, ω +8.4 % (without lubrication +22 / +36 %), held within 15 %.
TEST(NearWall, FreeDiskNextToTheWallOnThePaperCasesNumerics) {
  for (const double gap : {0.5, 0.25, 0.1}) {
    const DiskErrors e = free_disk(kNew, wall_case(gap), kDiskShifts),
                     p = free_disk(kPaper, wall_case(gap), 2);
    std::printf(
        "gap %.2g R: U %+.1f %% [%+.1f, %+.1f], omega %+.1f %% [%+.1f, %+.1f]; paper's numerics U %+.1f %%, "
        "omega %+.1f %%\n",
        gap, e.u.mean, e.u.lo, e.u.hi, e.omega.mean, e.omega.lo, e.omega.hi, p.u.mean, p.omega.mean);
    const double bound = gap > 0.2 ? 5.0 : 15.0;
    EXPECT_LT(std::abs(e.u.mean), bound) << "gap " << gap;
    EXPECT_LT(std::abs(e.omega.mean), bound) << "gap " << gap;
    EXPECT_GT(std::max(std::abs(p.u.mean), std::abs(p.omega.mean)), 2 * bound) << "gap " << gap;
  }
}

// A free pair on the compressional axis of the shear, gaps 0.5, 0.25, 0.1 R: the relative motion
// across the line of centres within 3 %, and along it (the approach) within 10 % at 0.5 R and
// never faster than the reference by more than 10 % or slower by more than a half (rings that share
// elements still lock each other somewhat: the approach is −23 % at 0.25 R and −27 % at 0.1 R,
// where the lubrication holds them apart). The paper's numerics: approach −84 / −88 / −74 %.
TEST(NearWall, FreePairInShearOnThePaperCasesNumerics) {
  for (const json& c : refs().at("pair_compressional")) {
    const auto& d = c.at("disks");
    const double along_ref = val(c.at("rel_along")), across_ref = val(c.at("rel_across"));
    auto errors = [&](const Numerics& n, int shifts) {
      Err along{shifts}, across{shifts};
      for (int k = 0; k < shifts; ++k) {
        const double dx = k * (1.0 / kNx) / shifts;
        const Motion m =
            solve(n, {{d[0][0].get<double>() + dx, d[0][1]}, {d[1][0].get<double>() + dx, d[1][1]}});
        const double du = m.u[1] - m.u[0], dv = m.v[1] - m.v[0];
        along.add(pct((du - dv) / std::sqrt(2.0), along_ref)),
            across.add(pct((du + dv) / std::sqrt(2.0), across_ref));
      }
      return std::pair{along, across};
    };
    const double gap = c.at("gap_over_R");
    const auto [along, across] = errors(kNew, kShifts);
    const auto [paper_along, paper_across] = errors(kPaper, 2);
    std::printf(
        "pair gap %.2g R: along %+.1f %% [%+.1f, %+.1f], across %+.1f %%; paper's numerics along %+.1f %%\n",
        gap, along.mean, along.lo, along.hi, across.mean, paper_along.mean);
    EXPECT_LT(std::abs(across.mean), 3.0) << "gap " << gap;
    EXPECT_LT(along.mean, 10.0) << "gap " << gap;
    EXPECT_GT(along.mean, gap > 0.4 ? -10.0 : -50.0) << "gap " << gap;
    EXPECT_LT(paper_along.mean, -50.0) << "gap " << gap;
  }
}

// 30 free disks in the sheared cell (area fraction 5.9 %): the increment of the wall stress τ − 1
// (τ = ∫ γ̇² dx for viscosity 1 and wall speed 1: free rings do no work) within 3 % of the
// body-fitted one. Measured: +3.0 % [2.3, 3.9] over 8 positions; the paper's numerics +41.7 %.
TEST(NearWall, ManyDisksWallStressIncrementOnThePaperCasesNumerics) {
  const json& c = refs().at("many_disks");
  const double ref = val(c.at("wall_stress_increment"));
  auto error = [&](const Numerics& n, int shifts) {
    Err e{shifts};
    for (int k = 0; k < shifts; ++k) {
      std::vector<Disk> disks;
      for (const json& d : c.at("disks"))
        disks.push_back({d.at("x").get<double>() + k * (1.0 / kNx) / shifts, d.at("y")});
      e.add(pct(solve(n, disks).strain_energy - 1, ref));
    }
    return e;
  };
  const Err e = error(kNew, kShifts), p = error(kPaper, 1);
  std::printf("30 disks: wall-stress increment %+.2f %% [%+.2f, %+.2f]; paper's numerics %+.1f %%\n", e.mean,
              e.lo, e.hi, p.mean);
  EXPECT_LT(std::abs(e.mean), 3.0);
  EXPECT_GT(p.mean, 6.0);
}

namespace {

// The smallest surface gap of the pair over a run (every step an output) and the steps that
// report an overlap.
struct PairGap : sim::Observer {
  double min_gap = 1e300, last_gap = 0;
  int overlaps = 0;
  void on_output(const sim::State& s) override {
    const auto& P = s.particles;
    last_gap = particles::gap(P.shape(0), P.shape(1), particles::separation(P.centre(0), P.centre(1), 1.0));
    min_gap = std::min(min_gap, last_gap);
  }
  void on_step(const sim::StepStats& st) override { overlaps += st.overlaps; }
};

PairGap pressed_pair(const Numerics& n, double end) {
  const double R = 0.025, d = 2 * R + 0.02 * R, h = d / (2 * std::sqrt(2.0));
  sim::Case c = cell(n, {{0.5 - h, 0.5 + h}, {0.5 + h, 0.5 - h}});  // on the compressional axis
  c.time.dt = 0.025, c.time.end = end;
  c.output.interval = c.time.dt;
  sim::Simulation s(c);
  PairGap w;
  s.run({&w});
  return w;
}

}  // namespace

// Two free disks pressed together on the compressional axis at a gap of 0.02 R, run through the
// turn to a strain of 2 (80 steps of 0.025) on the paper cases' numerics, no repulsion: the
// lubrication (cutoff 0.15 R) holds them apart and they part again. Without it they overlap
// (within a strain of 0.5).
TEST(NearWall, PressedPairDoesNotOverlapOnThePaperCasesNumerics) {
  const PairGap on = pressed_pair(kNew, 2.0);
  Numerics without = kNew;
  without.lubrication = false;
  const PairGap off = pressed_pair(without, 0.5);
  std::printf(
      "pressed pair: smallest gap %.2e R (last %.2e R), overlaps %d; without lubrication %.2e R, %d\n",
      on.min_gap / 0.025, on.last_gap / 0.025, on.overlaps, off.min_gap / 0.025, off.overlaps);
  EXPECT_EQ(on.overlaps, 0);
  EXPECT_GT(on.min_gap, 0.0);
  EXPECT_GT(on.last_gap, on.min_gap);
  EXPECT_GT(off.overlaps, 0);
}
