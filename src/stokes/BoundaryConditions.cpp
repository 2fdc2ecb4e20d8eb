#include "stokes/BoundaryConditions.h"

#include <stdexcept>

namespace moldfill::stokes {

namespace {

const BcSegment* segment_at(const SideBc& side, double s) {
  const auto& segs = side.segments;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const bool last = k + 1 == segs.size();
    if (s >= segs[k].from - 1e-12 && (s < segs[k].to - 1e-12 || last)) return &segs[k];
  }
  return nullptr;
}

}  // namespace

VelocityConstraints make_constraints(const mesh::Grid& grid, const Boundaries& bc, DryWalls dry_walls,
                                     std::span<const char> wetted) {
  const int n_nodes = grid.n_q2_nodes();
  VelocityConstraints c;
  c.fixed.assign(2 * n_nodes, 0);
  c.value.assign(2 * n_nodes, 0.0);
  std::vector<char> normal_free(n_nodes, 0);  // boundary nodes whose normal velocity is free

  // horizontal: normal component is v (1); vertical: u (0)
  auto apply = [&](const SideBc& side, int node, double s, int normal, bool weak) {
    const BcSegment* seg = segment_at(side, s);
    if (!seg) throw std::invalid_argument("boundary: no segment covers a boundary node");
    auto fix = [&](int comp, double v) {
      if (weak && c.fixed[2 * node + comp]) return;
      c.fixed[2 * node + comp] = 1;
      c.value[2 * node + comp] = v;
    };
    switch (seg->type) {
      case BcType::no_slip:
        fix(0, 0), fix(1, 0);
        break;
      case BcType::velocity:
        fix(0, seg->value[0]), fix(1, seg->value[1]);
        break;
      case BcType::traction_free:
        if (!c.fixed[2 * node + normal]) normal_free[node] = 1;
        break;
      case BcType::wetting:
        if (!wetted.empty() && wetted[node]) {
          fix(0, 0), fix(1, 0);
        } else if (dry_walls == DryWalls::free_slip) {
          fix(normal, 0);
        } else if (!c.fixed[2 * node + normal]) {
          normal_free[node] = 1;
        }
        break;
    }
    if (c.fixed[2 * node + normal]) normal_free[node] = 0;
  };

  const int I_max = 2 * grid.nx(), J_max = 2 * grid.ny();
  if (!grid.periodic_x()) {
    for (int J = 0; J <= J_max; ++J) {
      const double y = grid.q2_node_position(0, J)[1];
      apply(bc.left, grid.q2_node(0, J), y, 0, true);
      apply(bc.right, grid.q2_node(I_max, J), y, 0, true);
    }
  }
  // bottom/top applied last and strongly: they win at corners
  for (int I = 0; I <= I_max; ++I) {
    const double x = grid.q2_node_position(I, 0)[0];
    if (grid.periodic_x() && I == I_max) continue;
    apply(bc.bottom, grid.q2_node(I, 0), x, 1, false);
    apply(bc.top, grid.q2_node(I, J_max), x, 1, false);
  }
  bool any_free_normal = false;
  for (int n = 0; n < n_nodes; ++n) any_free_normal |= normal_free[n] != 0;
  c.pressure_nullspace = !any_free_normal;
  return c;
}

}  // namespace moldfill::stokes
