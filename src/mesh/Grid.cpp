#include "mesh/Grid.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace moldfill::mesh {

Grid::Grid(int nx, int ny, double length, double height, bool periodic_x)
    : nx_(nx), ny_(ny), length_(length), height_(height), periodic_x_(periodic_x) {
  if (nx < 1 || ny < 1)
    throw std::invalid_argument("grid: nx and ny must be >= 1, got " + std::to_string(nx) + " x " +
                                std::to_string(ny));
  if (!(length > 0) || !(height > 0)) throw std::invalid_argument("grid: length and height must be > 0");
  if (periodic_x && nx < 2) throw std::invalid_argument("grid: periodic_x needs nx >= 2");
  hx_ = length / nx;
  hy_ = height / ny;
}

std::array<int, 9> Grid::element_q2_nodes(int e) const {
  const int i = element_i(e), j = element_j(e);
  std::array<int, 9> n{};
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) n[a + 3 * b] = q2_node(2 * i + a, 2 * j + b);
  return n;
}

double Grid::wrap_x(double x) const {
  if (!periodic_x_) return x;
  double w = std::fmod(x, length_);
  if (w < 0) w += length_;
  if (w >= length_) w = 0;
  return w;
}

bool Grid::contains(double x, double y) const {
  const double tx = 1e-12 * length_, ty = 1e-12 * height_;
  if (y < -ty || y > height_ + ty) return false;
  if (periodic_x_) return std::isfinite(x);
  return x >= -tx && x <= length_ + tx;
}

Location Grid::locate(double x, double y) const {
  if (!contains(x, y))
    throw std::out_of_range("point (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the domain");
  x = wrap_x(x);
  const double sx = x / hx_, sy = y / hy_;
  int i = static_cast<int>(std::floor(sx)), j = static_cast<int>(std::floor(sy));
  i = std::clamp(i, 0, nx_ - 1);
  j = std::clamp(j, 0, ny_ - 1);
  Location loc;
  loc.i = i;
  loc.j = j;
  loc.xi = 2 * (sx - i) - 1;
  loc.eta = 2 * (sy - j) - 1;
  return loc;
}

}  // namespace moldfill::mesh
