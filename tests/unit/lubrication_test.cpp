// Lubrication of unresolved gaps (src/stokes/Lubrication.*) on its own and as assembled into the
// rings' rows of the Stokes system: the contribution is symmetric positive semi-definite, gives no
// load in a rigid motion of the bodies (momentum conserved) and none to a ring moving with its wall,
// is continuous at the cutoff, is absent at dry walls and beyond the cutoff, and takes the local
// viscosity.
#include "stokes/Lubrication.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <numbers>

#include "../common/ring_util.h"
#include "../common/test_util.h"
#include "stokes/RigidRings.h"
#include "stokes/StokesSystem.h"

using namespace moldfill;
using stokes::BcType;

using test::add_ring;

namespace {

using std::numbers::pi;

// [0, 2] × [0, 1], 20 × 10 elements; bottom and top as given, sides no-slip
struct LubricationBox {
  mesh::Grid grid{20, 10, 2.0, 1.0};
  stokes::VelocityConstraints bc;
  explicit LubricationBox(stokes::SideBc bottom = test::side(BcType::no_slip),
                          stokes::SideBc top = test::side(BcType::no_slip)) {
    stokes::Boundaries b;
    b.bottom = std::move(bottom), b.top = std::move(top);
    b.left = b.right = test::side(BcType::no_slip);
    bc = stokes::make_constraints(grid, b, stokes::DryWalls::traction_free, {});
  }
  std::vector<double> eta(double v = 1) const {
    return std::vector<double>(stokes::n_quad * grid.n_elements(), v);
  }
};

// The symmetric matrix of a system's extra entries (each (i, j), i ≠ j, stands for both triangles).
std::map<std::pair<int, int>, double> extras(const linalg::SystemView& s) {
  std::map<std::pair<int, int>, double> m;
  for (std::size_t k = 0; k < s.extra_i.size(); ++k) {
    const int i = s.extra_i[k], j = s.extra_j[k];
    m[{i, j}] += s.extra_v[k];
    if (i != j) m[{j, i}] += s.extra_v[k];
  }
  return m;
}

}  // namespace

TEST(Lubrication, ResistanceIsTheClassicalLeadingTerms) {
  // a wall: a* = a; two equal cylinders: a* = a / 2
  const double a = 0.025, d = 0.01 * a;
  const auto w = stokes::lubrication_resistance(a, 0, d);
  EXPECT_NEAR(w[0], 3 * std::sqrt(2.0) * pi * std::pow(100.0, 1.5), 1e-9 * w[0]);
  EXPECT_NEAR(w[1], std::sqrt(2.0) * pi * 10, 1e-12 * w[1]);
  EXPECT_EQ(w[1], w[2]);
  const auto p = stokes::lubrication_resistance(a, a, d);
  EXPECT_NEAR(p[0], 3 * std::sqrt(2.0) * pi * std::pow(50.0, 1.5), 1e-9 * p[0]);
  EXPECT_NEAR(p[1], std::sqrt(2.0) * pi * std::sqrt(50.0), 1e-12 * p[1]);
}

TEST(Lubrication, ContinuousAtTheCutoffAndPositiveBelow) {
  for (const double a2 : {0.0, 0.025, 0.05}) {
    const double a1 = 0.025, cutoff = 0.5, dc = cutoff * (a2 > 0 ? std::min(a1, a2) : a1);
    const auto r_dc = stokes::lubrication_resistance(a1, a2, dc);
    const auto above = stokes::lubrication_resistance_below(a1, a2, dc * (1 + 1e-9), cutoff);
    const auto at = stokes::lubrication_resistance_below(a1, a2, dc, cutoff);
    const auto just = stokes::lubrication_resistance_below(a1, a2, dc * (1 - 1e-6), cutoff);
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(above[m], 0.0);
      EXPECT_EQ(at[m], 0.0);
      // r(δ) − r(δ_c) ≈ −r'(δ_c) δ_c 1e-6 = (3/2 or 1/2) r(δ_c) 1e-6: continuous, and positive
      const double slope = m == 0 ? 1.5 : 0.5;
      EXPECT_GT(just[m], 0.0);
      EXPECT_NEAR(just[m], slope * r_dc[m] * 1e-6, 1e-3 * slope * r_dc[m] * 1e-6) << "mode " << m;
    }
    double prev[3] = {0, 0, 0};
    for (double f = 0.95; f > 1e-4; f *= 0.7) {  // grows as the gap closes, finite at an overlap
      const auto r = stokes::lubrication_resistance_below(a1, a2, f * dc, cutoff);
      for (int m = 0; m < 3; ++m) EXPECT_GT(r[m], prev[m]), prev[m] = r[m];
    }
    const auto overlap = stokes::lubrication_resistance_below(a1, a2, -0.1 * a1, cutoff);
    const auto floor = stokes::lubrication_resistance_below(
        a1, a2, stokes::lubrication_min_gap_fraction * (a2 > 0 ? std::min(a1, a2) : a1), cutoff);
    for (int m = 0; m < 3; ++m) EXPECT_EQ(overlap[m], floor[m]);
  }
}

// The assembled contribution: the difference of the rings' rows with and without lubrication, for
// three free rings in a row (two gaps), is Σ Gᵀ diag(r) G: symmetric PSD, zero on the rigid motions.
TEST(Lubrication, AssembledContributionIsSymmetricPsdAndConservesMomentum) {
  LubricationBox box(test::side(BcType::traction_free), test::side(BcType::traction_free));
  stokes::RigidRings rr;
  const double R = 0.12;
  add_ring(rr, 0.7, 0.45, R, 16, true);
  add_ring(rr, 0.7 + 2 * R + 0.02, 0.47, R, 16, true);                      // gap 0.02 to ring 0
  add_ring(rr, 0.7 + 2 * R + 0.02 + 0.18, 0.47 + 0.18, 0.9 * R, 16, true);  // a smaller one, oblique
  stokes::drop_redundant_points(box.grid, box.bc, rr);
  const auto eta = box.eta(2.5);
  rr.lubrication = stokes::lubrication_links(box.grid, box.bc, rr, 0.5, eta);
  ASSERT_EQ(rr.lubrication.size(), 2u);  // the two gaps, no wall (traction-free)
  for (const auto& l : rr.lubrication) EXPECT_EQ(l.viscosity, 2.5);
  stokes::StokesSystem sys(box.grid, linalg::Backend::mumps);
  const stokes::FlowProblem problem{.bc = box.bc, .rings = &rr};
  const auto with = extras(sys.assemble(eta, problem));
  const int n_total = sys.assembled().n;
  const std::vector<double> rhs_with = sys.assembled_rhs();
  stokes::RigidRings plain = rr;
  plain.lubrication.clear();
  const stokes::FlowProblem problem0{.bc = box.bc, .rings = &plain};
  auto without = extras(sys.assemble(eta, problem0));
  EXPECT_EQ(sys.assembled_rhs(), rhs_with) << "free rings and no walls: nothing on the right-hand side";
  const int nr = 3, r0 = n_total - 3 * nr;  // the rings' (U, V, ω) are the last unknowns
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3 * nr, 3 * nr);
  for (const auto& [ij, v] : with) {
    const double d = v - without[ij];
    if (d == 0) continue;
    ASSERT_GE(ij.first, r0) << "lubrication outside the rings' rows";
    ASSERT_GE(ij.second, r0) << "lubrication outside the rings' rows";
    D(ij.first - r0, ij.second - r0) = d;
  }
  const double scale = D.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0);
  EXPECT_LT((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(D);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * scale) << eig.eigenvalues().transpose();
  // rank 3 per gap (squeeze, shear, rolling), 9 − 6 = 3 rigid motions left
  int positive = 0;
  for (int k = 0; k < 3 * nr; ++k) positive += eig.eigenvalues()(k) > 1e-9 * scale;
  EXPECT_EQ(positive, 6);
  // rigid motions of the three bodies: no load (the forces and torques about any point sum to zero)
  for (int mode = 0; mode < 3; ++mode) {
    Eigen::VectorXd v(3 * nr);
    for (int i = 0; i < nr; ++i) {
      const auto& p = rr.points[rr.rings[i].first_point];
      const double x = p.x - p.rx, y = p.y - p.ry;
      const std::array<double, 3> m = mode == 0   ? std::array<double, 3>{1, 0, 0}
                                      : mode == 1 ? std::array<double, 3>{0, 1, 0}
                                                  : std::array<double, 3>{-(y - 0.3), x - 1.1, 1};
      for (int c = 0; c < 3; ++c) v(3 * i + c) = m[c];
    }
    EXPECT_LT((D * v).cwiseAbs().maxCoeff(), 1e-12 * scale * v.cwiseAbs().maxCoeff()) << "mode " << mode;
  }
  // any motion: the loads −D v conserve momentum (Σ F = 0, Σ (T + X × F) = 0)
  Eigen::VectorXd v(3 * nr);
  for (int k = 0; k < 3 * nr; ++k) v(k) = std::sin(1.0 + 2.3 * k);
  const Eigen::VectorXd f = -D * v;
  double fx = 0, fy = 0, t = 0;
  for (int i = 0; i < nr; ++i) {
    const auto& p = rr.points[rr.rings[i].first_point];
    fx += f(3 * i), fy += f(3 * i + 1);
    t += f(3 * i + 2) + (p.x - p.rx) * f(3 * i + 1) - (p.y - p.ry) * f(3 * i);
  }
  EXPECT_LT(std::abs(fx) + std::abs(fy) + std::abs(t), 1e-12 * f.cwiseAbs().maxCoeff());
  // and it is the formula's: the squeeze mode of the first gap carries η (r_n(δ) − r_n(δ_c))
  const auto& l = rr.lubrication[0];
  const auto r = stokes::lubrication_resistance_below(R, R, l.gap, 0.5);
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(3 * nr);
  const std::array<double, 2> n{l.G[0][3], l.G[0][4]};
  sq(0) = -n[0], sq(1) = -n[1];  // ring 0 leaves ring 1 (which stays) at 1
  EXPECT_NEAR(sq.dot(D * sq), 2.5 * r[0], 1e-10 * r[0]);
}

// A ring next to a wall that moves: no load when the ring moves with the wall; dry or open walls
// (traction-free) give no link; the link is relative to the nearest wall node's velocity.
TEST(Lubrication, RelativeToTheWallsOwnVelocityAndNoneOnDryWalls) {
  const double R = 0.1, gap = 0.02;
  {
    LubricationBox box(test::side(BcType::velocity, {0.7, 0}), test::side(BcType::traction_free));
    stokes::RigidRings rr;
    add_ring(rr, 1.0, R + gap, R, 16, false, {0.7, 0, 0});
    add_ring(rr, 1.0, 1 - R - gap, R, 16, false, {0.7, 0, 0});  // next to the traction-free top
    const auto links = stokes::lubrication_links(box.grid, box.bc, rr, 0.5, box.eta());
    ASSERT_EQ(links.size(), 1u);
    EXPECT_EQ(links[0].a, 0);
    EXPECT_EQ(links[0].b, -1);
    EXPECT_NEAR(links[0].gap, gap, 1e-15);
    EXPECT_EQ(links[0].wall_velocity, (std::array<double, 3>{0.7, 0, 0}));
    rr.lubrication = links;
    const auto load = stokes::lubrication_loads(rr);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(load[0][c], 0.0, 1e-12) << c;
    // moving toward the wall at 1: pushed back by r_n; sliding at 1 relative to it: −2 r_t
    rr.rings[0].velocity = {0.7, -1, 0};
    const auto r = stokes::lubrication_resistance_below(R, 0, gap, 0.5);
    EXPECT_NEAR(stokes::lubrication_loads(rr)[0][1], r[0], 1e-12 * r[0]);
    rr.rings[0].velocity = {1.7, 0, 0};
    const auto slide = stokes::lubrication_loads(rr)[0];
    EXPECT_NEAR(slide[0], -(r[1] + r[2]), 1e-12 * r[1]);
    EXPECT_NEAR(slide[2], 0.0, 1e-12 * r[1]);  // no torque from sliding at the leading order
    rr.rings[0].velocity = {0.7, 0, 1};
    const auto spin = stokes::lubrication_loads(rr)[0];
    EXPECT_NEAR(spin[2], -R * R * (r[1] + r[2]), 1e-12 * r[1]);
    EXPECT_NEAR(spin[0], 0.0, 1e-12 * r[1]);
  }
  {  // a dry mold wall (traction-free, as a filling's before the front) and a free-slip one: none
    LubricationBox box(test::side(BcType::traction_free), test::side(BcType::no_slip));
    stokes::RigidRings rr;
    add_ring(rr, 1.0, R + gap, R, 16, true);
    EXPECT_TRUE(stokes::lubrication_links(box.grid, box.bc, rr, 0.5, box.eta()).empty());
    stokes::Boundaries b;
    b.bottom = test::side(BcType::wetting), b.top = b.left = b.right = test::side(BcType::no_slip);
    const auto slip = stokes::make_constraints(box.grid, b, stokes::DryWalls::free_slip, {});
    EXPECT_TRUE(stokes::lubrication_links(box.grid, slip, rr, 0.5, box.eta()).empty());
    std::vector<char> wetted(box.grid.n_q2_nodes(), 1);
    const auto wet = stokes::make_constraints(box.grid, b, stokes::DryWalls::free_slip, wetted);
    EXPECT_EQ(stokes::lubrication_links(box.grid, wet, rr, 0.5, box.eta()).size(), 1u);
  }
}

TEST(Lubrication, OnlyBelowTheCutoffWithTheLocalViscosity) {
  LubricationBox box;
  const double R = 0.1, cutoff = 0.5;
  for (const double f : {1 + 1e-9, 1 - 1e-9, 0.5}) {
    stokes::RigidRings rr;
    add_ring(rr, 0.6, 0.5, R, 16, true);
    add_ring(rr, 0.6 + 2 * R + f * cutoff * R, 0.5, R, 16, true);
    add_ring(rr, 1.6, R + f * cutoff * R, R, 16, true);
    // η* 4 in the element of the wall gap's midpoint, 1 elsewhere
    auto eta = box.eta(1.0);
    const auto loc = box.grid.locate(1.6, 0.5 * f * cutoff * R);
    for (int q = 0; q < stokes::n_quad; ++q) eta[stokes::n_quad * box.grid.element(loc.i, loc.j) + q] = 4;
    const auto links = stokes::lubrication_links(box.grid, box.bc, rr, cutoff, eta);
    if (f > 1) {
      EXPECT_TRUE(links.empty());
      continue;
    }
    ASSERT_EQ(links.size(), 2u);
    EXPECT_EQ(links[0].b, 1);
    EXPECT_EQ(links[0].viscosity, 1.0);
    EXPECT_EQ(links[1].b, -1);
    EXPECT_EQ(links[1].viscosity, 4.0);
    const auto r = stokes::lubrication_resistance_below(R, 0, f * cutoff * R, cutoff);
    EXPECT_NEAR(links[1].r[0], 4 * r[0], 1e-12 * r[0]);
    if (f < 1 - 1e-6)
      EXPECT_GT(links[0].r[0], 0);
    else
      EXPECT_LT(links[0].r[0], 1e-6 * stokes::lubrication_resistance(R, R, cutoff * R)[0]);
  }
}
