// Helpers of the transport tests: a Q2 nodal velocity from an analytic field, the filling
// problem's φ inflow.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "concentration/concentration.h"
#include "fe/Elements.h"
#include "mesh/Grid.h"

namespace moldfill::test {

/// Q2 interpolant of an analytic velocity field (u at [2n], v at [2n + 1]).
inline std::vector<double> interpolate_velocity(
    const mesh::Grid& g, const std::function<std::array<double, 2>(double, double)>& u) {
  std::vector<double> s(2 * g.n_q2_nodes(), 0.0);
  for (int J = 0; J < g.n_q2_rows(); ++J)
    for (int I = 0; I < g.n_q2_cols(); ++I) {
      const auto x = g.q2_node_position(I, J);
      const auto v = u(x[0], x[1]);
      s[2 * g.q2_node(I, J)] = v[0];
      s[2 * g.q2_node(I, J) + 1] = v[1];
    }
  return s;
}

/// The filling problem's φ inflow: 1 on the inlet x = 0, 0 on any other inflow boundary.
inline concentration::BoundaryInflow filling_inflow() {
  std::array<double, 4> v{};
  v[static_cast<int>(mesh::Side::left)] = 1;
  return concentration::side_inflow(v);
}

/// The L2 norm of f_h − exact over the grid divided by √|Ω| (the RMS error) of a Q1disc field
/// (4 values per element), 4 × 4 Gauss points per element.
inline double q1disc_rms_error(const mesh::Grid& g, const std::vector<double>& f,
                               const std::function<double(double, double)>& exact) {
  const auto Q = fe::gauss_square(4);
  double e2 = 0;
  for (int e = 0; e < g.n_elements(); ++e) {
    const auto c = g.element_center(e);
    const double hy = g.hy(g.element_j(e)), J = 0.25 * g.hx() * hy;
    for (int q = 0; q < Q.size(); ++q) {
      const auto N = fe::Q1::values(Q.xi[q], Q.eta[q]);
      double v = 0;
      for (int k = 0; k < 4; ++k) v += N[k] * f[4 * e + k];
      const double d = v - exact(c[0] + 0.5 * Q.xi[q] * g.hx(), c[1] + 0.5 * Q.eta[q] * hy);
      e2 += Q.w[q] * J * d * d;
    }
  }
  return std::sqrt(e2 / (g.length() * g.height()));
}

}  // namespace moldfill::test
