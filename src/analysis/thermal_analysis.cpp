// The frozen layer's findings of `moldfill analyze` for thermal runs (definitions in analysis.h):
// the skin's thickness along the mold over time (frozen.csv), the particles against it at the last
// state, and the wall arrivals and wall order restated against the skin's edge.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "analysis/analysis.h"

namespace moldfill::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The skin's edge from one wall along the lattice column nearest x of the last state: the first
/// θ = θ_nf crossing of the melt (linear between lattice rows), 0 at a dry wall (φ < 0.5).
double lattice_skin(const FieldSnapshot& s, double x, double theta_nf, bool bottom) {
  const int I = std::clamp(static_cast<int>(std::lround(x / (s.length / (s.n_cols - 1)))), 0, s.n_cols - 1);
  auto at = [&](const std::vector<double>& f, int J) {
    return f[static_cast<std::size_t>(I + s.n_cols * J)];
  };
  const int J0 = bottom ? 0 : s.n_rows - 1, step = bottom ? 1 : -1;
  if (at(s.phi, J0) < 0.5 || at(s.temperature, J0) >= theta_nf) return 0;
  for (int J = J0; J + step >= 0 && J + step < s.n_rows; J += step) {
    const double a = at(s.temperature, J), b = at(s.temperature, J + step);
    if (b >= theta_nf) {
      const double y = s.row_y(J) + (s.row_y(J + step) - s.row_y(J)) * (theta_nf - a) / (b - a);
      return bottom ? y : s.height - y;
    }
  }
  return s.height;
}

}  // namespace

double skin_thickness(const RunData& d, double t, double x, bool bottom) {
  const double x_start = d.info.filling ? d.info.buffer_length : 0.0;
  if (x <= x_start) return 0;
  std::vector<std::array<double, 2>> pts{{x_start, 0}};
  for (const auto& r : d.frozen) {
    if (!rundata::same_time(r.t, t)) continue;
    const double v = bottom ? r.frozen_bottom : r.frozen_top;
    if (std::isfinite(v) && r.x > pts.back()[0]) pts.push_back({r.x, v});
  }
  double front = d.info.length;
  for (const auto& f : d.front)
    if (rundata::same_time(f.t, t)) front = f.front_x_wall;
  if (d.info.filling && front > pts.back()[0]) pts.push_back({front, 0});
  if (x >= pts.back()[0]) return d.info.filling ? 0.0 : pts.back()[1];
  for (std::size_t k = 1; k < pts.size(); ++k)
    if (x <= pts[k][0]) {
      const double a = (x - pts[k - 1][0]) / (pts[k][0] - pts[k - 1][0]);
      return (1 - a) * pts[k - 1][1] + a * pts[k][1];
    }
  return 0;
}

std::optional<ThermalFindings> thermal_findings(const RunData& d, double analysis_time) {
  if (d.frozen.empty() || !d.info.no_flow_temperature) return std::nullopt;
  ThermalFindings f;
  f.no_flow_temperature = *d.info.no_flow_temperature;
  std::map<double, SkinSeries> by_x;
  for (const auto& r : d.frozen) {
    auto& s = by_x[r.x];
    s.x = r.x;
    s.t.push_back(r.t), s.bottom.push_back(r.frozen_bottom), s.top.push_back(r.frozen_top);
    for (const double v : {r.frozen_bottom, r.frozen_top})
      if (std::isfinite(v) && v > f.max_thickness)
        f.max_thickness = v, f.max_thickness_t = r.t, f.max_thickness_x = r.x;
  }
  for (auto& [x, s] : by_x) f.stations.push_back(std::move(s));

  // the particles against the skin at the last state
  const double H = d.info.height;
  if (d.last && d.last->temperature.size() == static_cast<std::size_t>(d.last->n_points()) &&
      d.last->n_cols >= 2) {
    const auto& s = *d.last;
    f.contact_t = s.t;
    f.n_particles = static_cast<int>(s.particles.size());
    for (const auto& disc : s.particles) {
      const bool bottom = disc.y < 0.5 * H;
      const double skin = lattice_skin(s, disc.x, f.no_flow_temperature, bottom);
      const double gap = (bottom ? disc.y - skin : H - skin - disc.y) - disc.r;
      if (gap >= disc.r) continue;
      SkinContact c;
      c.id = disc.id, c.set = disc.set;
      c.x = disc.x, c.y = disc.y, c.wall = bottom ? "bottom" : "top", c.skin = skin, c.gap = gap;
      f.in_contact.push_back(c);
    }
  }

  // the wall findings against the skin: the particles' y measured from the skin's edge
  if (!d.particles.empty()) {
    RunData skin = d;
    for (auto& p : skin.particles) {
      if (p.y < 0.5 * H)
        p.y -= skin_thickness(d, p.t, p.x, true);
      else
        p.y += skin_thickness(d, p.t, p.x, false);
    }
    f.wall_order_skin = wall_order(skin, analysis_time);
    const auto to_wall = wall_arrivals(d), to_skin = wall_arrivals(skin);
    f.arrivals_skin = summarize_arrivals(skin, to_skin, analysis_time);
    std::map<int, double> t_wall;
    for (const auto& a : to_wall)
      if (a.t <= analysis_time + 1e-9 && !a.started_near_wall) t_wall[a.id] = a.t, ++f.n_arrivals_wall;
    std::vector<double> shift;
    for (const auto& a : to_skin) {
      if (a.t > analysis_time + 1e-9 || a.started_near_wall) continue;
      ++f.n_arrivals_skin;
      if (const auto it = t_wall.find(a.id); it != t_wall.end()) shift.push_back(it->second - a.t);
    }
    f.median_arrival_shift = shift.empty() ? kNaN : quantile(shift, 0.5);
  }
  return f;
}

}  // namespace moldfill::analysis
