#include "linalg/SymmetricMatrix.h"

#include <stdexcept>

namespace moldfill::linalg {

SymmetricMatrix::SymmetricMatrix(int n, std::vector<std::pair<int, int>> entries) : n_(n) {
  for (auto& [i, j] : entries) {
    if (i > j) std::swap(i, j);
    if (i < 0 || j >= n) throw std::out_of_range("SymmetricMatrix: entry outside the matrix");
  }
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  row_ptr_.assign(n + 1, 0);
  col_.resize(entries.size());
  for (std::size_t k = 0; k < entries.size(); ++k) {
    ++row_ptr_[entries[k].first + 1];
    col_[k] = entries[k].second;
  }
  for (int i = 0; i < n; ++i) row_ptr_[i + 1] += row_ptr_[i];
  val_.assign(col_.size(), 0.0);
}

void SymmetricMatrix::multiply(std::span<const double> x, std::span<double> y) const {
  std::fill(y.begin(), y.end(), 0.0);
  for (int i = 0; i < n_; ++i)
    for (int k = row_ptr_[i]; k < row_ptr_[i + 1]; ++k) {
      const int j = col_[k];
      y[i] += val_[k] * x[j];
      if (j != i) y[j] += val_[k] * x[i];
    }
}

}  // namespace moldfill::linalg
