// Recording a simulation's particle motion step by step, and comparing two recordings (the tests of
// the solver's paths: optimized against plain, one process against two, reused analyses).
#pragma once

#include <algorithm>
#include <cmath>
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

}  // namespace moldfill::test
