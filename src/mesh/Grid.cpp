#include "mesh/Grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace moldfill::mesh {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

/// Σ_{i<k} r^i = (r^k − 1)/(r − 1) in closed form (expm1/log1p keep r → 1 accurate): no per-row work,
/// so that a case naming millions of rows is checked at once.
double geometric_sum(int k, double r) {
  if (k <= 1) return k;
  const double q = r - 1;
  return q == 0 ? k : std::expm1(k * std::log1p(q)) / q;
}

/// Σ_{j<ny} r^min(j, ny−1−j): both halves and, for ny odd, the centre row.
double row_sum(int ny, double r) {
  const int m = ny / 2;
  return 2 * geometric_sum(m, r) + (ny % 2 == 1 ? std::pow(r, m) : 0.0);
}

bool uniform_rows(int ny, double height, double wall_cell) {
  return std::abs(wall_cell * ny - height) <= 1e-12 * height;
}

}  // namespace

double graded_ratio(int ny, double height, double wall_cell) {
  if (!(wall_cell > 0) || !std::isfinite(wall_cell))
    throw std::invalid_argument("grid: the wall cell must be > 0, got " + num(wall_cell));
  if (uniform_rows(ny, height, wall_cell)) return 1;
  if (wall_cell * ny > height)
    throw std::invalid_argument(
        "grid: the wall cell " + num(wall_cell) + " times ny = " + std::to_string(ny) +
        " exceeds the height " + num(height) +
        ": graded rows are finer at the walls, wall_cell <= height/ny = " + num(height / ny));
  if (ny <= 2)
    throw std::invalid_argument("grid: " + std::to_string(ny) +
                                " row(s) cannot be graded (no row between the wall rows): wall_cell must "
                                "be height/ny = " +
                                num(height / ny) + " or ny >= 3");
  // Σ grows strictly with r from ny (r = 1) past H/h₀ at r_hi, where the largest term alone is H/h₀.
  const double target = height / wall_cell;
  const int e_max = (ny - 1) / 2;
  double lo = 1, hi = std::pow(target, 1.0 / e_max);
  while (row_sum(ny, hi) < target) hi *= 2;  // (only round-off can make r_hi short)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (row_sum(ny, mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {
/// y_k, k ≤ ny/2: the lower edge of row k counted from the bottom wall.
double graded_edge(int k, double wall_cell, double ratio) { return wall_cell * geometric_sum(k, ratio); }
}  // namespace

RowSizes row_sizes(int ny, double height, std::optional<double> wall_cell) {
  if (ny < 1 || !(height > 0)) throw std::invalid_argument("grid: ny must be >= 1 and height > 0");
  const double r = wall_cell ? graded_ratio(ny, height, *wall_cell) : 1.0;
  if (r == 1) return {1.0, height / ny, height / ny};
  // the centre row: [y_{m−1}, H/2] for ny = 2m, [y_m, H − y_m] for ny = 2m + 1 (the edges as stored)
  const int m = ny / 2;
  const double centre = ny % 2 == 0
                            ? 0.5 * height - graded_edge(m - 1, *wall_cell, r)
                            : (height - graded_edge(m, *wall_cell, r)) - graded_edge(m, *wall_cell, r);
  return {r, graded_edge(1, *wall_cell, r), centre};
}

Grid::Grid(int nx, int ny, double length, double height, bool periodic_x, std::optional<double> wall_cell)
    : nx_(nx), ny_(ny), length_(length), height_(height), periodic_x_(periodic_x) {
  if (nx < 1 || ny < 1)
    throw std::invalid_argument("grid: nx and ny must be >= 1, got " + std::to_string(nx) + " x " +
                                std::to_string(ny));
  if (!(length > 0) || !(height > 0)) throw std::invalid_argument("grid: length and height must be > 0");
  if (periodic_x && nx < 2) throw std::invalid_argument("grid: periodic_x needs nx >= 2");
  hx_ = length / nx;
  edge_.resize(ny + 1);
  row_h_.resize(ny);
  node_y_.resize(2 * ny + 1);
  const RowSizes sizes = row_sizes(ny, height, wall_cell);
  ratio_ = sizes.ratio;
  graded_ = ratio_ != 1;
  if (!graded_) {
    hy_ = height / ny;
    for (int J = 0; J <= 2 * ny; ++J) node_y_[J] = 0.5 * J * hy_;
    for (int j = 0; j <= ny; ++j) edge_[j] = node_y_[2 * j];
    std::fill(row_h_.begin(), row_h_.end(), hy_);
    hy_min_ = hy_max_ = hy_;
    return;
  }
  // the lower half from the wall, the upper half its mirror image (exactly symmetric); with ny even
  // the centre edge is H/2, with ny odd the centre row spans the rest
  wall_cell_ = *wall_cell;
  const int m = ny / 2;
  edge_[0] = 0;
  for (int k = 1; k <= m; ++k) edge_[k] = graded_edge(k, wall_cell_, ratio_);
  if (ny % 2 == 0) edge_[m] = 0.5 * height;
  for (int k = 0; k <= m; ++k) edge_[ny - k] = height - edge_[k];
  for (int j = 0; j < ny; ++j) {
    row_h_[j] = edge_[j + 1] - edge_[j];
    if (!(row_h_[j] > 0)) throw std::logic_error("grid: graded rows are not increasing");
    node_y_[2 * j] = edge_[j];
    node_y_[2 * j + 1] = 0.5 * (edge_[j] + edge_[j + 1]);
  }
  node_y_[2 * ny] = height;
  hy_min_ = sizes.hy_min;  // the wall rows and the centre row, the same numbers as row_sizes()
  hy_max_ = sizes.hy_max;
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

int Grid::row_estimate(double y) const {
  if (!graded_) return std::clamp(static_cast<int>(std::floor(y / hy_)), 0, ny_ - 1);
  // the wall distance d = min(y, H − y) lies k rows in where h₀ (r^k − 1)/(r − 1) = d:
  // k = log(1 + d (r − 1)/h₀) / log r (log1p keeps r → 1 accurate)
  const bool lower = y <= 0.5 * height_;
  const double d = std::max(0.0, lower ? y : height_ - y), q = ratio_ - 1;
  const double k = std::log1p(d * q / wall_cell_) / std::log1p(q);
  const int kf = static_cast<int>(std::min(std::floor(k), static_cast<double>(ny_)));
  return std::clamp(lower ? kf : ny_ - 1 - kf, 0, ny_ - 1);
}

int Grid::row_of(double y) const {
  int j = row_estimate(y);
  if (!graded_) return j;
  // the stored edges decide: y on an interior edge belongs to the row above it
  while (j > 0 && y < edge_[j]) --j;
  while (j < ny_ - 1 && y >= edge_[j + 1]) ++j;
  return j;
}

int Grid::row_floor(double y) const {
  if (!graded_) return static_cast<int>(std::floor(y / hy_));
  if (y < 0) return -1;
  if (y >= height_) return ny_;
  return row_of(y);
}

Location Grid::locate(double x, double y) const {
  if (!contains(x, y))
    throw std::out_of_range("point (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the domain");
  x = wrap_x(x);
  const double sx = x / hx_;
  int i = static_cast<int>(std::floor(sx));
  i = std::clamp(i, 0, nx_ - 1);
  Location loc;
  loc.i = i;
  loc.xi = 2 * (sx - i) - 1;
  if (!graded_) {
    const double sy = y / hy_;
    const int j = std::clamp(static_cast<int>(std::floor(sy)), 0, ny_ - 1);
    loc.j = j;
    loc.eta = 2 * (sy - j) - 1;
    return loc;
  }
  loc.j = row_of(y);
  loc.eta = 2 * (y - edge_[loc.j]) / row_h_[loc.j] - 1;
  return loc;
}

}  // namespace moldfill::mesh
