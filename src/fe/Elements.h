// Reference elements on the square [-1, 1]² and Gauss quadrature.
//
// Q2 (continuous biquadratic velocity), 9 nodes, local index a + 3b (a along xi, b along eta):
//
//      6 ---- 7 ---- 8        eta = +1
//      |             |
//      3      4      5        eta =  0
//      |             |
//      0 ---- 1 ---- 2        eta = -1
//   xi=-1   xi=0   xi=+1
//
// P1disc (discontinuous linear pressure), 3 dofs per element, in physical coordinates about the
// element centre (x_c, y_c):   psi_0 = 1,  psi_1 = x - x_c,  psi_2 = y - y_c.
//
//      +-------------+
//      |             |
//      |   0 (1)     |       one dof at the centre with its two slopes 1 (x - x_c), 2 (y - y_c)
//      |  1,2 (grad) |
//      +-------------+
//
// Q1disc (discontinuous bilinear concentration), 4 nodes at the corners, local index a + 2b:
//
//      2 ----------- 3
//      |             |
//      0 ----------- 1
#pragma once

#include <array>
#include <cmath>
#include <vector>

namespace moldfill::fe {

/// 1D quadratic Lagrange basis on nodes -1, 0, 1 and its derivative.
inline std::array<double, 3> lagrange2(double s) { return {0.5 * s * (s - 1), 1 - s * s, 0.5 * s * (s + 1)}; }
inline std::array<double, 3> lagrange2_d(double s) { return {s - 0.5, -2 * s, s + 0.5}; }
/// 1D linear Lagrange basis on nodes -1, 1.
inline std::array<double, 2> lagrange1(double s) { return {0.5 * (1 - s), 0.5 * (1 + s)}; }
inline std::array<double, 2> lagrange1_d(double) { return {-0.5, 0.5}; }

struct Q2 {
  static constexpr int n_dofs = 9;
  /// Values at reference point (xi, eta).
  static std::array<double, 9> values(double xi, double eta) {
    const auto lx = lagrange2(xi), ly = lagrange2(eta);
    std::array<double, 9> v{};
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) v[a + 3 * b] = lx[a] * ly[b];
    return v;
  }
  /// Reference gradients d/dxi (gx) and d/deta (gy) at (xi, eta).
  static void gradients(double xi, double eta, std::array<double, 9>& gx, std::array<double, 9>& gy) {
    const auto lx = lagrange2(xi), ly = lagrange2(eta);
    const auto dx = lagrange2_d(xi), dy = lagrange2_d(eta);
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) {
        gx[a + 3 * b] = dx[a] * ly[b];
        gy[a + 3 * b] = lx[a] * dy[b];
      }
  }
};

struct Q1 {
  static constexpr int n_dofs = 4;
  static std::array<double, 4> values(double xi, double eta) {
    const auto lx = lagrange1(xi), ly = lagrange1(eta);
    return {lx[0] * ly[0], lx[1] * ly[0], lx[0] * ly[1], lx[1] * ly[1]};
  }
  static void gradients(double xi, double eta, std::array<double, 4>& gx, std::array<double, 4>& gy) {
    const auto lx = lagrange1(xi), ly = lagrange1(eta);
    const auto dx = lagrange1_d(xi), dy = lagrange1_d(eta);
    gx = {dx[0] * ly[0], dx[1] * ly[0], dx[0] * ly[1], dx[1] * ly[1]};
    gy = {lx[0] * dy[0], lx[1] * dy[0], lx[0] * dy[1], lx[1] * dy[1]};
  }
};

/// P1disc in physical offsets from the element centre: dx = x - x_c, dy = y - y_c.
struct P1disc {
  static constexpr int n_dofs = 3;
  static std::array<double, 3> values(double dx, double dy) { return {1.0, dx, dy}; }
};

/// Tensor Gauss–Legendre rule on [-1, 1]² with n points per direction (exact for degree 2n-1).
struct QuadratureRule {
  std::vector<double> xi, eta, w;
  int size() const { return static_cast<int>(w.size()); }
};

/// 1D Gauss–Legendre points and weights on [-1, 1], n = 1..6.
void gauss_legendre(int n, std::vector<double>& points, std::vector<double>& weights);
/// Tensor rule with n points per direction.
QuadratureRule gauss_square(int n);

}  // namespace moldfill::fe
