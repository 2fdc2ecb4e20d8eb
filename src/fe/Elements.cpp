#include "fe/Elements.h"

#include <stdexcept>
#include <string>

namespace moldfill::fe {

void gauss_legendre(int n, std::vector<double>& p, std::vector<double>& w) {
  // Newton iteration on P_n from the Chebyshev guess; n is small, so this costs nothing.
  if (n < 1 || n > 12)
    throw std::invalid_argument("gauss_legendre: n must be 1..12, got " + std::to_string(n));
  p.assign(n, 0.0);
  w.assign(n, 0.0);
  for (int k = 0; k < n; ++k) {
    double x = std::cos(M_PI * (k + 0.75) / (n + 0.5));
    double dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int m = 2; m <= n; ++m) {
        const double p2 = ((2 * m - 1) * x * p1 - (m - 1) * p0) / m;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    {
      double p0 = 1, p1 = x;
      for (int m = 2; m <= n; ++m) {
        const double p2 = ((2 * m - 1) * x * p1 - (m - 1) * p0) / m;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
    }
    p[n - 1 - k] = x;
    w[n - 1 - k] = 2 / ((1 - x * x) * dp * dp);
  }
}

QuadratureRule gauss_square(int n) {
  std::vector<double> p, w;
  gauss_legendre(n, p, w);
  QuadratureRule q;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      q.xi.push_back(p[a]);
      q.eta.push_back(p[b]);
      q.w.push_back(w[a] * w[b]);
    }
  return q;
}

}  // namespace moldfill::fe
