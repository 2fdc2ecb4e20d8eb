#include "particles/retraction.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

namespace moldfill::particles {

namespace {

/// α measured for M points (at the row's R / h_x).
struct Node {
  int m;
  double alpha;
};
/// The measurements at one R / h_x, by decreasing M (increasing spacing s = 2π (R / h_x) / M of
/// the points, in elements along the ring).
struct Row {
  double ratio;
  std::span<const Node> nodes;
  double s(std::size_t i) const { return 2 * std::numbers::pi * ratio / nodes[i].m; }
};

// The α that gives the mean torque of the turned disk over centres in one element (the node and
// random offsets) the body-fitted value, docs/decisions.md "Ring radius" (bench/ring_radius).
constexpr Node kRow1[] = {{16, 0.1319}, {12, 0.0831}, {10, 0.0770}, {8, 0.0706},
                          {6, 0.0553},  {5, 0.0458},  {4, 0.0016}};
constexpr Node kRow15[] = {{24, 0.0911}, {16, 0.0727}, {12, 0.0692}, {9, 0.0589},
                           {8, 0.0496},  {6, 0.0317},  {4, -0.0496}};
constexpr Node kRow2[] = {{32, 0.0824}, {24, 0.0705}, {16, 0.0657}, {12, 0.0513}, {8, 0.0248}, {6, -0.0242}};
constexpr Node kRow3[] = {{48, 0.0745}, {36, 0.0687}, {24, 0.0652}, {16, 0.0489}, {12, 0.0239}, {8, -0.0454}};
constexpr Node kRow4[] = {{64, 0.0725}, {32, 0.0651}, {16, 0.0271}, {8, -0.1348}};
constexpr Row kRows[] = {{1, kRow1}, {1.5, kRow15}, {2, kRow2}, {3, kRow3}, {4, kRow4}};

/// Linear in s between the row's nodes, its end values beyond them.
double along(const Row& row, double s) {
  const std::size_t last = row.nodes.size() - 1;
  if (s <= row.s(0)) return row.nodes[0].alpha;
  if (s >= row.s(last)) return row.nodes[last].alpha;
  std::size_t i = 1;
  while (row.s(i) < s) ++i;
  const double w = (s - row.s(i - 1)) / (row.s(i) - row.s(i - 1));
  return (1 - w) * row.nodes[i - 1].alpha + w * row.nodes[i].alpha;
}

}  // namespace

double default_collocation_retraction(double radius_over_hx, int m) {
  const double ratio = radius_over_hx, s = 2 * std::numbers::pi * ratio / m;
  const std::span<const Row> rows(kRows);
  double alpha;
  if (ratio <= rows.front().ratio) {
    alpha = along(rows.front(), s);
  } else if (ratio >= rows.back().ratio) {
    alpha = along(rows.back(), s);
  } else {
    std::size_t i = 1;
    while (rows[i].ratio < ratio) ++i;
    const double w = (ratio - rows[i - 1].ratio) / (rows[i].ratio - rows[i - 1].ratio);
    alpha = (1 - w) * along(rows[i - 1], s) + w * along(rows[i], s);
  }
  // below R = h_x (unresolved rings) the row of R = h_x, measured to help down to R = h_x / 2;
  // further down proportional to R (the inset a fixed part of R, not of an element); at most R / 2
  if (ratio < 0.5) alpha *= ratio / 0.5;
  return std::clamp(alpha, -0.5 * ratio, 0.5 * ratio);
}

}  // namespace moldfill::particles
