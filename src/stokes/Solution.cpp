#include "stokes/Solution.h"

#include <cmath>
#include <vector>

#include "fe/Elements.h"

namespace moldfill::stokes {

double PointValue::shear_rate() const {
  const double s = dudy + dvdx;
  return std::sqrt(2 * dudx * dudx + 2 * dvdy * dvdy + s * s);
}

PointValue evaluate(const mesh::Grid& grid, const FlowSolution& s, int i, int j, double xi, double eta) {
  const int e = grid.element(i, j);
  const auto nodes = grid.element_q2_nodes(e);
  const auto N = fe::Q2::values(xi, eta);
  std::array<double, 9> gx{}, gy{};
  fe::Q2::gradients(xi, eta, gx, gy);
  const double jx = 2 / grid.hx(), jy = 2 / grid.hy(j);
  PointValue r;
  for (int a = 0; a < 9; ++a) {
    const double ua = s.velocity[2 * nodes[a]], va = s.velocity[2 * nodes[a] + 1];
    r.u += N[a] * ua;
    r.v += N[a] * va;
    r.dudx += jx * gx[a] * ua;
    r.dudy += jy * gy[a] * ua;
    r.dvdx += jx * gx[a] * va;
    r.dvdy += jy * gy[a] * va;
  }
  if (!s.pressure.empty()) {
    const double dx = 0.5 * xi * grid.hx(), dy = 0.5 * eta * grid.hy(j);
    r.p = s.pressure[3 * e] + s.pressure[3 * e + 1] * dx + s.pressure[3 * e + 2] * dy;
  }
  return r;
}

PointValue evaluate(const mesh::Grid& grid, const FlowSolution& s, double x, double y) {
  const auto loc = grid.locate(x, y);
  return evaluate(grid, s, loc.i, loc.j, loc.xi, loc.eta);
}

double strain_rate_energy(const mesh::Grid& grid, const FlowSolution& s) {
  std::vector<double> xg, wg;
  fe::gauss_legendre(3, xg, wg);
  double sum = 0;
  for (int j = 0; j < grid.ny(); ++j)
    for (int i = 0; i < grid.nx(); ++i)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const double g = evaluate(grid, s, i, j, xg[a], xg[b]).shear_rate();
          sum += wg[a] * wg[b] * 0.25 * grid.hx() * grid.hy(j) * g * g;
        }
  return sum;
}

}  // namespace moldfill::stokes
