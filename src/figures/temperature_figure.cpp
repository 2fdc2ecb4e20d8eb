// figures/temperature.png of a thermal run (docs/method.md §7): θ over the melt at the last output
// time, the air grey, the frozen layer's edge θ = θ_nf (with no_flow) as a cyan line, the particles as
// circles; the whole mold and a zoom on the front when it is long.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "figures/plot.h"
#include "figures/run_figures.h"
#include "io/front_contour.h"

namespace moldfill::figures {

using namespace plot;

namespace {

/// θ colour map (inferno-like stops, dark = cold, light = hot), s in [0, 1].
std::array<double, 3> heat_colour(double s) {
  static constexpr double stops[5][3] = {
      {0.00, 0.00, 0.02}, {0.34, 0.06, 0.43}, {0.73, 0.21, 0.33}, {0.98, 0.55, 0.04}, {0.99, 1.00, 0.64}};
  s = std::clamp(s, 0.0, 1.0) * 4;
  const int k = std::min(3, static_cast<int>(s));
  const double a = s - k;
  return {(1 - a) * stops[k][0] + a * stops[k + 1][0], (1 - a) * stops[k][1] + a * stops[k + 1][1],
          (1 - a) * stops[k][2] + a * stops[k + 1][2]};
}

double bilinear(const FieldSnapshot& s, const std::vector<double>& f, double x, double y) {
  const double dx = s.length / std::max(1, s.n_cols - 1);
  const double fi = std::clamp(x / dx, 0.0, s.n_cols - 1.0);
  const int I = std::min(static_cast<int>(fi), s.n_cols - 2);
  const auto [J, b] = s.row_at(y);
  const double a = fi - I;
  const int n = I + s.n_cols * J;
  return (1 - a) * (1 - b) * f[n] + a * (1 - b) * f[n + 1] + (1 - a) * b * f[n + s.n_cols] +
         a * b * f[n + 1 + s.n_cols];
}

}  // namespace

void draw_temperature(const std::string& png, const RunInfo& info, const FieldSnapshot& s) {
  if (s.n_cols < 2 || s.n_rows < 2 || s.temperature.size() != static_cast<std::size_t>(s.n_points()))
    throw std::invalid_argument("temperature figure: no temperature in the last state");
  double t_max = 1, x_fluid = 0;
  for (int J = 0; J < s.n_rows; ++J)
    for (int I = 0; I < s.n_cols; ++I) {
      const int n = I + s.n_cols * J;
      if (s.phi[n] < 0.5) continue;
      t_max = std::max(t_max, s.temperature[n]);
      x_fluid = std::max(x_fluid, I * s.length / (s.n_cols - 1));
    }
  // the frozen layer's edge: θ = θ_nf in the melt (the air counted as warm, so that only the melt's
  // isotherm is drawn)
  std::vector<io::Segment> frozen_edge;
  if (info.no_flow_temperature) {
    const double tn = *info.no_flow_temperature;
    std::vector<double> f(s.temperature.size());
    for (std::size_t n = 0; n < f.size(); ++n) f[n] = s.phi[n] >= 0.5 ? s.temperature[n] : tn + 1;
    std::vector<double> ys(s.n_rows);
    for (int J = 0; J < s.n_rows; ++J) ys[J] = s.row_y(J);
    frozen_edge = io::level_contour(f, s.n_cols, s.length / (s.n_cols - 1), ys, tn);
  }
  struct View {
    double x0, x1;
    std::string label;
  };
  std::vector<View> views{{0, s.length, info.filling ? "(a) whole mold" : "(a) whole domain"}};
  if (info.filling && s.length > 3.2 * s.height) {
    const double right = std::min(s.length, x_fluid + 0.25 * s.height),
                 left = std::max(0.0, right - 2.5 * s.height);
    views.push_back({left, left + 2.5 * s.height, "(b) near the front"});
  }
  std::vector<Axes> axes;
  double y = 240;
  for (const auto& v : views) {
    const double pw_max = kWidth - kLeft - kRight;
    double scale = pw_max / (v.x1 - v.x0);
    if (s.height * scale > 1000) scale = 1000 / s.height;
    Axes a;
    a.px = kLeft, a.py = std::round(y), a.pw = std::round((v.x1 - v.x0) * scale),
    a.ph = std::round(s.height * scale);
    a.x0 = v.x0, a.x1 = v.x1, a.y0 = 0, a.y1 = s.height;
    axes.push_back(a);
    y += a.ph + 100 + kTick + 30;
  }
  const double bar_y = axes.back().py + axes.back().ph + 2.2 * kTick + 80;
  Canvas cv(kWidth, static_cast<int>(std::ceil(bar_y + 230)));
  cairo_t* cr = cv.cr();
  title(cr, fmt::format("{}: temperature \xCE\xB8 at t = {}", info.name, num(s.t)));
  font(cr, kTick);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, kLeft, 120,
       "\xCE\xB8 = (T \xE2\x88\x92 T_wall) / (T_melt \xE2\x88\x92 T_wall) in the melt (\xCF\x86 \xE2\x89\xA5 "
       "0.5); air "
       "grey; particles as circles" +
           (info.no_flow_temperature
                ? fmt::format("; cyan: the frozen layer's edge \xCE\xB8 = {}", num(*info.no_flow_temperature))
                : std::string()),
       0, 0.5);
  for (std::size_t k = 0; k < views.size(); ++k) {
    const Axes& a = axes[k];
    const int w = static_cast<int>(a.pw), h = static_cast<int>(a.ph);
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_surface_flush(img);
    unsigned char* data = cairo_image_surface_get_data(img);
    const int stride = cairo_image_surface_get_stride(img);
    for (int py = 0; py < h; ++py) {
      const double yd = a.y1 - (py + 0.5) / h * (a.y1 - a.y0);
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(py) * stride);
      for (int px = 0; px < w; ++px) {
        const double xd = a.x0 + (px + 0.5) / w * (a.x1 - a.x0);
        std::array<double, 3> c{0.85, 0.85, 0.85};
        if (bilinear(s, s.phi, xd, yd) >= 0.5) c = heat_colour(bilinear(s, s.temperature, xd, yd) / t_max);
        row[px] = static_cast<std::uint32_t>(std::lround(255 * c[0])) << 16 |
                  static_cast<std::uint32_t>(std::lround(255 * c[1])) << 8 |
                  static_cast<std::uint32_t>(std::lround(255 * c[2]));
      }
    }
    cairo_surface_mark_dirty(img);
    cairo_set_source_surface(cr, img, a.px, a.py);
    cairo_paint(cr);
    cairo_surface_destroy(img);
    clip_to(cr, a);
    cairo_set_source_rgb(cr, 0.0, 0.9, 1.0);
    cairo_set_line_width(cr, k == 0 ? 2 : 3);
    for (const auto& sg : frozen_edge) {
      if (std::max(sg.x0, sg.x1) < a.x0 || std::min(sg.x0, sg.x1) > a.x1) continue;
      cairo_move_to(cr, a.X(sg.x0), a.Y(sg.y0));
      cairo_line_to(cr, a.X(sg.x1), a.Y(sg.y1));
    }
    cairo_stroke(cr);
    for (const auto& d : s.particles) {
      if (d.x + d.r < a.x0 || d.x - d.r > a.x1) continue;
      cairo_arc(cr, a.X(d.x), a.Y(d.y), std::max(2.0, d.r * a.scale_x()), 0, 2 * M_PI);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_set_line_width(cr, k == 0 ? 1.5 : 3);
      cairo_stroke(cr);
    }
    cairo_restore(cr);
    draw_axes(cr, a, "x", "y", true, 10, std::max(2, static_cast<int>(a.ph / 150)));
    cairo_set_source_rgb(cr, 0, 0, 0);
    font(cr, kLabel, true);
    text(cr, a.px, a.py - 18, views[k].label, 0, 1);
  }
  // the colour bar
  const double bx = kLeft, bw = 0.5 * (kWidth - kLeft - kRight), bh = 40;
  for (int i = 0; i < static_cast<int>(bw); ++i) {
    rgb(cr, heat_colour((i + 0.5) / bw));
    cairo_rectangle(cr, bx + i, bar_y, 1.05, bh);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2);
  cairo_rectangle(cr, bx, bar_y, bw, bh);
  cairo_stroke(cr);
  font(cr, kTick);
  for (const double t : nice_ticks(0, t_max, 6)) {
    const double X = bx + t / t_max * bw;
    cairo_move_to(cr, X, bar_y + bh);
    cairo_line_to(cr, X, bar_y + bh + 10);
    cairo_stroke(cr);
    text(cr, X, bar_y + bh + 18, num(t), 0.5, 0);
  }
  font(cr, kLabel);
  text(cr, bx, bar_y + bh + 18 + kTick + 30, "temperature \xCE\xB8", 0, 0);
  cv.save(png);
}

}  // namespace moldfill::figures
