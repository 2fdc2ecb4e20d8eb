#include "thermal/Materials.h"

#include <algorithm>
#include <cmath>

#include "fe/Elements.h"

namespace moldfill::thermal {

Materials::Materials(const mesh::Grid& grid) : grid_(grid), first_(grid.n_elements() + 1, 0) {}

Materials::Materials(const mesh::Grid& grid, const ThermalSpec& spec, std::span<const double> phi,
                     const particles::ParticleSet* particles)
    : grid_(grid),
      phi_(phi),
      k_air_(spec.air_conductivity),
      c_air_(spec.air_capacity),
      k_p_(spec.particle_conductivity),
      c_p_(spec.particle_capacity) {
  const int n_el = grid.n_elements();
  first_.assign(n_el + 1, 0);
  if (!particles || particles->size() == 0) return;
  // the elements each disk's bounding box touches (with the periodic copies), counted then listed
  std::vector<std::vector<int>> per(n_el);
  const double L = grid.length();
  for (int i = 0; i < particles->size(); ++i) {
    const double R = particles->radius[i];
    disks_.push_back({particles->x[i], particles->y[i], R});
    const int j0 = std::max(0, grid.row_of(particles->y[i] - R)),
              j1 = std::min(grid.ny() - 1, grid.row_of(particles->y[i] + R));
    const int i0 = static_cast<int>(std::floor((particles->x[i] - R) / grid.hx()));
    const int i1 = static_cast<int>(std::floor((particles->x[i] + R) / grid.hx()));
    for (int ii = i0; ii <= i1; ++ii) {
      int col = ii;
      if (grid.periodic_x()) col = ((ii % grid.nx()) + grid.nx()) % grid.nx();
      if (col < 0 || col >= grid.nx()) continue;
      for (int j = j0; j <= j1; ++j) {
        auto& v = per[grid.element(col, j)];
        if (v.empty() || v.back() != static_cast<int>(disks_.size()) - 1)
          v.push_back(static_cast<int>(disks_.size()) - 1);
      }
    }
  }
  (void)L;
  for (int e = 0; e < n_el; ++e) {
    first_[e + 1] = first_[e] + static_cast<int>(per[e].size());
    list_.insert(list_.end(), per[e].begin(), per[e].end());
  }
}

bool Materials::in_disk(int e, double x, double y) const {
  const double L = grid_.length();
  for (int k = first_[e]; k < first_[e + 1]; ++k) {
    const auto& d = disks_[list_[k]];
    double dx = x - d[0];
    if (grid_.periodic_x()) dx -= L * std::round(dx / L);
    if (std::hypot(dx, y - d[1]) < d[2]) return true;
  }
  return false;
}

double Materials::melt_fraction(int e, double xi, double eta) const {
  if (phi_.empty()) return 1;
  const auto N = fe::Q1::values(xi, eta);
  double ph = 0;
  for (int k = 0; k < 4; ++k) ph += N[k] * phi_[4 * e + k];
  return std::clamp(ph, 0.0, 1.0);
}

std::array<double, 2> Materials::capacity_conductivity(int e, double xi, double eta) const {
  if (first_[e] < first_[e + 1]) {
    const auto c = grid_.element_center(e);
    const double x = c[0] + 0.5 * xi * grid_.hx(), y = c[1] + 0.5 * eta * grid_.hy(grid_.element_j(e));
    if (in_disk(e, x, y)) return {c_p_, k_p_};
  }
  const double ph = melt_fraction(e, xi, eta);
  return {ph + (1 - ph) * c_air_, ph + (1 - ph) * k_air_};
}

}  // namespace moldfill::thermal
