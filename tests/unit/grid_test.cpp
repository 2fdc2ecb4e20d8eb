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
