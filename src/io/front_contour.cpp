#include "io/front_contour.h"

#include <array>

namespace moldfill::io {

namespace {

/// Marching squares; row J spans [row_y(J), row_y(J) + row_h(J)].
template <class RowY, class RowH>
std::vector<Segment> contour(const std::vector<double>& f, int n_cols, int n_rows, double dx, RowY row_y,
                             RowH row_h, double level) {
  std::vector<Segment> r;
  if (n_cols < 2 || n_rows < 2 || f.size() < static_cast<std::size_t>(n_cols) * n_rows) return r;
  for (int J = 0; J + 1 < n_rows; ++J)
    for (int I = 0; I + 1 < n_cols; ++I) {
      // corners counter-clockwise from (I, J): c0 (0,0), c1 (1,0), c2 (1,1), c3 (0,1)
      const double c[4] = {f[I + n_cols * J], f[I + 1 + n_cols * J], f[I + 1 + n_cols * (J + 1)],
                           f[I + n_cols * (J + 1)]};
      const int code = (c[0] >= level) | (c[1] >= level) << 1 | (c[2] >= level) << 2 | (c[3] >= level) << 3;
      if (code == 0 || code == 15) continue;
      const double x0 = I * dx, y0 = row_y(J), dy = row_h(J);
      // the crossing on edge k (edge k joins corner k and corner k+1)
      auto crossing = [&](int k) -> std::array<double, 2> {
        static constexpr double cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
        const int a = k, b = (k + 1) % 4;
        const double s = (level - c[a]) / (c[b] - c[a]);
        return {x0 + dx * (cx[a] + s * (cx[b] - cx[a])), y0 + dy * (cy[a] + s * (cy[b] - cy[a]))};
      };
      auto add = [&](int ea, int eb) {
        const auto p = crossing(ea), q = crossing(eb);
        r.push_back({p[0], p[1], q[0], q[1]});
      };
      std::vector<int> edges;
      for (int k = 0; k < 4; ++k)
        if ((c[k] >= level) != (c[(k + 1) % 4] >= level)) edges.push_back(k);
      if (edges.size() == 2) {
        add(edges[0], edges[1]);
      } else {
        // saddle: the cell mean decides which diagonal pair is connected
        const bool centre_high = 0.25 * (c[0] + c[1] + c[2] + c[3]) >= level;
        const bool even_high = code == 5;  // corners 0 and 2 high
        if (centre_high == even_high) {
          add(0, 1), add(2, 3);  // around corners 1 and 3
        } else {
          add(3, 0), add(1, 2);  // around corners 0 and 2
        }
      }
    }
  return r;
}

}  // namespace

std::vector<Segment> level_contour(const std::vector<double>& f, int n_cols, int n_rows, double dx, double dy,
                                   double level) {
  return contour(
      f, n_cols, n_rows, dx, [dy](int J) { return J * dy; }, [dy](int) { return dy; }, level);
}

std::vector<Segment> level_contour(const std::vector<double>& f, int n_cols, double dx,
                                   const std::vector<double>& ys, double level) {
  return contour(
      f, n_cols, static_cast<int>(ys.size()), dx, [&ys](int J) { return ys[J]; },
      [&ys](int J) { return ys[J + 1] - ys[J]; }, level);
}

}  // namespace moldfill::io
