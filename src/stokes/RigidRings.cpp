#include "stokes/RigidRings.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "fe/Elements.h"

namespace moldfill::stokes {

void drop_redundant_points(const mesh::Grid& grid, const VelocityConstraints& bc, RigidRings& rr) {
  rr.points_outside = rr.dropped_points = 0;
  std::unordered_map<int, std::vector<int>> by_element;
  for (int k = 0; k < static_cast<int>(rr.points.size()); ++k) {
    auto& pt = rr.points[k];
    pt.active = grid.contains(pt.x, pt.y);
    if (!pt.active) {
      ++rr.points_outside;
      continue;
    }
    const auto loc = grid.locate(pt.x, pt.y);
    by_element[grid.element(loc.i, loc.j)].push_back(k);
  }
  for (auto& entry : by_element) {  // (no structured binding: clang 14 cannot capture one in a lambda)
    const int e = entry.first;
    const std::vector<int>& pts = entry.second;
    const auto nodes = grid.element_q2_nodes(e);
    // crowding key per point: distance to the nearest point of another ring in this element,
    // else to the nearer wall
    auto key = [&](int k) {
      const auto& p = rr.points[k];
      double d = std::min(p.y, grid.height() - p.y);
      for (int j : pts)
        if (rr.points[j].active && rr.points[j].particle != p.particle)
          d = std::min(d, std::hypot(rr.points[j].x - p.x, rr.points[j].y - p.y));
      return d;
    };
    for (;;) {
      std::vector<int> act;
      for (int k : pts)
        if (rr.points[k].active) act.push_back(k);
      if (act.empty()) break;
      bool deficient = false;
      for (int c = 0; c < 2 && !deficient; ++c) {
        Eigen::MatrixXd P(static_cast<Eigen::Index>(act.size()), 9);
        double row_max = 0;
        for (std::size_t r = 0; r < act.size(); ++r) {
          const auto loc = grid.locate(rr.points[act[r]].x, rr.points[act[r]].y);
          const auto N = fe::Q2::values(loc.xi, loc.eta);
          double full = 0;
          for (int a = 0; a < 9; ++a) {
            P(static_cast<Eigen::Index>(r), a) = bc.fixed[2 * nodes[a] + c] ? 0.0 : N[a];
            full += N[a] * N[a];
          }
          row_max = std::max(row_max, std::sqrt(full));
        }
        if (act.size() > 9) {
          deficient = true;
          break;
        }
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(P);
        const auto& s = svd.singularValues();
        deficient = s(s.size() - 1) < rank_tolerance * row_max;
      }
      if (!deficient) break;
      double kmin = std::numeric_limits<double>::infinity();
      for (int k : act) kmin = std::min(kmin, key(k));
      std::vector<int> drop;
      for (int k : act)
        if (key(k) <= kmin * (1 + 1e-9) + 1e-14) drop.push_back(k);
      for (int k : drop) {
        rr.points[k].active = false;
        ++rr.dropped_points;
      }
    }
  }
}

}  // namespace moldfill::stokes
