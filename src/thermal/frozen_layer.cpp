#include "thermal/frozen_layer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "fe/Elements.h"

namespace moldfill::thermal {

std::vector<double> station_positions(const ThermalSpec& spec, double buffer_length, double length) {
  if (!spec.stations.empty()) return spec.stations;
  std::vector<double> r;
  for (int k = 1; buffer_length + k < length - 1e-12; ++k) r.push_back(buffer_length + k);
  return r;
}

namespace {

/// The element columns the line x runs through, with the ξ of x in each: one, or two when x lies on
/// an element edge (the line takes the mean of both traces).
struct Column {
  int i;
  double xi;
};
std::vector<Column> columns_at(const mesh::Grid& g, double x) {
  const double s = x / g.hx();
  const long k = std::lround(s);
  if (std::abs(s - static_cast<double>(k)) < 1e-9) {
    const int n = g.nx();
    if (k > 0 && k < n) return {{static_cast<int>(k) - 1, 1.0}, {static_cast<int>(k), -1.0}};
    if (g.periodic_x()) return {{n - 1, 1.0}, {0, -1.0}};
    return k <= 0 ? std::vector<Column>{{0, -1.0}} : std::vector<Column>{{n - 1, 1.0}};
  }
  const int i = std::clamp(static_cast<int>(std::floor(s)), 0, g.nx() - 1);
  return {{i, std::clamp(2 * (s - i) - 1, -1.0, 1.0)}};
}

double q1_at(std::span<const double> f, int e, double xi, double eta) {
  const auto N = fe::Q1::values(xi, eta);
  double v = 0;
  for (int k = 0; k < 4; ++k) v += N[k] * f[4 * e + k];
  return v;
}

}  // namespace

StationRow measure_station(const mesh::Grid& grid, const Materials& mat, const WallCondition& wall,
                           std::span<const double> theta, std::span<const double> phi,
                           std::span<const double> velocity, const NoFlow& no_flow, double x) {
  const auto cols = columns_at(grid, x);
  const double w_col = 1.0 / static_cast<double>(cols.size());
  const int ny = grid.ny();
  const double H = grid.height();
  auto mean = [&](std::span<const double> f, int j, double eta) {
    double v = 0;
    for (const auto& c : cols) v += w_col * q1_at(f, grid.element(c.i, j), c.xi, eta);
    return v;
  };
  auto phi_at = [&](int j, double eta) { return phi.empty() ? 1.0 : mean(phi, j, eta); };
  StationRow r;
  r.x = x;

  // ∫ φ dy, ∫ φ u dy, ∫ φ u θ dy by 3 Gauss points per element
  std::vector<double> gp, gw;
  fe::gauss_legendre(3, gp, gw);
  double m = 0, q = 0, qt = 0;
  for (int j = 0; j < ny; ++j) {
    const double J = 0.5 * grid.hy(j);
    for (int g = 0; g < 3; ++g) {
      const double eta = gp[g];
      double u = 0;
      for (const auto& c : cols) {
        const int e = grid.element(c.i, j);
        const auto N = fe::Q2::values(c.xi, eta);
        const auto nodes = grid.element_q2_nodes(e);
        for (int a = 0; a < 9; ++a) u += w_col * N[a] * velocity[2 * nodes[a]];
      }
      const double ph = phi_at(j, eta), th = mean(theta, j, eta);
      m += gw[g] * J * ph;
      q += gw[g] * J * ph * u;
      qt += gw[g] * J * ph * u * th;
    }
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const bool covered = m >= 0.5 * H;
  r.bulk_temperature = covered && q > 0 ? qt / q : nan;

  // the frozen thickness from one wall: the first θ = θ_nf crossing walking away from it
  auto frozen_from = [&](bool bottom) -> double {
    if (!covered) return nan;
    if (!no_flow.enabled) return 0.0;
    const double tn = no_flow.temperature;
    const int j_wall = bottom ? 0 : ny - 1;
    const double eta_wall = bottom ? -1.0 : 1.0;
    if (phi_at(j_wall, eta_wall) < 0.5) return 0.0;  // a dry wall: no melt to freeze yet
    double dist = 0;
    for (int k = 0; k < ny; ++k) {
      const int j = bottom ? k : ny - 1 - k;
      const double near = mean(theta, j, bottom ? -1.0 : 1.0), far = mean(theta, j, bottom ? 1.0 : -1.0);
      if (near >= tn) return dist;  // at the wall, or a jump across the edge below that passes θ_nf
      const double h = grid.hy(j);
      if (far >= tn) return dist + h * (tn - near) / (far - near);
      dist += h;
    }
    return H;
  };
  r.frozen_bottom = frozen_from(true);
  r.frozen_top = frozen_from(false);

  // the heat into each wall: the SIPG boundary flux of the discrete θ
  auto heat_flux = [&](bool bottom) {
    const int j = bottom ? 0 : ny - 1;
    const double eta = bottom ? -1.0 : 1.0, ny_out = bottom ? -1.0 : 1.0;
    const WallPoint wp = wall(bottom ? mesh::Side::bottom : mesh::Side::top, x);
    double flux = 0;
    for (const auto& c : cols) {
      const int e = grid.element(c.i, j);
      const double th = q1_at(theta, e, c.xi, eta);
      if (wp.kind == WallPoint::robin) {
        flux += w_col * wp.value * th;
      } else if (wp.kind == WallPoint::dirichlet) {
        std::array<double, 4> gx{}, gy{};
        fe::Q1::gradients(c.xi, eta, gx, gy);
        double dthdy = 0;
        for (int k = 0; k < 4; ++k) dthdy += gy[k] * theta[4 * e + k];
        dthdy *= 2 / grid.hy(j);
        const double k_star = mat.capacity_conductivity(e, c.xi, eta)[1];
        const double sigma = EnergyOperator::penalty * k_star / grid.hy(j);
        flux += w_col * (-k_star * dthdy * ny_out + sigma * (th - wp.value));
      }
    }
    return flux;
  };
  r.wall_heat_flux_bottom = heat_flux(true);
  r.wall_heat_flux_top = heat_flux(false);
  return r;
}

}  // namespace moldfill::thermal
