// Benchmark: Q2/P1disc on stretched and graded rows (mesh.wall_cell, docs/decisions.md "Graded rows").
// Not part of ctest.
//   build/graded_rows infsup     the discrete inf-sup constant β_h of Q2/P1disc (vector Laplacian, all
//                                velocity fixed on the boundary) on the unit square: uniform rows of
//                                aspect ratio a = h_x/h_y (thin rows) and h_y/h_x (tall), and graded rows
//   build/graded_rows errors     the manufactured Stokes solution of tests/verification on the unit
//                                square with graded rows, wall row h/k: L2 errors and rates
//   build/graded_rows errors-uniform   the same on uniform rows of aspect ratio a (thin and tall),
//                                against the error on square elements of the coarser side
// β_h² is the smallest non-zero eigenvalue of B A⁻¹ Bᵀ p = λ M p (dense, so n ≤ 16).
#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "fe/Elements.h"
#include "mesh/Grid.h"
#include "stokes/StokesSystem.h"

using namespace moldfill;

namespace {

/// β_h of Q2/P1disc on grid g (velocity fixed on the whole boundary, pressure modulo constants).
double inf_sup(const mesh::Grid& g) {
  const int n_nodes = g.n_q2_nodes();
  std::vector<int> dof(2 * n_nodes, -1);
  int n_u = 0;
  for (int J = 0; J < g.n_q2_rows(); ++J)
    for (int I = 0; I < g.n_q2_cols(); ++I) {
      if (I == 0 || J == 0 || I == g.n_q2_cols() - 1 || J == g.n_q2_rows() - 1) continue;
      const int n = g.q2_node(I, J);
      dof[2 * n] = n_u++, dof[2 * n + 1] = n_u++;
    }
  const int n_p = 3 * g.n_elements();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n_u, n_u), B = Eigen::MatrixXd::Zero(n_p, n_u),
                  M = Eigen::MatrixXd::Zero(n_p, n_p);
  const auto q = fe::gauss_square(3);
  for (int e = 0; e < g.n_elements(); ++e) {
    const int j = g.element_j(e);
    const double hx = g.hx(), hy = g.hy(j), detJ = 0.25 * hx * hy;
    const auto nodes = g.element_q2_nodes(e);
    for (int k = 0; k < q.size(); ++k) {
      std::array<double, 9> gx{}, gy{};
      fe::Q2::gradients(q.xi[k], q.eta[k], gx, gy);
      const auto psi = fe::P1disc::values(0.5 * q.xi[k] * hx, 0.5 * q.eta[k] * hy);
      const double w = q.w[k] * detJ;
      for (int a = 0; a < 9; ++a) {
        const double ax = 2 / hx * gx[a], ay = 2 / hy * gy[a];
        for (int c = 0; c < 2; ++c) {
          const int r = dof[2 * nodes[a] + c];
          if (r < 0) continue;
          for (int b = 0; b < 9; ++b) {
            const int s = dof[2 * nodes[b] + c];
            if (s >= 0) A(r, s) += w * (ax * 2 / hx * gx[b] + ay * 2 / hy * gy[b]);
          }
          for (int p = 0; p < 3; ++p) B(3 * e + p, r) -= w * psi[p] * (c == 0 ? ax : ay);
        }
      }
      for (int p = 0; p < 3; ++p)
        for (int s = 0; s < 3; ++s) M(3 * e + p, 3 * e + s) += w * psi[p] * psi[s];
    }
  }
  const Eigen::MatrixXd S = B * Eigen::LLT<Eigen::MatrixXd>(A).solve(B.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(S, M, Eigen::EigenvaluesOnly);
  // the constant pressure is the one zero eigenvalue
  return std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
}

void infsup() {
  // the unit square, so that only the elements are stretched (a thin domain has a small β by itself)
  std::printf("uniform rows of the unit square: beta_h on n x (a n) elements (thin rows, h_x / h_y = a)\n");
  std::printf("and on (a n) x n elements (tall rows, h_y / h_x = a)\n");
  std::printf("%6s %10s %10s %10s %10s\n", "a", "thin n=4", "thin n=8", "tall n=4", "tall n=8");
  for (const int a : {1, 2, 4, 8, 16, 32}) {
    double b[4];
    int k = 0;
    for (const bool thin : {true, false})
      for (const int n : {4, 8}) {
        if (n * n * a > 512) {  // dense: at most 512 elements
          b[k++] = NAN;
          continue;
        }
        b[k++] = thin ? inf_sup(mesh::Grid(n, a * n, 1.0, 1.0)) : inf_sup(mesh::Grid(a * n, n, 1.0, 1.0));
      }
    std::printf("%6d %10.4f %10.4f %10.4f %10.4f\n", a, b[0], b[1], b[2], b[3]);
    std::fflush(stdout);
  }
  std::printf("\ngraded rows of the unit square, wall row (1/n)/k: beta_h, largest aspect ratio of a row\n");
  std::printf("%6s %6s %10s %10s %10s\n", "n", "k", "beta_h", "thin a", "tall a");
  for (const int n : {8, 16})
    for (const double k : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
      const mesh::Grid g(n, n, 1.0, 1.0, false, k > 1 ? std::optional<double>(1.0 / n / k) : std::nullopt);
      std::printf("%6d %6g %10.4f %10.2f %10.2f\n", n, k, inf_sup(g), g.hx() / g.hy_min(),
                  g.hy_max() / g.hx());
    }
}

// ---- the manufactured solution of tests/verification/stokes_convergence_test.cpp --------------

std::array<double, 2> u_exact(double x, double y) {
  return {std::sin(M_PI * x) * std::cos(M_PI * y), -std::cos(M_PI * x) * std::sin(M_PI * y)};
}
double p_exact(double x, double y) { return std::cos(M_PI * x) * std::cos(M_PI * y); }
// η = 1: f = −Δu + ∇p = 2π² u + ∇p
std::array<double, 2> force(double x, double y) {
  const auto u = u_exact(x, y);
  return {2 * M_PI * M_PI * u[0] - M_PI * std::sin(M_PI * x) * std::cos(M_PI * y),
          2 * M_PI * M_PI * u[1] - M_PI * std::cos(M_PI * x) * std::sin(M_PI * y)};
}

std::array<double, 2> errors(const mesh::Grid& g) {
  const int nx = g.nx(), ny = g.ny();
  stokes::VelocityConstraints bc;
  bc.fixed.assign(2 * g.n_q2_nodes(), 0);
  bc.value.assign(2 * g.n_q2_nodes(), 0);
  for (int J = 0; J <= 2 * ny; ++J)
    for (int I = 0; I <= 2 * nx; ++I) {
      if (I != 0 && J != 0 && I != 2 * nx && J != 2 * ny) continue;
      const auto xy = g.q2_node_position(I, J);
      const auto u = u_exact(xy[0], xy[1]);
      const int node = g.q2_node(I, J);
      bc.fixed[2 * node] = bc.fixed[2 * node + 1] = 1;
      bc.value[2 * node] = u[0], bc.value[2 * node + 1] = u[1];
    }
  bc.pressure_nullspace = true;
  std::vector<double> eta_q(stokes::n_quad * g.n_elements(), 1.0);
  stokes::StokesSystem sys(g, linalg::Backend::mumps);
  stokes::FlowProblem problem{.bc = bc};
  problem.body_force.field = [](double x, double y) { return force(x, y); };
  const auto sol = sys.solve(eta_q, problem);
  const auto q5 = fe::gauss_square(5);
  double eu = 0, ep = 0;
  for (int e = 0; e < g.n_elements(); ++e)
    for (int k5 = 0; k5 < q5.size(); ++k5) {
      const int i = g.element_i(e), j = g.element_j(e);
      const auto v = stokes::evaluate(g, sol, i, j, q5.xi[k5], q5.eta[k5]);
      const auto xy = g.to_physical(i, j, q5.xi[k5], q5.eta[k5]);
      const auto u = u_exact(xy[0], xy[1]);
      const double w = q5.w[k5] * 0.25 * g.hx() * g.hy(j);
      eu += w * (std::pow(v.u - u[0], 2) + std::pow(v.v - u[1], 2));
      ep += w * std::pow(v.p - p_exact(xy[0], xy[1]), 2);
    }
  return {std::sqrt(eu), std::sqrt(ep)};
}

void errors() {
  std::printf("manufactured Stokes solution on the unit square, graded rows with a wall row (1/n)/k\n");
  std::printf("%4s %5s %8s %8s %11s %11s %7s %7s\n", "k", "n", "thin a", "tall a", "u L2", "p L2", "rate u",
              "rate p");
  for (const double k : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
    std::array<double, 2> prev{};
    for (const int n : {8, 16, 32, 64}) {
      const mesh::Grid g(n, n, 1.0, 1.0, false, k > 1 ? std::optional<double>(1.0 / n / k) : std::nullopt);
      const auto e = errors(g);
      std::printf("%4g %5d %8.2f %8.2f %11.3e %11.3e", k, n, g.hx() / g.hy_min(), g.hy_max() / g.hx(), e[0],
                  e[1]);
      if (n > 8) std::printf(" %7.3f %7.3f", std::log2(prev[0] / e[0]), std::log2(prev[1] / e[1]));
      std::printf("\n");
      prev = e;
    }
  }
}

void errors_uniform() {
  std::printf("manufactured Stokes solution on the unit square, uniform rows: n x (a n) elements (thin\n");
  std::printf("rows, h_x / h_y = a) and (a n) x n (tall rows); ratio: the error over that of n x n\n");
  std::printf("%4s %5s %11s %11s %9s %9s %11s %11s %9s %9s\n", "a", "n", "thin u L2", "thin p L2", "ratio u",
              "ratio p", "tall u L2", "tall p L2", "ratio u", "ratio p");
  for (const int n : {8, 16}) {
    const auto square = errors(mesh::Grid(n, n, 1.0, 1.0));
    for (const int a : {1, 2, 4, 8, 16, 32, 64}) {
      const auto thin = errors(mesh::Grid(n, a * n, 1.0, 1.0)), tall = errors(mesh::Grid(a * n, n, 1.0, 1.0));
      std::printf("%4d %5d %11.3e %11.3e %9.3f %9.3f %11.3e %11.3e %9.3f %9.3f\n", a, n, thin[0], thin[1],
                  thin[0] / square[0], thin[1] / square[1], tall[0], tall[1], tall[0] / square[0],
                  tall[1] / square[1]);
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "infsup";
  if (what == "infsup")
    infsup();
  else if (what == "errors")
    errors();
  else if (what == "errors-uniform")
    errors_uniform();
  else {
    std::fprintf(stderr, "usage: graded_rows infsup|errors|errors-uniform\n");
    return 2;
  }
  return 0;
}
