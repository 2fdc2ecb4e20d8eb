#include <gtest/gtest.h>

#include <cmath>

#include "fe/Elements.h"

using namespace moldfill::fe;

TEST(Fe, Q2PartitionOfUnityAndKroneckerDelta) {
  for (double xi : {-0.7, 0.1, 0.93})
    for (double eta : {-0.2, 0.55}) {
      const auto v = Q2::values(xi, eta);
      std::array<double, 9> gx{}, gy{};
      Q2::gradients(xi, eta, gx, gy);
      double s = 0, sx = 0, sy = 0;
      for (int a = 0; a < 9; ++a) s += v[a], sx += gx[a], sy += gy[a];
      EXPECT_NEAR(s, 1, 1e-14);
      EXPECT_NEAR(sx, 0, 1e-14);
      EXPECT_NEAR(sy, 0, 1e-14);
    }
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) {
      const auto v = Q2::values(a - 1.0, b - 1.0);
      for (int k = 0; k < 9; ++k) EXPECT_NEAR(v[k], k == a + 3 * b ? 1 : 0, 1e-15);
    }
}

TEST(Fe, Q2InterpolatesBiquadraticsExactly) {
  auto f = [](double x, double y) {
    return 1 + 2 * x - y + 3 * x * y + x * x * y * y - 0.5 * x * x * y + y * y;
  };
  auto fx = [](double x, double y) { return 2 + 3 * y + 2 * x * y * y - x * y; };
  auto fy = [](double x, double y) { return -1 + 3 * x + 2 * x * x * y - 0.5 * x * x + 2 * y; };
  std::array<double, 9> nodal{};
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) nodal[a + 3 * b] = f(a - 1.0, b - 1.0);
  for (double xi : {-0.9, -0.3, 0.4, 0.8})
    for (double eta : {-0.6, 0.0, 0.7}) {
      const auto v = Q2::values(xi, eta);
      std::array<double, 9> gx{}, gy{};
      Q2::gradients(xi, eta, gx, gy);
      double s = 0, sx = 0, sy = 0;
      for (int a = 0; a < 9; ++a) s += v[a] * nodal[a], sx += gx[a] * nodal[a], sy += gy[a] * nodal[a];
      EXPECT_NEAR(s, f(xi, eta), 1e-13);
      EXPECT_NEAR(sx, fx(xi, eta), 1e-13);
      EXPECT_NEAR(sy, fy(xi, eta), 1e-13);
    }
}

TEST(Fe, Q1PartitionAndBilinearExactness) {
  std::array<double, 4> nodal{};
  auto f = [](double x, double y) { return 0.3 - x + 2 * y + 1.5 * x * y; };
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) nodal[a + 2 * b] = f(2 * a - 1.0, 2 * b - 1.0);
  const auto v = Q1::values(0.2, -0.4);
  double s = 0, sum = 0;
  for (int k = 0; k < 4; ++k) s += v[k] * nodal[k], sum += v[k];
  EXPECT_NEAR(sum, 1, 1e-15);
  EXPECT_NEAR(s, f(0.2, -0.4), 1e-14);
}

TEST(Fe, GaussRulesIntegratePolynomialsToTheirDegree) {
  for (int n = 1; n <= 6; ++n) {
    std::vector<double> p, w;
    gauss_legendre(n, p, w);
    for (int deg = 0; deg <= 2 * n - 1; ++deg) {
      double s = 0;
      for (int k = 0; k < n; ++k) s += w[k] * std::pow(p[k], deg);
      const double exact = deg % 2 ? 0.0 : 2.0 / (deg + 1);
      EXPECT_NEAR(s, exact, 1e-14) << "n = " << n << ", degree " << deg;
    }
    // and not one degree more (even degree 2n)
    double s = 0;
    for (int k = 0; k < n; ++k) s += w[k] * std::pow(p[k], 2 * n);
    EXPECT_GT(std::abs(s - 2.0 / (2 * n + 1)), 1e-6);
  }
  const auto q = gauss_square(3);
  double area = 0;
  for (int k = 0; k < q.size(); ++k) area += q.w[k];
  EXPECT_NEAR(area, 4, 1e-14);
}
