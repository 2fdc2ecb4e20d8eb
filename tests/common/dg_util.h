// Helpers of the transport tests: a Q2 nodal velocity from an analytic field, the filling
// problem's φ inflow.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "concentration/concentration.h"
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

}  // namespace moldfill::test
