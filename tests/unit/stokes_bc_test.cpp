#include <gtest/gtest.h>

#include "stokes/BoundaryConditions.h"

using namespace moldfill;
using stokes::BcType;

namespace {
stokes::Boundaries filling_like(double d) {
  stokes::Boundaries b;
  b.left.segments = {{-1e300, 1e300, BcType::velocity, {1, 0}}};
  b.right.segments = {{-1e300, 1e300, BcType::traction_free, {0, 0}}};
  b.bottom.segments = {{-1e300, d, BcType::velocity, {1, 0}}, {d, 1e300, BcType::wetting, {0, 0}}};
  b.top = b.bottom;
  return b;
}
}  // namespace

TEST(StokesBc, SegmentOwnershipAndWetting) {
  const mesh::Grid g(8, 2, 4.0, 1.0);  // hx = 0.5: Q2 nodes every 0.25 along x
  std::vector<char> wetted(g.n_q2_nodes(), 0);
  const int I_d = 4;                  // x = 1 = d
  wetted[g.q2_node(I_d + 1, 0)] = 1;  // x = 1.25 wetted on the bottom
  const auto c = stokes::make_constraints(g, filling_like(1.0), stokes::DryWalls::traction_free, wetted);
  auto fixed = [&](int I, int J, int comp) { return c.fixed[2 * g.q2_node(I, J) + comp] != 0; };
  auto value = [&](int I, int J, int comp) { return c.value[2 * g.q2_node(I, J) + comp]; };
  // buffer wall node x = 0.75: u = (1, 0)
  EXPECT_TRUE(fixed(3, 0, 0));
  EXPECT_EQ(value(3, 0, 0), 1.0);
  // the node at x = d belongs to the mold wall: dry here -> free
  EXPECT_FALSE(fixed(I_d, 0, 0));
  EXPECT_FALSE(fixed(I_d, 0, 1));
  // wetted mold node: no-slip
  EXPECT_TRUE(fixed(I_d + 1, 0, 0));
  EXPECT_EQ(value(I_d + 1, 0, 0), 0.0);
  // top at the same x is dry
  EXPECT_FALSE(fixed(I_d + 1, 4, 0));
  // outlet traction-free: interior outlet node free
  EXPECT_FALSE(fixed(16, 2, 0));
  // inlet corner: left and bottom agree on (1, 0)
  EXPECT_TRUE(fixed(0, 0, 0));
  EXPECT_EQ(value(0, 0, 0), 1.0);
  EXPECT_FALSE(c.pressure_nullspace);
}

TEST(StokesBc, FreeSlipDryWallsAndNullspace) {
  const mesh::Grid g(8, 2, 4.0, 1.0);
  const auto c = stokes::make_constraints(g, filling_like(1.0), stokes::DryWalls::free_slip, {});
  EXPECT_FALSE(c.fixed[2 * g.q2_node(10, 0)]);     // tangential free
  EXPECT_TRUE(c.fixed[2 * g.q2_node(10, 0) + 1]);  // normal fixed
  stokes::Boundaries closed;
  for (auto* s : {&closed.left, &closed.right, &closed.bottom})
    s->segments = {{-1e300, 1e300, BcType::no_slip, {0, 0}}};
  closed.top.segments = {{-1e300, 1e300, BcType::velocity, {1, 0}}};
  const auto cc = stokes::make_constraints(g, closed, stokes::DryWalls::traction_free, {});
  EXPECT_TRUE(cc.pressure_nullspace);
  // top wins at the corners (lid-driven cavity convention)
  EXPECT_EQ(cc.value[2 * g.q2_node(0, 4)], 1.0);
  const mesh::Grid gp(4, 2, 1.0, 1.0, true);
  const auto cp = stokes::make_constraints(gp, closed, stokes::DryWalls::traction_free, {});
  EXPECT_TRUE(cp.pressure_nullspace);
  EXPECT_FALSE(cp.fixed[2 * gp.q2_node(0, 2)]);  // left ignored with periodic_x
}
