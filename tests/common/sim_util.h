// Recording a simulation's particle motion step by step, and comparing two recordings (the tests of
// the solver's paths: optimized against plain, one process against two, reused analyses).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "sim/Simulation.h"

namespace moldfill::test {

/// Records (U, V, ω) of every particle after every step.
class VelocityRecorder final : public sim::Observer {
 public:
  explicit VelocityRecorder(const sim::Simulation& s) : sim_(s) {}
  void on_step(const sim::StepStats&) override {
    const auto& P = sim_.state().particles;
    std::vector<double> v;
    for (int i = 0; i < P.size(); ++i) v.insert(v.end(), {P.u[i], P.v[i], P.omega[i]});
    steps.push_back(std::move(v));
  }
  std::vector<std::vector<double>> steps;

 private:
  const sim::Simulation& sim_;
};

/// max |a − b| / max |b| (max |a − b| where b is zero); a and b of the same size.
inline double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double scale = 0, err = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    scale = std::max(scale, std::abs(b[k]));
    err = std::max(err, std::abs(a[k] - b[k]));
  }
  return scale > 0 ? err / scale : err;
}

/// Q2-exact nodal interpolation of (u, v)(x, y) on the grid (a periodic grid's duplicate last
/// column skipped), pressure zero.
inline stokes::FlowSolution q2_interpolate(const mesh::Grid& g,
                                           const std::function<std::array<double, 2>(double, double)>& f) {
  stokes::FlowSolution s;
  s.velocity.assign(2 * g.n_q2_nodes(), 0.0);
  for (int J = 0; J < g.n_q2_rows(); ++J)
    for (int I = 0; I < 2 * g.nx() + 1; ++I) {
      if (g.periodic_x() && I == 2 * g.nx()) continue;
      const auto x = g.q2_node_position(I, J);
      const auto uv = f(x[0], x[1]);
      const int n = g.q2_node(I, J);
      s.velocity[2 * n] = uv[0];
      s.velocity[2 * n + 1] = uv[1];
    }
  s.pressure.assign(3 * g.n_elements(), 0.0);
  return s;
}

}  // namespace moldfill::test
