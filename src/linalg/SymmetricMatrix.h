// Sparse symmetric matrix stored as its upper triangle (diagonal included) in CSR, with a fixed
// pattern built once from the coupling structure so that assembly writes values in place.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace moldfill::linalg {

class SymmetricMatrix {
 public:
  SymmetricMatrix() = default;
  /// Pattern from (row, col) pairs in any order and triangle; duplicates merged.
  SymmetricMatrix(int n, std::vector<std::pair<int, int>> entries);

  int n() const { return n_; }
  std::int64_t nnz() const { return static_cast<std::int64_t>(col_.size()); }
  std::span<const int> row_ptr() const { return row_ptr_; }
  std::span<const int> cols() const { return col_; }
  std::span<double> values() { return val_; }
  std::span<const double> values() const { return val_; }

  /// Position of (i, j) (either triangle) in values(), or -1 when outside the pattern.
  std::int64_t find(int i, int j) const {
    if (i > j) std::swap(i, j);
    const auto b = col_.begin() + row_ptr_[i], e = col_.begin() + row_ptr_[i + 1];
    const auto it = std::lower_bound(b, e, j);
    return (it != e && *it == j) ? it - col_.begin() : -1;
  }
  void set_zero() { std::fill(val_.begin(), val_.end(), 0.0); }
  /// y = A x with the full symmetric matrix.
  void multiply(std::span<const double> x, std::span<double> y) const;

 private:
  int n_ = 0;
  std::vector<int> row_ptr_, col_;
  std::vector<double> val_;
};

}  // namespace moldfill::linalg
