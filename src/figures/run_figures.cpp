#include "figures/run_figures.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "figures/plot.h"

namespace moldfill::figures {

namespace fs = std::filesystem;

using rundata::same_time;

// =============================================================================================
// The data of the pictures
// =============================================================================================

std::vector<ParticlePanel> particle_panels(const RunData& d, int max_panels) {
  // the output times: front.csv has a row at every one; particles.csv or the contours otherwise
  std::vector<double> times;
  auto push_time = [&](double t) {
    if (times.empty() || !same_time(times.back(), t)) times.push_back(t);
  };
  if (!d.front.empty())
    for (const auto& r : d.front) push_time(r.t);
  else if (!d.particles.empty())
    for (const auto& r : d.particles) push_time(r.t);
  else
    for (const auto& c : d.contours) push_time(c.t);
  if (d.info.injection_interval && *d.info.injection_interval > 0) {
    const double tau = *d.info.injection_interval;
    std::erase_if(times, [&](double t) { return std::abs(t / tau - std::round(t / tau)) > 1e-6; });
  }
  if (max_panels >= 1 && static_cast<int>(times.size()) > max_panels) {
    std::vector<double> kept;
    const int n = static_cast<int>(times.size());
    for (int k = 0; k < max_panels; ++k)
      kept.push_back(
          times[max_panels == 1 ? n - 1 : static_cast<int>(std::lround(k * (n - 1.0) / (max_panels - 1)))]);
    times = kept;
  }
  std::map<int, double> radius;
  if (d.last)
    for (const auto& p : d.last->particles) radius[p.id] = p.r;
  std::vector<ParticlePanel> panels;
  for (const double t : times) {
    ParticlePanel pan;
    pan.t = t;
    for (const auto& r : d.particles)
      if (same_time(r.t, t)) {
        const auto it = radius.find(r.id);
        pan.discs.push_back(
            {r.id, r.set, r.x, r.y, it != radius.end() ? it->second : d.info.particle_radius});
      }
    for (const auto& c : d.contours)
      if (same_time(c.t, t)) pan.front = c.segments;
    panels.push_back(std::move(pan));
  }
  return panels;
}

TrajectorySet first_set_trajectories(const RunData& d, std::array<double, 3> colour) {
  TrajectorySet ts;
  ts.label = d.info.label;
  ts.colour = colour;
  ts.radius = d.info.particle_radius;
  std::map<int, std::vector<std::array<double, 2>>> by_id;
  for (const auto& r : d.particles)
    if (r.set == 1) by_id[r.id].push_back({r.x, r.y});
  for (auto& [id, pts] : by_id) {
    std::vector<std::array<double, 2>> path;
    for (const auto& q : pts) {
      if (!path.empty() && std::abs(q[0] - path.back()[0]) > 0.5 * d.info.length) {
        ts.paths.push_back(std::move(path));  // a periodic wrap: start a new piece
        path.clear();
      }
      path.push_back(q);
    }
    if (!path.empty()) ts.paths.push_back(std::move(path));
  }
  return ts;
}

std::array<double, 3> set_colour(int set) {
  // 1 red, 2 green, 3 blue (the paper's colours), then a fixed palette, cycled
  static constexpr std::array<double, 3> palette[] = {
      {0.86, 0.08, 0.08}, {0.10, 0.62, 0.10}, {0.10, 0.25, 0.90}, {1.00, 0.55, 0.00}, {0.55, 0.20, 0.75},
      {0.00, 0.70, 0.75}, {0.90, 0.20, 0.65}, {0.55, 0.35, 0.15}, {0.70, 0.70, 0.00}, {0.45, 0.45, 0.45}};
  constexpr int n = sizeof palette / sizeof palette[0];
  const int k = set >= 1 ? (set - 1) % n : n - 1;
  return palette[k];
}

// =============================================================================================
// Drawing
// =============================================================================================

namespace {

using namespace plot;

/// Plot width and the scale of an equal-aspect strip showing xrange × height.
struct Strip {
  double pw, ph;
};
Strip strip(double xrange, double height, double max_ph) {
  const double pw_max = kWidth - kLeft - kRight;
  double s = pw_max / xrange;
  if (height * s > max_ph) s = max_ph / height;
  return {xrange * s, height * s};
}

// --- particles_by_set ------------------------------------------------------------------------

constexpr double kPbsTop = 150, kPbsGap = 80, kPbsBottom = 160;  // the legend goes below the panels

std::vector<Axes> pbs_layout(const RunInfo& info, int n_panels) {
  const Strip st = strip(info.length, info.height, std::max(150.0, 2400.0 / std::max(1, n_panels)));
  std::vector<Axes> r;
  for (int k = 0; k < n_panels; ++k) {
    Axes a;
    a.px = kLeft;
    a.py = kPbsTop + k * (st.ph + kPbsGap);
    a.pw = st.pw;
    a.ph = st.ph;
    a.x0 = 0, a.x1 = info.length, a.y0 = 0, a.y1 = info.height;
    r.push_back(a);
  }
  return r;
}

}  // namespace

std::array<double, 2> particles_by_set_pixel(const RunInfo& info, int n_panels, int k, double x, double y) {
  const auto a = pbs_layout(info, n_panels).at(k);
  return {a.X(x), a.Y(y)};
}

void draw_particles_by_set(const std::string& png, const RunInfo& info,
                           const std::vector<ParticlePanel>& panels) {
  const int n = std::max<int>(1, panels.size());
  const auto axes = pbs_layout(info, n);
  int max_set = 0;
  for (const auto& p : panels)
    for (const auto& d : p.discs) max_set = std::max(max_set, d.set);
  std::vector<LegendItem> legend;
  for (int s = 1; s <= max_set; ++s) {
    std::string label = fmt::format("set {}", s);
    if (info.injection_interval) label += fmt::format(" (t = {})", num((s - 1) * *info.injection_interval));
    legend.push_back({label, set_colour(s), 0});
  }
  legend.push_back({"flow front", {0, 0, 0}, 1});
  if (info.filling) legend.push_back({"buffer zone", {0.93, 0.93, 0.93}, 4});
  const double legend_y = axes.back().py + axes.back().ph + kPbsBottom;
  double legend_end;
  {
    cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
    cairo_t* m = cairo_create(scratch);
    legend_end = legend_row(m, kLeft, legend_y, legend, kWidth - kRight, false);
    cairo_destroy(m);
    cairo_surface_destroy(scratch);
  }
  Canvas cv(kWidth, static_cast<int>(std::ceil(legend_end + 50)));
  cairo_t* cr = cv.cr();
  title(cr, info.name + ": particles coloured by set, flow front \xCF\x86 = 0.5");
  legend_row(cr, kLeft, legend_y, legend, kWidth - kRight);

  for (int k = 0; k < static_cast<int>(panels.size()); ++k) {
    const Axes& a = axes[k];
    const auto& p = panels[k];
    draw_buffer_zone(cr, a, info);
    draw_segments(cr, a, p.front, 3);
    clip_to(cr, a);
    // older sets first, so that a newer set is on top where discs touch
    std::vector<const Disc*> order;
    for (const auto& d : p.discs) order.push_back(&d);
    std::stable_sort(order.begin(), order.end(),
                     [](const Disc* l, const Disc* r) { return l->set < r->set; });
    for (const Disc* d : order) disc(cr, a, d->x, d->y, d->r, set_colour(d->set), 1.2);
    cairo_restore(cr);
    const bool last = k + 1 == static_cast<int>(panels.size());
    draw_axes(cr, a, "x", "y", last, 10, 2);
    cairo_set_source_rgb(cr, 0, 0, 0);
    font(cr, kLabel, true);
    text(cr, a.px, a.py - 18, "t = " + num(p.t), 0, 1);
    font(cr, kTick);
    text(cr, a.px + a.pw, a.py - 18, fmt::format("{} particles", p.discs.size()), 1, 1);
  }
  cv.save(png);
}

// --- trajectories ----------------------------------------------------------------------------

void draw_trajectories(const std::string& png, const RunInfo& info, const std::vector<TrajectorySet>& runs,
                       const std::string& title_text) {
  // x range: up to the furthest point, rounded up to a whole unit of H, at most L
  double x_max = info.filling ? info.buffer_length + info.height : 0;
  for (const auto& r : runs)
    for (const auto& p : r.paths)
      for (const auto& q : p) x_max = std::max(x_max, q[0] + r.radius);
  x_max = std::min(info.length, std::ceil((x_max + 0.25 * info.height) / info.height) * info.height);
  if (!(x_max > 0)) x_max = info.length;
  const Strip st = strip(x_max, info.height, 1100);
  const double top = 160 + 56.0 * std::max<std::size_t>(1, runs.size());  // one legend line per run
  Axes a;
  a.px = kLeft, a.py = top, a.pw = st.pw, a.ph = st.ph;
  a.x0 = 0, a.x1 = x_max, a.y0 = 0, a.y1 = info.height;
  Canvas cv(kWidth, static_cast<int>(std::ceil(top + st.ph + kPbsBottom)));
  cairo_t* cr = cv.cr();
  title(cr, title_text);
  for (std::size_t k = 0; k < runs.size(); ++k)
    legend_row(cr, kLeft, 120 + 56.0 * k,
               {{fmt::format("{} ({} paths)", runs[k].label, runs[k].paths.size()), runs[k].colour, 1}},
               kWidth);
  // the marker key, right-aligned on the legend line
  {
    font(cr, kTick);
    const std::string key = "start     end";
    const double x = kWidth - kRight - text_width(cr, key) - 60;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 2.5);
    cairo_arc(cr, x, 120, 10, 0, 2 * M_PI);
    cairo_stroke(cr);
    text(cr, x + 22, 120, "start", 0, 0.5);
    cairo_arc(cr, x + 22 + text_width(cr, "start") + 40, 120, 10, 0, 2 * M_PI);
    cairo_fill(cr);
    text(cr, x + 22 + text_width(cr, "start") + 62, 120, "end", 0, 0.5);
  }
  draw_buffer_zone(cr, a, info);
  clip_to(cr, a);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const auto& r : runs) {
    rgb(cr, r.colour);
    cairo_set_line_width(cr, 3);
    for (const auto& p : r.paths) {
      for (std::size_t k = 0; k < p.size(); ++k)
        (k ? cairo_line_to : cairo_move_to)(cr, a.X(p[k][0]), a.Y(p[k][1]));
      cairo_stroke(cr);
    }
    for (const auto& p : r.paths) {
      if (p.empty()) continue;
      const double rad = std::max(4.0, r.radius * a.scale_x());
      cairo_set_line_width(cr, 2.5);
      cairo_arc(cr, a.X(p.front()[0]), a.Y(p.front()[1]), rad, 0, 2 * M_PI);
      cairo_stroke(cr);
      cairo_arc(cr, a.X(p.back()[0]), a.Y(p.back()[1]), rad, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
  draw_axes(cr, a, "x", "y", true, 10, std::max(2, static_cast<int>(a.ph / 150)));
  cv.save(png);
}

// --- shear rate ------------------------------------------------------------------------------

namespace {

std::array<double, 3> viridis(double s) {
  static constexpr double anchor[][4] = {{0.0, 0.267, 0.005, 0.329},    {0.125, 0.279, 0.175, 0.483},
                                         {0.25, 0.230, 0.322, 0.546},   {0.375, 0.173, 0.449, 0.558},
                                         {0.5, 0.128, 0.567, 0.551},    {0.625, 0.135, 0.659, 0.518},
                                         {0.75, 0.267, 0.749, 0.441},   {0.875, 0.478, 0.821, 0.318},
                                         {0.9375, 0.741, 0.873, 0.150}, {1.0, 0.993, 0.906, 0.144}};
  s = std::clamp(s, 0.0, 1.0);
  int k = 0;
  while (k + 2 < 10 && s > anchor[k + 1][0]) ++k;
  const double w = (s - anchor[k][0]) / (anchor[k + 1][0] - anchor[k][0]);
  return {anchor[k][1] + w * (anchor[k + 1][1] - anchor[k][1]),
          anchor[k][2] + w * (anchor[k + 1][2] - anchor[k][2]),
          anchor[k][3] + w * (anchor[k + 1][3] - anchor[k][3])};
}

/// Bilinear interpolation of a lattice field at (x, y), on the lattice's true rows (graded rows too):
/// the pictures are resampled in y, never drawn row by row.
struct Lattice {
  const FieldSnapshot& s;
  double dx;
  explicit Lattice(const FieldSnapshot& snap) : s(snap), dx(snap.length / std::max(1, snap.n_cols - 1)) {}
  double at(const std::vector<double>& f, double x, double y) const {
    const double fi = std::clamp(x / dx, 0.0, s.n_cols - 1.0);
    const int I = std::min(static_cast<int>(fi), s.n_cols - 2);
    const auto [J, b] = s.row_at(y);
    const double a = fi - I;
    const int n = I + s.n_cols * J;
    return (1 - a) * (1 - b) * f[n] + a * (1 - b) * f[n + 1] + (1 - a) * b * f[n + s.n_cols] +
           a * b * f[n + 1 + s.n_cols];
  }
};

void arrow(cairo_t* cr, double x, double y, double dx, double dy) {
  const double len = std::hypot(dx, dy);
  if (len < 3) return;
  const double head = std::min(16.0, 0.35 * len), ux = dx / len, uy = dy / len;
  const double bx = x + dx - head * ux, by = y + dy - head * uy;
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, bx, by);
  cairo_stroke(cr);
  cairo_move_to(cr, x + dx, y + dy);
  cairo_line_to(cr, bx - 0.5 * head * uy, by + 0.5 * head * ux);
  cairo_line_to(cr, bx + 0.5 * head * uy, by - 0.5 * head * ux);
  cairo_close_path(cr);
  cairo_fill(cr);
}

double nice_below(double v) {
  if (!(v > 0)) return 1;
  const double mag = std::pow(10.0, std::floor(std::log10(v)));
  const double n = v / mag;
  return (n >= 5 ? 5 : n >= 2 ? 2 : 1) * mag;
}

}  // namespace

void draw_shear_rate(const std::string& png, const RunInfo& info, const FieldSnapshot& s, double percentile) {
  if (s.n_cols < 2 || s.n_rows < 2) throw std::invalid_argument("shear-rate figure: the lattice is empty");
  const Lattice lat(s);
  const double U = s.inlet_velocity;
  // colour scale: clipped at the percentile of γ̇ over the fluid area (graded rows crowd the nodes at
  // the walls: their lattice is resampled on uniform rows first)
  const FieldSnapshot resampled = s.ys.empty() ? FieldSnapshot{} : io::on_uniform_rows(s);
  const FieldSnapshot& e = s.ys.empty() ? s : resampled;
  std::vector<double> g, speed;
  double x_fluid = 0;
  for (int J = 0; J < e.n_rows; ++J)
    for (int I = 0; I < e.n_cols; ++I) {
      const int n = I + e.n_cols * J;
      if (e.phi[n] < 0.5) continue;
      g.push_back(e.shear_rate[n]);
      speed.push_back(std::hypot(e.u[n] - U, e.v[n]));
      x_fluid = std::max(x_fluid, I * lat.dx);
    }
  auto pct = [](std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    const std::size_t k =
        std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q / 100 * (v.size() - 1))));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[k];
  };
  double clip = pct(g, percentile);
  const double g_max = g.empty() ? 0 : *std::max_element(g.begin(), g.end());
  if (!(clip > 0)) clip = g_max > 0 ? g_max : 1;
  const double u_ref = std::max(1e-12, pct(speed, 90));  // the corner at x = d would dwarf the rest

  // panels: the whole domain, and a zoom on the front region when the domain is long
  struct View {
    double x0, x1;
    double spacing;  // arrow lattice spacing (data units)
    std::string label;
  };
  std::vector<View> views;
  views.push_back({0, s.length, s.height / 6, info.filling ? "(a) whole mold" : "(a) whole domain"});
  const double zoom_w = 2.5 * s.height;
  if (info.filling && s.length > 3.2 * s.height) {
    const double right = std::min(s.length, x_fluid + 0.25 * s.height);
    const double left = std::max(0.0, right - zoom_w);
    views.push_back({left, left + zoom_w, s.height / 16, "(b) near the front"});
  }
  constexpr double top = 240, gap = 100, bar_block = 230;
  std::vector<Axes> axes;
  double y = top;
  for (const auto& v : views) {
    const Strip st = strip(v.x1 - v.x0, s.height, 1000);
    Axes a;
    a.px = kLeft, a.py = std::round(y), a.pw = std::round(st.pw), a.ph = std::round(st.ph);
    a.x0 = v.x0, a.x1 = v.x1, a.y0 = 0, a.y1 = s.height;
    axes.push_back(a);
    y += st.ph + gap + kTick + 30;
  }
  const double bar_y = axes.back().py + axes.back().ph + 2.2 * kTick + 80;
  Canvas cv(kWidth, static_cast<int>(std::ceil(bar_y + bar_block)));
  cairo_t* cr = cv.cr();
  title(cr,
        fmt::format("{}: shear rate and {} at t = {}", info.name,
                    info.filling ? "perturbed velocity (u \xE2\x88\x92 U, v)" : "velocity (u, v)", num(s.t)));
  font(cr, kTick);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, kLeft, 120,
       fmt::format("U = {}; air (\xCF\x86 < 0.5) white; particles as circles; colour bar clipped at the {}th "
                   "percentile of the shear rate in the fluid",
                   num(U), num(percentile)),
       0, 0.5);

  for (std::size_t k = 0; k < views.size(); ++k) {
    const Axes& a = axes[k];
    const View& v = views[k];
    // the raster: one sample per pixel centre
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
        std::array<double, 3> c{1, 1, 1};
        if (lat.at(s.phi, xd, yd) >= 0.5) c = viridis(lat.at(s.shear_rate, xd, yd) / clip);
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
    // particles: white circles with a dark rim
    for (const auto& d : s.particles) {
      if (d.x + d.r < a.x0 || d.x - d.r > a.x1) continue;
      const double r = std::max(2.0, d.r * a.scale_x());
      cairo_arc(cr, a.X(d.x), a.Y(d.y), r, 0, 2 * M_PI);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, k == 0 ? 2.5 : 5);
      cairo_stroke_preserve(cr);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_set_line_width(cr, k == 0 ? 1.2 : 2.5);
      cairo_stroke(cr);
    }
    // perturbed-velocity arrows on a coarse lattice, where there is fluid
    const double sp_px = v.spacing * a.scale_x();
    const double scale = 0.9 * sp_px / u_ref;  // pixels per unit speed
    const int nxa = static_cast<int>(std::floor((v.x1 - v.x0) / v.spacing + 1e-9));
    const int nya = static_cast<int>(std::floor(s.height / v.spacing + 1e-9));
    for (int pass = 0; pass < 2; ++pass) {
      // a faint white halo first, then the black arrow: readable on the dark end of the map
      if (pass)
        cairo_set_source_rgb(cr, 0, 0, 0);
      else
        cairo_set_source_rgba(cr, 1, 1, 1, 0.55);
      cairo_set_line_width(cr, pass ? 2.2 : 4.2);
      for (int i = 0; i < nxa; ++i)
        for (int j = 0; j < nya; ++j) {
          const double xd = v.x0 + (i + 0.5) * v.spacing, yd = (j + 0.5) * v.spacing;
          if (lat.at(s.phi, xd, yd) < 0.5) continue;
          const double du = lat.at(s.u, xd, yd) - U, dv = lat.at(s.v, xd, yd);
          const double len = std::hypot(du, dv) * scale;
          const double f = len > 1.6 * sp_px ? 1.6 * sp_px / len : 1.0;  // cap the singular corner
          if (len < 6) continue;                                         // too short to read as an arrow
          arrow(cr, a.X(xd), a.Y(yd), f * du * scale, -f * dv * scale);
        }
    }
    cairo_restore(cr);
    if (k == 1) {
      // where the zoom sits in panel (a)
      cairo_set_source_rgb(cr, 1, 0.2, 0.2);
      cairo_set_line_width(cr, 3);
      const double dash[] = {14, 8};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_rectangle(cr, axes[0].X(v.x0), axes[0].py, axes[0].X(v.x1) - axes[0].X(v.x0), axes[0].ph);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    draw_axes(cr, a, "x", "y", true, 10, std::max(2, static_cast<int>(a.ph / 150)));
    cairo_set_source_rgb(cr, 0, 0, 0);
    font(cr, kLabel, true);
    text(cr, a.px, a.py - 18, v.label, 0, 1);
    // the arrow key, right-aligned above the panel
    const double key = nice_below(u_ref);
    font(cr, kTick);
    const std::string key_text = fmt::format("|u \xE2\x88\x92 U| = {}", num(key));
    const double kx = a.px + a.pw - text_width(cr, key_text);
    text(cr, kx, a.py - 18, key_text, 0, 1);
    cairo_set_line_width(cr, 2.2);
    arrow(cr, kx - 20 - key * scale, a.py - 18 - 0.36 * kTick, key * scale, 0);
  }

  // the colour bar
  {
    const double bx = kLeft, bw = 0.5 * (kWidth - kLeft - kRight), bh = 40;
    for (int i = 0; i < static_cast<int>(bw); ++i) {
      rgb(cr, viridis((i + 0.5) / bw));
      cairo_rectangle(cr, bx + i, bar_y, 1.05, bh);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 2);
    cairo_rectangle(cr, bx, bar_y, bw, bh);
    cairo_stroke(cr);
    font(cr, kTick);
    for (const double t : nice_ticks(0, clip, 6)) {
      const double X = bx + t / clip * bw;
      cairo_move_to(cr, X, bar_y + bh);
      cairo_line_to(cr, X, bar_y + bh + 10);
      cairo_stroke(cr);
      text(cr, X, bar_y + bh + 18, num(t), 0.5, 0);
    }
    font(cr, kLabel);
    text(cr, bx, bar_y + bh + 18 + kTick + 30,
         fmt::format("shear rate (clipped at {}, the {}th percentile; max {})", fmt::format("{:.3g}", clip),
                     num(percentile), fmt::format("{:.3g}", g_max)),
         0, 0);
    // the air swatch
    const double sx = bx + bw + 80;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, sx, bar_y, 80, bh);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_stroke(cr);
    font(cr, kTick);
    text(cr, sx + 100, bar_y + 0.5 * bh, "air (\xCF\x86 < 0.5)", 0, 0.5);
  }
  cv.save(png);
}

// --- front -----------------------------------------------------------------------------------

void draw_front(const std::string& png, const std::vector<RunInfo>& infos,
                const std::vector<std::vector<FrontRow>>& fronts) {
  static constexpr std::array<double, 3> run_colour[] = {
      {0.86, 0.08, 0.08}, {0.10, 0.55, 0.10}, {0.10, 0.25, 0.90}};
  const std::size_t n_runs = std::min(infos.size(), fronts.size());
  double t_max = 0, x_max = 0, v_max = 0, length = 0;
  for (std::size_t r = 0; r < n_runs; ++r) {
    length = std::max(length, infos[r].length);
    for (const auto& f : fronts[r]) {
      t_max = std::max(t_max, f.t);
      x_max = std::max({x_max, f.front_x_center, f.front_x_wall});
      v_max = std::max(v_max, f.fluid_volume);
    }
    if (infos[r].filling && !fronts[r].empty())
      v_max =
          std::max(v_max, fronts[r].front().fluid_volume + infos[r].inlet_velocity * infos[r].height *
                                                               (fronts[r].back().t - fronts[r].front().t));
  }
  if (!(t_max > 0)) t_max = 1;
  // the front axis up to a round number above the furthest front, at most L
  {
    const auto ticks = nice_ticks(0, 1.1 * x_max, 5);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
    x_max = std::min(length > 0 ? length : 1.0, std::ceil(1.1 * x_max / step) * step);
  }
  if (!(x_max > 0)) x_max = length > 0 ? length : 1;
  if (!(v_max > 0)) v_max = 1;
  constexpr double top = 130, ph = 720, gap = 210;
  Axes a, b;
  a.px = b.px = kLeft + 40;
  a.pw = b.pw = kWidth - kLeft - 40 - kRight;
  a.py = top, a.ph = b.ph = ph;
  b.py = top + ph + gap;
  a.x0 = b.x0 = 0, a.x1 = b.x1 = t_max;
  a.y0 = 0, a.y1 = x_max;
  b.y0 = 0, b.y1 = 1.05 * v_max;
  Canvas cv(kWidth, static_cast<int>(b.py + ph + 170));
  cairo_t* cr = cv.cr();
  std::string names;
  for (std::size_t r = 0; r < n_runs; ++r) names += (r ? " vs " : "") + infos[r].name;
  title(cr, names + ": flow front and fluid volume");

  auto polyline = [&](const Axes& ax, const std::vector<FrontRow>& rows, auto value, int kind,
                      const std::array<double, 3>& c) {
    clip_to(cr, ax);
    rgb(cr, c);
    cairo_set_line_width(cr, kind == 3 ? 4 : 4);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    if (kind == 2) {
      const double dash[] = {18, 10};
      cairo_set_dash(cr, dash, 2, 0);
    } else if (kind == 3) {
      const double dash[] = {3, 9};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    }
    for (std::size_t k = 0; k < rows.size(); ++k)
      (k ? cairo_line_to : cairo_move_to)(cr, ax.X(rows[k].t), ax.Y(value(rows[k])));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_restore(cr);
  };
  std::vector<LegendItem> la, lb;
  for (std::size_t r = 0; r < n_runs; ++r) {
    const auto& c = run_colour[r % 3];
    const auto& rows = fronts[r];
    const std::string who = n_runs > 1 ? infos[r].name + ": " : "";
    polyline(
        a, rows, [](const FrontRow& f) { return f.front_x_center; }, 1, c);
    polyline(
        a, rows, [](const FrontRow& f) { return f.front_x_wall; }, 2, c);
    polyline(
        b, rows, [](const FrontRow& f) { return f.fluid_volume; }, 1, c);
    la.push_back({who + "front on the centre line", c, 1});
    la.push_back({who + "furthest wetted wall node", c, 2});
    lb.push_back({who + "fluid volume \xE2\x88\xAB\xCF\x86", c, 1});
    if (infos[r].filling && !rows.empty()) {
      const double v0 = rows.front().fluid_volume, t0 = rows.front().t,
                   q = infos[r].inlet_velocity * infos[r].height;
      std::vector<FrontRow> expected = {{t0, v0, 0, 0}, {rows.back().t, v0 + q * (rows.back().t - t0), 0, 0}};
      const std::array<double, 3> ce = n_runs > 1 ? std::array<double, 3>{0.6 * c[0], 0.6 * c[1], 0.6 * c[2]}
                                                  : std::array<double, 3>{0, 0, 0};
      polyline(
          b, expected, [](const FrontRow& f) { return f.fluid_volume; }, 3, ce);
      double gap = 0;
      for (const auto& f : rows) gap = std::max(gap, std::abs(f.fluid_volume - (v0 + q * (f.t - t0))));
      lb.push_back(
          {who + fmt::format(
                     "expected {} + Q t (Q = {}); max |\xE2\x88\xAB\xCF\x86 \xE2\x88\x92 expected| = {:.2g}",
                     fmt::format("{:.4g}", v0), num(q), gap),
           ce, 3});
    }
  }
  draw_axes(cr, a, "t", "front x", true, 10, 5, true);
  draw_axes(cr, b, "t", "fluid volume", true, 10, 5, true);
  // legends inside the top-left corners, on white
  for (const auto& [ax, items] : {std::pair{&a, &la}, std::pair{&b, &lb}}) {
    font(cr, kTick);
    double w = 0;
    for (const auto& it : *items) w = std::max(w, 60 + text_width(cr, it.label));
    const double h = items->size() * kTick * 1.6 + 10;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, ax->px + 20, ax->py + 20, w + 40, h);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
    double y = ax->py + 20 + 5 + 0.8 * kTick;
    for (const auto& it : *items) {
      legend_row(cr, ax->px + 40, y, {it}, kWidth);
      y += kTick * 1.6;
    }
  }
  cv.save(png);
}

// --- a run's figures and the command ---------------------------------------------------------

std::vector<std::string> draw_run_figures(const RunData& d, const std::string& figdir) {
  fs::create_directories(figdir);
  std::vector<std::string> written;
  const fs::path dir(figdir);
  if (!d.particles.empty() || !d.contours.empty()) {
    const auto panels = particle_panels(d);
    if (!panels.empty()) {
      const std::string p = (dir / "particles_by_set.png").string();
      draw_particles_by_set(p, d.info, panels);
      written.push_back(p);
    }
  }
  const TrajectorySet ts = first_set_trajectories(d, {0.86, 0.08, 0.08});
  if (!ts.paths.empty()) {
    const std::string p = (dir / "trajectories_set1.png").string();
    draw_trajectories(p, d.info, {ts}, d.info.name + ": trajectories of the first set");
    written.push_back(p);
  }
  if (d.last && d.last->n_cols >= 2 && d.last->n_rows >= 2) {
    const std::string p = (dir / "shear_rate.png").string();
    draw_shear_rate(p, d.info, *d.last);
    written.push_back(p);
    if (!d.last->temperature.empty()) {
      const std::string pt = (dir / "temperature.png").string();
      draw_temperature(pt, d.info, *d.last);
      written.push_back(pt);
    }
  }
  if (!d.front.empty()) {
    const std::string p = (dir / "front.png").string();
    draw_front(p, {d.info}, {d.front});
    written.push_back(p);
  }
  return written;
}

FiguresAtFinish::FiguresAtFinish(const sim::Case& c, std::string outdir)
    : info_(rundata::run_info(c)), enabled_(c.output.figures), outdir_(std::move(outdir)) {}

void FiguresAtFinish::on_finish(const sim::State&, const std::vector<sim::StepStats>&) {
  if (!enabled_) return;
  // drawn from the files just written, as `moldfill figures` does
  try {
    const RunData d = rundata::load_run(outdir_, info_);
    rundata::print_warnings(d);
    draw_run_figures(d, (fs::path(outdir_) / "figures").string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: figures of %s not drawn: %s\n", outdir_.c_str(), e.what());
  }
}

int figures_command(const std::string& outdir, const std::optional<std::string>& compare) {
  const RunData d = rundata::load_run(outdir);
  rundata::print_warnings(d);
  const std::string figdir = (fs::path(outdir) / "figures").string();
  const bool had_figdir = fs::exists(figdir);
  std::vector<std::string> written = draw_run_figures(d, figdir);
  if (compare) {
    const RunData o = rundata::load_run(*compare);
    rundata::print_warnings(o);
    RunInfo both = d.info;
    both.length = std::max(d.info.length, o.info.length);
    std::vector<TrajectorySet> runs = {first_set_trajectories(d, {0.86, 0.08, 0.08}),
                                       first_set_trajectories(o, {0.10, 0.60, 0.10})};
    const std::string p = (fs::path(figdir) / "compare_trajectories_set1.png").string();
    draw_trajectories(p, both, runs, "trajectories of the first set: " + d.info.name + " vs " + o.info.name);
    written.push_back(p);
    if (!d.front.empty() || !o.front.empty()) {
      const std::string q = (fs::path(figdir) / "compare_front.png").string();
      draw_front(q, {d.info, o.info}, {d.front, o.front});
      written.push_back(q);
    }
  }
  if (written.empty()) {
    std::error_code ec;
    if (!had_figdir) fs::remove(figdir, ec);  // made here and empty
    throw std::invalid_argument("figures: nothing to draw in '" + outdir +
                                "': none of particles.csv, front.csv, figures/front_contours.csv and "
                                "figures/last_state.bin holds anything to draw");
  }
  for (const auto& w : written) std::printf("%s\n", w.c_str());
  return 0;
}

}  // namespace moldfill::figures
