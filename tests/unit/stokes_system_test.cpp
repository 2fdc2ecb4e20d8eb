// The Stokes system (src/stokes/StokesSystem.*) on its own: dof counts, the null modes of the
// assembled operator (rigid motions for the viscous block, the constant pressure of a closed
// cavity), the assembled (symmetric, upper-triangle) matrix against the matrix-free residual of
// the frozen Picard iterations, and the problem struct (FlowProblem) of solve_flow.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "../common/test_util.h"
#include "stokes/Picard.h"
#include "stokes/QuadratureViscosity.h"
#include "stokes/StokesSystem.h"

using namespace moldfill;
using stokes::BcType;

namespace {

// [0, 2] × [0, 1], 6 × 4 elements
mesh::Grid grid(bool periodic = false) { return mesh::Grid(6, 4, 2.0, 1.0, periodic); }

stokes::VelocityConstraints constraints(const mesh::Grid& g, BcType bottom, BcType right, BcType top,
                                        BcType left, std::array<double, 2> top_velocity = {0, 0}) {
  stokes::Boundaries b;
  b.bottom = test::side(bottom), b.right = test::side(right), b.left = test::side(left);
  b.top = test::side(top, top_velocity);
  return stokes::make_constraints(g, b, stokes::DryWalls::traction_free, {});
}
// a lid-driven cavity: all walls Dirichlet
stokes::VelocityConstraints cavity(const mesh::Grid& g) {
  return constraints(g, BcType::no_slip, BcType::no_slip, BcType::velocity, BcType::no_slip, {1, 0});
}

// y = A x for the whole system of a SystemView (base in both triangles plus its extras)
std::vector<double> multiply(const linalg::SystemView& s, const std::vector<double>& x) {
  std::vector<double> y(s.n, 0.0);
  s.base->multiply(std::span<const double>(x).first(s.base->n()), std::span<double>(y).first(s.base->n()));
  for (std::size_t k = 0; k < s.extra_i.size(); ++k) {
    y[s.extra_i[k]] += s.extra_v[k] * x[s.extra_j[k]];
    if (s.extra_i[k] != s.extra_j[k]) y[s.extra_j[k]] += s.extra_v[k] * x[s.extra_i[k]];
  }
  return y;
}

std::vector<double> eta(const mesh::Grid& g, double value) {
  return std::vector<double>(stokes::n_quad * g.n_elements(), value);
}
// a smooth, varying η (so that a stiffness term with a wrong index shows)
std::vector<double> varying_eta(const mesh::Grid& g) {
  std::vector<double> e(stokes::n_quad * g.n_elements());
  for (std::size_t k = 0; k < e.size(); ++k) e[k] = 1.0 + 0.5 * std::sin(0.37 * static_cast<double>(k));
  return e;
}

double max_abs(std::span<const double> v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

TEST(StokesSystem, DofCounts) {
  const auto g = grid(), gp = grid(true);
  stokes::StokesSystem s(g, linalg::Backend::mumps), sp(gp, linalg::Backend::mumps);
  EXPECT_EQ(s.n_velocity_dofs(), 2 * 13 * 9);
  EXPECT_EQ(sp.n_velocity_dofs(), 2 * 12 * 9);
  EXPECT_EQ(s.n_pressure_dofs(), 3 * 24);
  stokes::FlowProblem closed{.bc = cavity(g)};
  ASSERT_TRUE(closed.bc.pressure_nullspace);
  s.assemble(eta(g, 1), closed);
  EXPECT_EQ(s.assembled().n, 2 * 13 * 9 + 3 * 24 + 1) << "a closed cavity has the mean-pressure multiplier";
  stokes::FlowProblem open{
      .bc = constraints(g, BcType::no_slip, BcType::traction_free, BcType::no_slip, BcType::velocity)};
  ASSERT_FALSE(open.bc.pressure_nullspace);
  s.assemble(eta(g, 1), open);
  EXPECT_EQ(s.assembled().n, 2 * 13 * 9 + 3 * 24);
  // a free ring of 8 points: 2 multipliers a point and (U, V, ω)
  stokes::RigidRings rr;
  stokes::Ring r;
  r.n_points = 8;
  rr.rings.push_back(r);
  for (int k = 0; k < 8; ++k) {
    stokes::RingPoint p;
    p.rx = 0.3 * std::cos(k * 0.785398163397448), p.ry = 0.3 * std::sin(k * 0.785398163397448);
    p.x = 1 + p.rx, p.y = 0.5 + p.ry;
    rr.points.push_back(p);
  }
  open.rings = &rr;
  s.assemble(eta(g, 1), open);
  EXPECT_EQ(s.assembled().n, 2 * 13 * 9 + 3 * 24 + 2 * 8 + 3);
}

// Without Dirichlet dofs the viscous block annihilates rigid motions u = (U − ω y, V + ω x) and
// the divergence rows vanish on them; a linear strain (u = (x, −y): divergence-free, D ≠ 0) is not
// in the kernel (its boundary rows carry the traction).
TEST(StokesSystem, RigidMotionsAreTheNullModesOfTheViscousBlock) {
  const auto g = grid();
  stokes::StokesSystem s(g, linalg::Backend::mumps);
  const stokes::FlowProblem free_box{.bc = constraints(g, BcType::traction_free, BcType::traction_free,
                                                       BcType::traction_free, BcType::traction_free)};
  const auto A = s.assemble(varying_eta(g), free_box);
  auto field = [&](auto&& u) {
    std::vector<double> x(A.n, 0.0);
    for (int J = 0; J < g.n_q2_rows(); ++J)
      for (int I = 0; I < g.n_q2_cols(); ++I) {
        const auto xy = g.q2_node_position(I, J);
        const auto v = u(xy[0], xy[1]);
        x[2 * g.q2_node(I, J)] = v[0], x[2 * g.q2_node(I, J) + 1] = v[1];
      }
    return x;
  };
  const double U = 0.3, V = -0.7, w = 1.3;
  const auto y_rigid = multiply(A, field([&](double x, double y) {
                                  return std::array{U - w * y, V + w * x};
                                }));
  EXPECT_LT(max_abs(y_rigid), 1e-12);
  const auto y_strain = multiply(A, field([](double x, double y) { return std::array{x, -y}; }));
  EXPECT_GT(max_abs(std::span<const double>(y_strain).first(s.n_velocity_dofs())), 0.1);
  EXPECT_LT(max_abs(std::span<const double>(y_strain).subspan(s.n_velocity_dofs())), 1e-12);
}

// In a closed cavity the constant pressure (ψ_1 = 1 in every element) is a null mode of every free
// momentum row; the μ row fixes it: the solved pressure has zero mean. With an open side the
// constant pressure pushes on the open boundary's free rows.
TEST(StokesSystem, ConstantPressureIsTheNullModeOfAClosedCavityOnly) {
  const auto g = grid();
  const int n_u = 2 * g.n_q2_nodes();
  for (bool closed : {true, false}) {
    stokes::StokesSystem s(g, linalg::Backend::mumps);
    stokes::FlowProblem p{.bc = closed ? cavity(g)
                                       : constraints(g, BcType::no_slip, BcType::traction_free,
                                                     BcType::velocity, BcType::no_slip, {1, 0})};
    const auto A = s.assemble(eta(g, 1), p);
    std::vector<double> z(A.n, 0.0);
    for (int e = 0; e < g.n_elements(); ++e) z[n_u + 3 * e] = 1;
    const auto y = multiply(A, z);
    double free_max = 0;
    for (int d = 0; d < n_u; ++d)
      if (!p.bc.fixed[d]) free_max = std::max(free_max, std::abs(y[d]));
    if (closed) {
      EXPECT_LT(free_max, 1e-13);
      const auto flow = s.solve(eta(g, 1), p);
      double mean = 0;
      for (int e = 0; e < g.n_elements(); ++e) mean += flow.pressure[3 * e];
      EXPECT_LT(std::abs(mean), 1e-10);
      EXPECT_GT(max_abs(flow.pressure), 0.1);
    } else {
      EXPECT_GT(free_max, 0.01);
    }
  }
}

// The assembled matrix stores one triangle; the matrix-free residual of frozen_correction applies
// the element operator itself. They agree: M⁻¹(b₂ − A₂ x₁) from frozen_correction, multiplied by
// the factorized A₁, gives b₂ − A₂ x₁ of the assembled A₂ (a non-symmetric element matrix, or a
// residual with a wrong term, would differ). With a ring, so that its rows are in both.
TEST(StokesSystem, AssembledMatrixAgreesWithTheMatrixFreeResidual) {
  const auto g = grid();
  stokes::StokesSystem s(g, linalg::Backend::mumps);
  stokes::RigidRings rr;
  stokes::Ring ring;
  ring.n_points = 8;
  ring.free = false;
  ring.velocity = {0.2, 0.1, -0.4};
  rr.rings.push_back(ring);
  for (int k = 0; k < 8; ++k) {
    stokes::RingPoint p;
    p.rx = 0.3 * std::cos(k * 0.785398163397448), p.ry = 0.3 * std::sin(k * 0.785398163397448);
    p.x = 0.9 + p.rx, p.y = 0.45 + p.ry;
    rr.points.push_back(p);
  }
  stokes::FlowProblem p{.bc = cavity(g), .body_force = {{0.5, -1.0}, {}}, .rings = &rr};
  stokes::drop_redundant_points(g, p.bc, rr);
  const auto eta1 = eta(g, 1.0), eta2 = varying_eta(g);
  s.solve(eta1, p);
  const std::vector<double> x1 = s.last_solution();
  const auto A1 = s.assemble(eta1, p);
  const Eigen::MatrixXd dense1 = [&] {
    Eigen::MatrixXd M(A1.n, A1.n);
    std::vector<double> e(A1.n, 0.0);
    for (int j = 0; j < A1.n; ++j) {
      e[j] = 1;
      const auto col = multiply(A1, e);
      for (int i = 0; i < A1.n; ++i) M(i, j) = col[i];
      e[j] = 0;
    }
    return M;
  }();
  const auto A2 = s.assemble(eta2, p);
  std::vector<double> r = s.assembled_rhs();
  const auto Ax = multiply(A2, x1);
  for (int i = 0; i < A2.n; ++i) r[i] -= Ax[i];
  EXPECT_GT(max_abs(r), 1e-3) << "η₂ should change the residual";
  const auto d = s.frozen_correction(eta2, p, x1);
  const Eigen::VectorXd back = dense1 * Eigen::Map<const Eigen::VectorXd>(d.data(), A1.n);
  for (int i = 0; i < A1.n; ++i) EXPECT_NEAR(back(i), r[i], 1e-9 * max_abs(r)) << "row " << i;
}

TEST(StokesSystem, ViscosityOfTheWrongSizeIsRefusedWithTheSizes) {
  const auto g = grid();
  stokes::StokesSystem s(g, linalg::Backend::mumps);
  try {
    s.assemble(std::vector<double>(5, 1.0), stokes::FlowProblem{.bc = cavity(g)});
    FAIL() << "no error for 5 viscosity values";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("5 values"), std::string::npos) << msg;
    EXPECT_NE(msg.find("216"), std::string::npos) << msg;
  }
}

// η* of the problem at the quadrature points: the law at γ̇ mixed with the air by φ.
TEST(StokesSystem, QuadratureViscosityReadsTheProblem) {
  const auto g = grid();
  const std::vector<double> phi(4 * g.n_elements(), 0.25);
  const stokes::FlowProblem p{.fluid = rheology::Newtonian{2.0}, .air_viscosity = 0.01, .phi = phi};
  const auto e = stokes::quadrature_viscosity(g, p, {});
  ASSERT_EQ(e.size(), static_cast<std::size_t>(stokes::n_quad * g.n_elements()));
  for (double v : e) EXPECT_DOUBLE_EQ(v, rheology::mixture_viscosity(2.0, 0.01, 0.25));
  const auto all_fluid = stokes::quadrature_viscosity(g, {.fluid = rheology::Newtonian{2.0}}, {});
  for (double v : all_fluid) EXPECT_DOUBLE_EQ(v, 2.0);
}

// solve_flow of a FlowProblem: a body-force field equal to a uniform force gives the same flow;
// φ = 1 everywhere is all fluid; a Newtonian solve is one iteration and reports its times.
TEST(StokesSystem, SolveFlowTakesTheWholeProblem) {
  const auto g = grid();
  stokes::StokesSystem s(g, linalg::Backend::mumps);
  stokes::FlowProblem uniform{
      .fluid = rheology::Newtonian{1.5}, .bc = cavity(g), .body_force = {{0.0, -2.0}, {}}};
  const auto a = stokes::solve_flow(s, uniform, {}, {});
  EXPECT_EQ(a.times.iterations, 1);
  EXPECT_GT(a.times.factorization, 0.0);
  EXPECT_GT(a.times.assembly, 0.0);
  stokes::FlowProblem field = uniform;
  field.body_force = {{0, 0}, [](double, double) { return std::array<double, 2>{0.0, -2.0}; }};
  const std::vector<double> ones(4 * g.n_elements(), 1.0);
  field.phi = ones;
  const auto b = stokes::solve_flow(s, field, {}, {});
  ASSERT_EQ(a.flow.velocity.size(), b.flow.velocity.size());
  for (std::size_t k = 0; k < a.flow.velocity.size(); ++k)
    EXPECT_NEAR(a.flow.velocity[k], b.flow.velocity[k], 1e-13);
  EXPECT_GT(max_abs(a.flow.velocity), 0.1);
  // φ = 1/2 in the right half: there η* mixes in the air's (a uniform η would not change the
  // lid-driven flow of a closed cavity)
  stokes::FlowProblem half = uniform;
  std::vector<double> halves(4 * g.n_elements(), 1.0);
  for (int e = 0; e < g.n_elements(); ++e)
    if (g.element_center(e)[0] > 1)
      for (int k = 0; k < 4; ++k) halves[4 * e + k] = 0.5;
  half.phi = halves;
  const auto c = stokes::solve_flow(s, half, {}, {});
  double diff = 0;
  for (std::size_t k = 0; k < a.flow.velocity.size(); ++k)
    diff = std::max(diff, std::abs(a.flow.velocity[k] - c.flow.velocity[k]));
  EXPECT_GT(diff, 1e-3);
}
