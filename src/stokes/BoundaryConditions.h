// Velocity boundary conditions on the four sides of the channel, per segment (docs/method.md §1, §5):
//   no_slip        u = 0
//   velocity       u = value
//   traction_free  σ·n = 0 (natural: nothing to impose)
//   wetting        no-slip where the wall node is wetted, else traction-free (the paper) or free
//                  slip u·n = 0 (dry_walls: free_slip)
// Conditions become per-dof Dirichlet constraints on the Q2 nodes of the boundary.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "mesh/Grid.h"
#include "thermal/ThermalSpec.h"

namespace moldfill::stokes {

enum class BcType { no_slip, velocity, traction_free, wetting };

/// One segment of a side: [from, to] along the side's coordinate (x for bottom/top, y for
/// left/right). A node belongs to the segment with from <= s < to (the last one also takes its
/// end point), so a node at a segment boundary belongs to the segment that starts there.
struct BcSegment {
  double from = -1e300, to = 1e300;
  BcType type = BcType::no_slip;
  std::array<double, 2> value{0, 0};  // for BcType::velocity
  /// The segment's condition for θ (cases without filling, with a thermal section).
  thermal::ThermalBc thermal{};
};

struct SideBc {
  std::vector<BcSegment> segments;  // ordered, covering the side
};

struct Boundaries {
  SideBc bottom, right, top, left;
  bool given = false;  // false: implied by the filling section (or defaults)
};

enum class DryWalls { traction_free, free_slip };

/// Dirichlet constraints per velocity dof (2 per Q2 node: u at 2n, v at 2n+1).
struct VelocityConstraints {
  std::vector<char> fixed;
  std::vector<double> value;
  /// No boundary dof with a free normal component: the pressure is defined up to a constant.
  bool pressure_nullspace = false;
};

/// Constraints for the grid from the side conditions. `wetted` holds one mark per Q2 node (may be
/// empty: every wetting node is then dry). Corner nodes: bottom/top conditions take precedence over
/// left/right, and any Dirichlet condition over a natural one. Left/right are ignored with periodic_x.
VelocityConstraints make_constraints(const mesh::Grid& grid, const Boundaries& bc, DryWalls dry_walls,
                                     std::span<const char> wetted);

}  // namespace moldfill::stokes
