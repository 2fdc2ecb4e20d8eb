// Regular nx × ny grid of equal rectangles on [0, L] × [0, H]: the one mesh of the method.
//
// Elements are numbered e = i + nx·j (i along x, j along y). Q2 nodes sit on the (2nx+1)×(2ny+1)
// lattice of element corners, edge midpoints and centres; node (I, J) has index I + n_cols·J with
// n_cols = 2nx+1, or 2nx with periodic_x (column 2nx is column 0). Q1 vertices likewise on the
// (nx+1)×(ny+1) lattice. No physics here.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace moldfill::mesh {

/// A point located in the grid: element (i, j) and reference coordinates (xi, eta) in [-1, 1]².
struct Location {
  int i = 0, j = 0;
  double xi = 0, eta = 0;
};

enum class Side { bottom = 0, right = 1, top = 2, left = 3 };

class Grid {
 public:
  Grid(int nx, int ny, double length, double height, bool periodic_x = false);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double length() const { return length_; }
  double height() const { return height_; }
  double hx() const { return hx_; }
  double hy() const { return hy_; }
  bool periodic_x() const { return periodic_x_; }

  int n_elements() const { return nx_ * ny_; }
  int element(int i, int j) const { return i + nx_ * j; }
  int element_i(int e) const { return e % nx_; }
  int element_j(int e) const { return e / nx_; }
  /// Centre of element e.
  std::array<double, 2> element_center(int e) const {
    return {(element_i(e) + 0.5) * hx_, (element_j(e) + 0.5) * hy_};
  }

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
  std::array<double, 2> q2_node_position(int I, int J) const { return {0.5 * I * hx_, 0.5 * J * hy_}; }
  /// The 9 Q2 node indices of element e in the local order of fe::Q2 (a + 3b, a along x).
  std::array<int, 9> element_q2_nodes(int e) const;

  // --- Q1 vertex lattice (corners) ----------------------------------------------------------
  int n_q1_cols() const { return periodic_x_ ? nx_ : nx_ + 1; }
  int n_q1_nodes() const { return n_q1_cols() * (ny_ + 1); }

  /// O(1) point location. A point on an interior edge belongs to the element on its upper/right
  /// side, except on the domain's top/right edge. With periodic_x, x is wrapped into [0, L).
  /// Throws std::out_of_range for a point outside the domain (beyond a relative 1e-12).
  Location locate(double x, double y) const;
  /// True when (x, y) lies in the closed domain (x unrestricted with periodic_x).
  bool contains(double x, double y) const;
  /// x wrapped into [0, L) for periodic_x, unchanged otherwise.
  double wrap_x(double x) const;
  /// Physical point of a reference point in element (i, j).
  std::array<double, 2> to_physical(int i, int j, double xi, double eta) const {
    return {(i + 0.5 * (xi + 1)) * hx_, (j + 0.5 * (eta + 1)) * hy_};
  }

 private:
  int nx_, ny_;
  double length_, height_, hx_, hy_;
  bool periodic_x_;
};

}  // namespace moldfill::mesh
