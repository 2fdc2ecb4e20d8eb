// The nx × ny grid of rectangles on [0, L] × [0, H]: the one mesh of the method. Columns are
// uniform (h_x = L/nx); rows are uniform (h_y = H/ny) or, with a wall cell h₀ (mesh.wall_cell),
// graded geometrically and symmetrically toward the centre line (docs/method.md "Graded rows"):
//
//   row j has height h₀ r^min(j, ny−1−j),   Σ_j h₀ r^min(j, ny−1−j) = H,
//
// the ratio r ≥ 1 solved once (bisection on the closed-form sum), the row edges y_0 = 0 < y_1 < … < y_ny = H
// stored and mirrored exactly (y_{ny−k} = H − y_k). The stored edges are the grid: every height,
// position and the point location derive from them.
//
// Elements are numbered e = i + nx·j (i along x, j along y). Q2 nodes sit on the (2nx+1)×(2ny+1)
// lattice of element corners, edge midpoints and centres; node (I, J) has index I + n_cols·J with
// n_cols = 2nx+1, or 2nx with periodic_x (column 2nx is column 0). Q1 vertices likewise on the
// (nx+1)×(ny+1) lattice. No physics here.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

namespace moldfill::mesh {

/// A point located in the grid: element (i, j) and reference coordinates (xi, eta) in [-1, 1]².
struct Location {
  int i = 0, j = 0;
  double xi = 0, eta = 0;
};

enum class Side { bottom = 0, right = 1, top = 2, left = 3 };

/// The largest row aspect ratio (h_x / h_y or h_y / h_x) at which Q2/P1disc keeps its pressure
/// accuracy: measured with bench/graded_rows (docs/decisions.md "Graded rows"); `moldfill check`
/// warns beyond it.
inline constexpr double kStableRowAspectRatio = 16;

/// The ratio r of the symmetric geometric rows: Σ_{j<ny} wall_cell r^min(j, ny−1−j) = height.
/// 1 for wall_cell·ny = height (uniform rows).
/// @throws std::invalid_argument unless 0 < wall_cell ≤ height/ny (and = height/ny for ny ≤ 2,
///         which have no interior row to grow).
double graded_ratio(int ny, double height, double wall_cell);

/// The rows' ratio, smallest and largest height without building the grid (no per-row work or
/// memory): the numbers Grid::ratio(), hy_min() and hy_max() return. Same errors as graded_ratio().
struct RowSizes {
  double ratio = 1, hy_min = 0, hy_max = 0;
};
RowSizes row_sizes(int ny, double height, std::optional<double> wall_cell);

class Grid {
 public:
  /// @param wall_cell  height of the first row at both walls (graded rows); absent, or equal to
  ///                   height/ny within 1e-12 relative: uniform rows.
  Grid(int nx, int ny, double length, double height, bool periodic_x = false,
       std::optional<double> wall_cell = std::nullopt);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double length() const { return length_; }
  double height() const { return height_; }
  double hx() const { return hx_; }
  /// Height of element row j.
  double hy(int j) const { return row_h_[j]; }
  double hy_min() const { return hy_min_; }
  /// The largest row (the centre row(s) when graded).
  double hy_max() const { return hy_max_; }
  bool graded() const { return graded_; }
  /// The growth ratio of the rows (1 when uniform).
  double ratio() const { return ratio_; }
  bool periodic_x() const { return periodic_x_; }
  /// Lower edge of row j, j in [0, ny] (y_edge(ny) = H).
  double y_edge(int j) const { return edge_[j]; }
  std::span<const double> row_edges() const { return edge_; }
  /// Total height of rows [j0, j1).
  double rows_height(int j0, int j1) const { return graded_ ? edge_[j1] - edge_[j0] : (j1 - j0) * hy_; }
  /// Rows of equal height share element data (kernels, mass matrices): row j uses the data of kind
  /// row_kind(j), one kind on uniform rows, one per row when graded.
  int n_row_kinds() const { return graded_ ? ny_ : 1; }
  int row_kind(int j) const { return graded_ ? j : 0; }

  int n_elements() const { return nx_ * ny_; }
  int element(int i, int j) const { return i + nx_ * j; }
  int element_i(int e) const { return e % nx_; }
  int element_j(int e) const { return e / nx_; }
  /// Centre of element e.
  std::array<double, 2> element_center(int e) const {
    return {(element_i(e) + 0.5) * hx_, node_y_[2 * element_j(e) + 1]};
  }
  /// Area of an element of row j.
  double element_area(int j) const { return hx_ * row_h_[j]; }

  // --- Q2 node lattice -------------------------------------------------------------------
  int n_q2_cols() const { return periodic_x_ ? 2 * nx_ : 2 * nx_ + 1; }
  int n_q2_rows() const { return 2 * ny_ + 1; }
  int n_q2_nodes() const { return n_q2_cols() * n_q2_rows(); }
  /// Index of lattice node (I, J), I in [0, 2nx], J in [0, 2ny]; I = 2nx wraps with periodic_x.
  int q2_node(int I, int J) const {
    if (periodic_x_ && I == 2 * nx_) I = 0;
    return I + n_q2_cols() * J;
  }
  /// Physical position of lattice node (I, J).
  std::array<double, 2> q2_node_position(int I, int J) const { return {0.5 * I * hx_, node_y_[J]}; }
  /// y of lattice row J (row edges at even J, row middles at odd J), J in [0, 2ny].
  double q2_row_y(int J) const { return node_y_[J]; }
  std::span<const double> q2_row_ys() const { return node_y_; }
  /// The 9 Q2 node indices of element e in the local order of fe::Q2 (a + 3b, a along x).
  std::array<int, 9> element_q2_nodes(int e) const;

  // --- Q1 vertex lattice (corners) ----------------------------------------------------------
  int n_q1_cols() const { return periodic_x_ ? nx_ : nx_ + 1; }
  int n_q1_nodes() const { return n_q1_cols() * (ny_ + 1); }

  /// O(1) point location. A point on an interior edge belongs to the element on its upper/right
  /// side, except on the domain's top/right edge. With periodic_x, x is wrapped into [0, L).
  /// Throws std::out_of_range for a point outside the domain (beyond a relative 1e-12).
  Location locate(double x, double y) const;
  /// The row that owns y (the rule of locate), y clamped into [0, H].
  int row_of(double y) const;
  /// The closed-form estimate of row_of (the inverted geometric series), within one row of it; for
  /// tests of the location.
  int row_estimate(double y) const;
  /// ⌊y/h_y⌋ on uniform rows; when graded the same idea: −1 below the domain, ny above, else row_of.
  int row_floor(double y) const;
  /// True when (x, y) lies in the closed domain (x unrestricted with periodic_x).
  bool contains(double x, double y) const;
  /// x wrapped into [0, L) for periodic_x, unchanged otherwise.
  double wrap_x(double x) const;
  /// Physical point of a reference point in element (i, j).
  std::array<double, 2> to_physical(int i, int j, double xi, double eta) const {
    const double y = graded_ ? edge_[j] + 0.5 * (eta + 1) * row_h_[j] : (j + 0.5 * (eta + 1)) * hy_;
    return {(i + 0.5 * (xi + 1)) * hx_, y};
  }

 private:
  int nx_, ny_;
  double length_, height_, hx_, hy_ = 0;  // hy_: the uniform row height (unused when graded)
  bool periodic_x_;
  bool graded_ = false;
  double ratio_ = 1, wall_cell_ = 0, hy_min_ = 0, hy_max_ = 0;
  std::vector<double> edge_;    // ny + 1 row edges
  std::vector<double> row_h_;   // ny row heights (edge differences)
  std::vector<double> node_y_;  // 2ny + 1 lattice row positions
};

}  // namespace moldfill::mesh
