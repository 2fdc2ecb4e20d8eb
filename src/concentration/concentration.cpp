#include "concentration/concentration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace moldfill::concentration {

long rk3_step(DgAdvection& op, const InflowFlux& inflow, std::span<double> f, double dt, SideFluxes* flux,
              std::optional<Bounds> bounds) {
  std::span<double> f1(op.stage1), f2(op.stage2), k(op.k);
  const size_t n = f.size();
  if (n != f1.size())
    throw std::invalid_argument("transport: the field has " + std::to_string(n) + " values, the grid needs " +
                                std::to_string(f1.size()));
  SideFluxes rate[3];
  long n_limited = 0;
  auto limit = [&](std::span<double> g) {
    if (bounds) n_limited += scale_to_bounds(g, *bounds);
  };
  op.rhs(f, inflow, k, &rate[0]);
  for (size_t i = 0; i < n; ++i) f1[i] = f[i] + dt * k[i];
  limit(f1);
  op.rhs(f1, inflow, k, &rate[1]);
  for (size_t i = 0; i < n; ++i) f2[i] = 0.75 * f[i] + 0.25 * (f1[i] + dt * k[i]);
  limit(f2);
  op.rhs(f2, inflow, k, &rate[2]);
  for (size_t i = 0; i < n; ++i) f[i] = (1.0 / 3) * f[i] + (2.0 / 3) * (f2[i] + dt * k[i]);
  limit(f);
  if (!flux) return n_limited;
  constexpr double b[3] = {1.0 / 6, 1.0 / 6, 2.0 / 3};
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < 3; ++i) {
      flux->in[s] += dt * b[i] * rate[i].in[s];
      flux->out[s] += dt * b[i] * rate[i].out[s];
    }
  return n_limited;
}

StepResult advance_field(DgAdvection& op, const InflowFlux& inflow, std::span<double> f, double dt,
                         std::optional<Bounds> bounds) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw std::invalid_argument("transport: time step must be > 0, got " + std::to_string(dt));
  StepResult r;
  // The 1e-12 keeps dt = 5 dt_stable (up to round-off) at 5 substeps, not 6.
  auto substeps = [dt](double dt_max) {
    return dt > dt_max ? static_cast<int>(std::ceil(dt / dt_max * (1 - 1e-12))) : 1;
  };
  r.dt_stable = bounds ? std::min(op.stable_dt(), op.bound_dt()) : op.stable_dt();
  r.n_substeps = substeps(r.dt_stable);
  r.n_substeps_cfl = substeps(op.stable_dt());
  const double h = dt / r.n_substeps;
  if (bounds) r.n_limited += scale_to_bounds(f, *bounds);  // fⁿ (the initial or a restarted field)
  for (int n = 0; n < r.n_substeps; ++n) r.n_limited += rk3_step(op, inflow, f, h, &r.flux, bounds);
  return r;
}

std::vector<double> project_initial_fill(const mesh::Grid& grid, double fill_length) {
  // Tensor form: the y factor of the projection of a function of x alone is 1, so each element
  // holds the 1D projection of the step on [x₀, x₀ + hx]: with t the filled fraction,
  // φ_left = 4t − 3t², φ_right = 3t² − 2t (M⁻¹ of ∫₀ᵗ (1−s) ds, ∫₀ᵗ s ds).
  std::vector<double> phi(4 * grid.n_elements());
  for (int e = 0; e < grid.n_elements(); ++e) {
    double t = std::clamp(fill_length / grid.hx() - grid.element_i(e), 0.0, 1.0);
    if (std::abs(t - std::round(t)) < 1e-12) t = std::round(t);  // an edge within round-off
    const double l = 4 * t - 3 * t * t, r = 3 * t * t - 2 * t;
    phi[4 * e] = phi[4 * e + 2] = l;
    phi[4 * e + 1] = phi[4 * e + 3] = r;
  }
  return phi;
}

double fluid_volume(const mesh::Grid& grid, std::span<const double> phi) {
  // ∫_K Q1 = |K| × mean of the 4 nodal values
  if (!grid.graded()) {
    double sum = 0;
    for (const double f : phi) sum += f;
    return 0.25 * grid.hx() * grid.hy(0) * sum;
  }
  const std::size_t per_row = 4 * static_cast<std::size_t>(grid.nx());
  double volume = 0;
  for (int j = 0; j < grid.ny(); ++j) {
    double sum = 0;
    for (std::size_t k = j * per_row; k < (j + 1) * per_row; ++k) sum += phi[k];
    volume += 0.25 * grid.element_area(j) * sum;
  }
  return volume;
}

std::pair<double, double> phi_range(std::span<const double> phi) {
  if (phi.empty()) return {1, 1};
  const auto [lo, hi] = std::minmax_element(phi.begin(), phi.end());
  return {*lo, *hi};
}

double front_x_center(const mesh::Grid& grid, std::span<const double> phi) {
  const int nx = grid.nx(), ny = grid.ny();
  const double hx = grid.hx();
  // φ along y = H/2 in element column i at its left (xi = −1) and right (xi = +1) end.
  auto ends = [&](int i) -> std::array<double, 2> {
    auto at = [&](int j, int a, int b) { return phi[4 * grid.element(i, j) + a + 2 * b]; };
    if (ny % 2 == 1) {  // the line runs through row (ny−1)/2 at η = 0
      const int j = ny / 2;
      return {0.5 * (at(j, 0, 0) + at(j, 0, 1)), 0.5 * (at(j, 1, 0) + at(j, 1, 1))};
    }
    const int jb = ny / 2 - 1, ja = ny / 2;  // the line is the edge between rows jb and ja
    return {0.5 * (at(jb, 0, 1) + at(ja, 0, 0)), 0.5 * (at(jb, 1, 1) + at(ja, 1, 0))};
  };
  if (ends(nx - 1)[1] >= 0.5) return grid.length();
  // Walk right to left over the samples x_i⁺, x_{i+1}⁻ of each element and the jumps between.
  double right_value = ends(nx - 1)[1];
  for (int i = nx - 1; i >= 0; --i) {
    const auto [f0, f1] = ends(i);
    const double x0 = i * hx;
    if (f1 >= 0.5 && right_value < 0.5) return x0 + hx;  // a jump at the edge x_{i+1}
    if (f0 >= 0.5 && f1 < 0.5) return x0 + hx * (f0 - 0.5) / (f0 - f1);
    right_value = f0;
  }
  return 0;
}

std::vector<double> nodal_mean_phi_q2(const mesh::Grid& grid, std::span<const double> phi) {
  std::vector<double> sum(grid.n_q2_nodes(), 0.0), count(grid.n_q2_nodes(), 0.0);
  for (int e = 0; e < grid.n_elements(); ++e) {
    const auto nodes = grid.element_q2_nodes(e);
    const double* f = &phi[4 * e];
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) {
        const double sx = 0.5 * a, sy = 0.5 * b;  // bilinear weights at ξ, η ∈ {−1, 0, 1}
        const double v =
            (1 - sx) * (1 - sy) * f[0] + sx * (1 - sy) * f[1] + (1 - sx) * sy * f[2] + sx * sy * f[3];
        sum[nodes[a + 3 * b]] += v;
        count[nodes[a + 3 * b]] += 1;
      }
  }
  for (size_t n = 0; n < sum.size(); ++n) sum[n] /= count[n];
  return sum;
}

}  // namespace moldfill::concentration
