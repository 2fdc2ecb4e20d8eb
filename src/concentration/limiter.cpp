#include "concentration/limiter.h"

#include <algorithm>

namespace moldfill::concentration {

int scale_to_bounds(std::span<double> phi, Bounds b) {
  int n_scaled = 0;
  const size_t n_el = phi.size() / 4;
  for (size_t e = 0; e < n_el; ++e) {
    double* f = &phi[4 * e];
    const double lo = std::min({f[0], f[1], f[2], f[3]}), hi = std::max({f[0], f[1], f[2], f[3]});
    if (lo >= b.lo && hi <= b.hi) continue;  // inside: untouched, bit for bit
    const double mean = 0.25 * (f[0] + f[1] + f[2] + f[3]);
    // θ from the crossed bound(s). The numerators are clamped at 0 (a mean on or a hair outside a
    // bound gives θ = 0, not a negative θ), and a denominator ≤ 0 (all four values equal up to the
    // round-off of the mean) also gives θ = 0, so θ ∈ [0, 1] and never NaN.
    double theta = 1;
    if (hi > b.hi) theta = hi - mean > 0 ? std::min(theta, std::max(b.hi - mean, 0.0) / (hi - mean)) : 0;
    if (lo < b.lo) theta = mean - lo > 0 ? std::min(theta, std::max(mean - b.lo, 0.0) / (mean - lo)) : 0;
    for (int k = 0; k < 4; ++k) f[k] = mean + theta * (f[k] - mean);
    ++n_scaled;
  }
  return n_scaled;
}

}  // namespace moldfill::concentration
