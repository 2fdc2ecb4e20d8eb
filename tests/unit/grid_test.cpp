#include "mesh/Grid.h"

#include <gtest/gtest.h>

using moldfill::mesh::Grid;

TEST(Grid, ElementAndNodeNumbering) {
  const Grid g(4, 3, 2.0, 1.5);
  EXPECT_EQ(g.n_elements(), 12);
  EXPECT_EQ(g.n_q2_nodes(), 9 * 7);
  EXPECT_EQ(g.n_q1_nodes(), 5 * 4);
  for (int e = 0; e < g.n_elements(); ++e) EXPECT_EQ(g.element(g.element_i(e), g.element_j(e)), e);
  const auto n = g.element_q2_nodes(g.element(1, 2));
  EXPECT_EQ(n[0], g.q2_node(2, 4));
  EXPECT_EQ(n[8], g.q2_node(4, 6));
}

TEST(Grid, PeriodicIdentifiesLeftAndRightColumns) {
  const Grid g(4, 2, 1.0, 1.0, true);
  EXPECT_EQ(g.n_q2_nodes(), 8 * 5);
  EXPECT_EQ(g.q2_node(8, 3), g.q2_node(0, 3));
  const auto last = g.element_q2_nodes(g.element(3, 0));
  const auto first = g.element_q2_nodes(g.element(0, 0));
  EXPECT_EQ(last[2], first[0]);
  EXPECT_EQ(last[8], first[6]);
  EXPECT_NEAR(g.wrap_x(1.25), 0.25, 1e-15);
  EXPECT_NEAR(g.wrap_x(-0.25), 0.75, 1e-15);
}

TEST(Grid, LocateUpperRightOnEdgesAndInsideOnBoundary) {
  const Grid g(4, 2, 2.0, 1.0);  // hx = 0.5, hy = 0.5
  auto l = g.locate(0.5, 0.5);   // interior vertex -> element (1, 1)
  EXPECT_EQ(l.i, 1);
  EXPECT_EQ(l.j, 1);
  EXPECT_NEAR(l.xi, -1, 1e-14);
  EXPECT_NEAR(l.eta, -1, 1e-14);
  l = g.locate(2.0, 1.0);  // top-right corner -> last element
  EXPECT_EQ(l.i, 3);
  EXPECT_EQ(l.j, 1);
  EXPECT_NEAR(l.xi, 1, 1e-14);
  l = g.locate(0.8, 0.1);
  EXPECT_EQ(l.i, 1);
  EXPECT_EQ(l.j, 0);
  EXPECT_NEAR(l.xi, 2 * (0.8 / 0.5 - 1) - 1, 1e-14);
  EXPECT_THROW(g.locate(2.1, 0.5), std::out_of_range);
  EXPECT_THROW(g.locate(1.0, -0.01), std::out_of_range);
}

// ---- graded rows (mesh.wall_cell) --------------------------------------------------------------

#include <algorithm>
#include <cmath>
#include <random>

namespace {

/// The row owning y by the stored edges (binary search): the last edge <= y, the top row at y = H.
int row_by_search(const Grid& g, double y) {
  const auto e = g.row_edges();
  const int j = static_cast<int>(std::upper_bound(e.begin(), e.end(), y) - e.begin()) - 1;
  return std::clamp(j, 0, g.ny() - 1);
}

}  // namespace

TEST(GradedGrid, RowsAreSymmetricGeometricAndFillTheHeight) {
  for (const int ny : {3, 4, 7, 8, 40, 41, 80}) {
    const double H = 1.0, h0 = 0.25 * H / ny;
    const Grid g(10, ny, 10.0, H, false, h0);
    ASSERT_TRUE(g.graded()) << ny;
    EXPECT_GT(g.ratio(), 1) << ny;
    EXPECT_EQ(g.y_edge(0), 0.0);
    EXPECT_EQ(g.y_edge(ny), H);
    EXPECT_NEAR(g.hy(0), h0, 1e-14);
    EXPECT_NEAR(g.hy(ny - 1), h0, 1e-14);
    double sum = 0;
    for (int j = 0; j < ny; ++j) {
      sum += g.hy(j);
      EXPECT_NEAR(g.hy(j), g.hy(ny - 1 - j), 1e-14) << "mirror row " << j;
      // geometric toward the centre line with the one ratio
      const int k = std::min(j, ny - 1 - j);
      EXPECT_NEAR(g.hy(j), h0 * std::pow(g.ratio(), k), 1e-12) << "row " << j << " of " << ny;
    }
    EXPECT_NEAR(sum, H, 1e-13);
    for (int k = 0; k <= ny / 2; ++k) EXPECT_EQ(g.y_edge(ny - k), H - g.y_edge(k)) << "mirror edge " << k;
    EXPECT_NEAR(g.hy_max(), h0 * std::pow(g.ratio(), (ny - 1) / 2), 1e-12);
    EXPECT_NEAR(g.hy_min(), h0, 1e-14);
    if (ny % 2 == 0)
      EXPECT_EQ(g.y_edge(ny / 2), 0.5 * H);
    else
      EXPECT_NEAR(g.q2_row_y(ny), 0.5 * H, 1e-15);  // the centre row's middle
    // the Q2 lattice: edges at even J, row middles at odd J
    for (int j = 0; j < ny; ++j) {
      EXPECT_EQ(g.q2_row_y(2 * j), g.y_edge(j));
      EXPECT_NEAR(g.q2_row_y(2 * j + 1), g.y_edge(j) + 0.5 * g.hy(j), 1e-15);
    }
  }
}

TEST(GradedGrid, RatioOfAKnownSum) {
  // ny = 4, h0 = 0.1, H = 1: 2 · 0.1 (1 + r) = 1 → r = 4
  EXPECT_NEAR(moldfill::mesh::graded_ratio(4, 1.0, 0.1), 4.0, 1e-14);
  // ny = 5: 0.1 (2 + 2r + r²) = 1 → r = −1 + √9 = 2
  EXPECT_NEAR(moldfill::mesh::graded_ratio(5, 1.0, 0.1), 2.0, 1e-14);
  // a strong grading: 40 rows, the wall row 1/100 of uniform
  const double r = moldfill::mesh::graded_ratio(40, 1.0, 0.025 / 100);
  double s = 0;
  for (int j = 0; j < 40; ++j) s += 0.025 / 100 * std::pow(r, std::min(j, 39 - j));
  EXPECT_NEAR(s, 1.0, 1e-13);
}

TEST(GradedGrid, UniformWallCellIsTheUniformGrid) {
  const Grid a(10, 8, 5.0, 1.0), b(10, 8, 5.0, 1.0, false, 1.0 / 8);
  EXPECT_FALSE(b.graded());
  EXPECT_EQ(b.ratio(), 1.0);
  for (int J = 0; J < a.n_q2_rows(); ++J) EXPECT_EQ(a.q2_row_y(J), b.q2_row_y(J));
  for (int j = 0; j < a.ny(); ++j) EXPECT_EQ(a.hy(j), b.hy(j));
}

TEST(GradedGrid, RefusesCoarserThanUniformAndNonPositive) {
  EXPECT_THROW(Grid(4, 8, 1.0, 1.0, false, 0.0), std::invalid_argument);
  EXPECT_THROW(Grid(4, 8, 1.0, 1.0, false, -0.01), std::invalid_argument);
  EXPECT_THROW(Grid(4, 8, 1.0, 1.0, false, 0.2), std::invalid_argument);  // 0.2 · 8 > 1
  EXPECT_THROW(Grid(4, 2, 1.0, 1.0, false, 0.2), std::invalid_argument);  // two rows cannot grade
  EXPECT_NO_THROW(Grid(4, 2, 1.0, 1.0, false, 0.5));
  try {
    Grid(4, 8, 1.0, 1.0, false, 0.2);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("height/ny = 0.125"), std::string::npos) << e.what();
  }
}

TEST(GradedGrid, LocationOnEveryEdgeFollowsTheStoredEdges) {
  for (const int ny : {3, 8, 9, 40, 41}) {
    for (const double frac : {0.9, 0.25, 0.01}) {
      const double H = 1.3;
      const Grid g(7, ny, 2.0, H, false, frac * H / ny);
      for (int j = 0; j <= ny; ++j) {
        const double y = g.y_edge(j);
        const int expect = std::min(j, ny - 1);  // an interior edge belongs to the row above
        EXPECT_EQ(g.row_of(y), expect) << "edge " << j << " ny " << ny << " frac " << frac;
        EXPECT_LE(std::abs(g.row_estimate(y) - expect), 1) << "edge " << j;
        const auto l = g.locate(0.3, y);
        EXPECT_EQ(l.j, expect);
        EXPECT_DOUBLE_EQ(l.eta, j < ny ? -1.0 : 1.0);
        // the neighbouring doubles: below an interior edge is the row below
        if (j > 0 && j < ny) {
          const double below = std::nextafter(y, -1.0), above = std::nextafter(y, 2.0);
          EXPECT_EQ(g.row_of(below), j - 1) << "just below edge " << j;
          EXPECT_EQ(g.row_of(above), j) << "just above edge " << j;
          EXPECT_EQ(g.row_of(below), row_by_search(g, below));
        }
      }
    }
  }
}

TEST(GradedGrid, LocationOfRandomPointsMatchesASearchAndInvertsToPhysical) {
  std::mt19937_64 rng(7);
  for (const int ny : {5, 16, 41, 80}) {
    const double H = 1.0;
    const Grid g(20, ny, 10.0, H, false, 0.1 * H / ny);
    std::uniform_real_distribution<double> ux(0, 10.0), uy(0, H);
    int max_off = 0;
    for (int n = 0; n < 20000; ++n) {
      const double x = ux(rng), y = uy(rng);
      const int j = row_by_search(g, y);
      ASSERT_EQ(g.row_of(y), j) << "y " << y;
      max_off = std::max(max_off, std::abs(g.row_estimate(y) - j));
      const auto l = g.locate(x, y);
      ASSERT_EQ(l.j, j);
      ASSERT_GE(l.eta, -1.0);
      ASSERT_LT(l.eta, 1.0);
      const auto p = g.to_physical(l.i, l.j, l.xi, l.eta);
      EXPECT_NEAR(p[0], x, 1e-12);
      EXPECT_NEAR(p[1], y, 1e-14);
    }
    EXPECT_LE(max_off, 1) << "the closed form is more than one row off, ny " << ny;
  }
}

TEST(GradedGrid, RowFloorOutsideAndElementCentres) {
  const Grid g(4, 9, 1.0, 1.0, false, 0.02);
  EXPECT_EQ(g.row_floor(-0.01), -1);
  EXPECT_EQ(g.row_floor(1.0), 9);
  EXPECT_EQ(g.row_floor(0.5), 4);
  for (int e = 0; e < g.n_elements(); ++e) {
    const int j = g.element_j(e);
    EXPECT_NEAR(g.element_center(e)[1], 0.5 * (g.y_edge(j) + g.y_edge(j + 1)), 1e-15);
    EXPECT_NEAR(g.element_area(j), g.hx() * g.hy(j), 1e-17);
  }
  EXPECT_DOUBLE_EQ(g.rows_height(2, 5), g.y_edge(5) - g.y_edge(2));
}

TEST(GradedGrid, RowSizesWithoutTheGridAreTheGridsNumbers) {
  // row_sizes() is what the case checks use (no per-row memory): it must give exactly the numbers
  // of the grid it stands for, even and odd ny, mild and strong grading, uniform rows
  for (const int ny : {3, 4, 7, 40, 41, 400})
    for (const double f : {1.0, 0.9, 0.25, 0.01}) {
      const double wall = f / ny;
      const Grid g(5, ny, 2.0, 1.0, false, wall);
      const auto s = moldfill::mesh::row_sizes(ny, 1.0, wall);
      EXPECT_EQ(s.ratio, g.ratio()) << ny << " " << f;
      EXPECT_EQ(s.hy_min, g.hy_min()) << ny << " " << f;
      EXPECT_EQ(s.hy_max, g.hy_max()) << ny << " " << f;
      // and they are the rows': the wall row, the largest row (to round-off)
      double largest = 0;
      for (int j = 0; j < ny; ++j) largest = std::max(largest, g.hy(j));
      EXPECT_NEAR(g.hy_max(), largest, 1e-15) << ny << " " << f;
      EXPECT_NEAR(g.hy(0), wall, 1e-16) << ny << " " << f;
      EXPECT_NEAR(g.y_edge(ny), 1.0, 1e-15);
    }
}

TEST(GradedGrid, RatioOfHundredMillionRowsIsFoundWithoutPerRowWork) {
  // 1e8 graded rows (nx * ny <= 1e8 is allowed): the case checks ask for the largest row before
  // any grid exists. A bisection on a sum of 5e7 terms took seconds per call; in closed form it is
  // immediate, and no per-row memory (3 GB here) is taken.
  const int ny = 100'000'000;
  const double wall = 0.5 / ny;
  const auto s = moldfill::mesh::row_sizes(ny, 1.0, wall);
  EXPECT_GT(s.ratio, 1.0);
  EXPECT_LT(s.ratio, 1.0 + 1e-7);
  // the rows fill the height: h0 · 2 (r^m − 1)/(r − 1) = H
  const double q = std::log(s.ratio), m = ny / 2.0;
  EXPECT_NEAR(wall * 2 * std::expm1(m * q) / std::expm1(q), 1.0, 1e-6);
  // the centre row is h0 r^(m−1) to what the ratio's last bit leaves: with 5e7 rows one ulp of r
  // moves Σ by about 2 h0 m²/2 · 2.2e-16 = 3e-9, the centre row (H/2 − y_{m−1}, about 2e-8) by ~15 %
  EXPECT_NEAR(s.hy_max / s.hy_min, std::exp((m - 1) * q), 0.25 * std::exp((m - 1) * q));
  EXPECT_EQ(s.hy_min, wall);
}
