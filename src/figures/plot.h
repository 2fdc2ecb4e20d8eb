// Plot primitives shared by the run's figures (figures/run_figures.cpp) and the analysis figures
// (figures/analysis_figures.cpp): a cairo canvas saved atomically as PNG, data-to-pixel axes,
// text, ticks, frames and legend rows, with the sizes and font every picture uses.
#pragma once

#include <cairo.h>
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/output_dir.h"
#include "rundata/RunData.h"

namespace moldfill::figures::plot {

using rundata::RunInfo;
using rundata::Segment;

namespace fs = std::filesystem;

constexpr int kWidth = 2400;                            // every figure: 2400 px wide (8 in at 300 dpi)
constexpr double kLeft = 170, kRight = 60;              // plot margins
constexpr double kTick = 34, kLabel = 40, kTitle = 44;  // font sizes (px)
constexpr const char* kFont = "DejaVu Sans";

/// A cairo image surface and context; writes the PNG on save().
class Canvas {
 public:
  Canvas(int w, int h) {
    s_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cr_ = cairo_create(s_);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(s_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() const { return cr_; }
  void save(const std::string& png) const {
    cairo_surface_flush(s_);
    const fs::path p(png);
    if (p.has_parent_path()) fs::create_directories(p.parent_path());
    io::record_output(png);
    const std::string tmp = png + ".tmp";
    const cairo_status_t st = cairo_surface_write_to_png(s_, tmp.c_str());
    if (st != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("cannot write '" + png + "': " + cairo_status_to_string(st));
    fs::rename(tmp, png);
  }

 private:
  cairo_surface_t* s_;
  cairo_t* cr_;
};

/// A plot rectangle (pixels) and the data range it shows.
struct Axes {
  double px = 0, py = 0, pw = 1, ph = 1;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double X(double x) const { return px + (x - x0) / (x1 - x0) * pw; }
  double Y(double y) const { return py + ph - (y - y0) / (y1 - y0) * ph; }
  double scale_x() const { return pw / (x1 - x0); }
};

inline void rgb(cairo_t* cr, const std::array<double, 3>& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

inline void font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

/// Text anchored at (x, y): ha 0 left, 0.5 centre, 1 right; va 0 top, 0.5 middle, 1 baseline.
/// Returns the advance width.
inline double text(cairo_t* cr, double x, double y, const std::string& s, double ha = 0, double va = 1) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double cap = 0.73 * fe.ascent;
  cairo_move_to(cr, x - ha * e.x_advance, y + (1 - va) * cap);
  cairo_show_text(cr, s.c_str());
  cairo_new_path(cr);
  return e.x_advance;
}

inline double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

inline void text_vertical(cairo_t* cr, double x, double y, const std::string& s) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, s, 0.5, 0.5);
  cairo_restore(cr);
}

/// Ticks at the multiples of a 1-2-5 step in [lo, hi], about `target` of them. The k-th tick is
/// k × step (not a running sum, which stops moving once step is below lo's resolution); a range
/// the doubles cannot split into ticks (or whose width overflows) gets its two ends, an empty or
/// reversed one {lo}, non-finite ends none.
inline std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  const double resolution = 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(lo), std::abs(hi));
  if (!std::isfinite(step) || !(step > resolution) || !(last - first < 1000)) return {lo, hi};
  std::vector<double> r;
  for (double k = first; k <= last; k += 1) {
    const double v = k * step;
    r.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return r;
}

inline std::string num(double v) { return fmt::format("{:g}", std::abs(v) < 1e-12 ? 0.0 : v); }

/// Frame, outward ticks on the four sides' left and bottom, tick labels and axis labels.
inline void draw_axes(cairo_t* cr, const Axes& a, const std::string& xlabel, const std::string& ylabel,
                      bool x_numbers, int x_target = 10, int y_target = 4, bool y_label_vertical = false) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.5);
  cairo_rectangle(cr, a.px, a.py, a.pw, a.ph);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 2);
  font(cr, kTick);
  for (const double x : nice_ticks(a.x0, a.x1, x_target)) {
    const double X = a.X(x);
    cairo_move_to(cr, X, a.py + a.ph);
    cairo_line_to(cr, X, a.py + a.ph + 12);
    cairo_move_to(cr, X, a.py);
    cairo_line_to(cr, X, a.py - 7);
    cairo_stroke(cr);
    if (x_numbers) text(cr, X, a.py + a.ph + 20, num(x), 0.5, 0);
  }
  double widest = 0;
  for (const double y : nice_ticks(a.y0, a.y1, y_target)) {
    const double Y = a.Y(y);
    cairo_move_to(cr, a.px, Y);
    cairo_line_to(cr, a.px - 12, Y);
    cairo_move_to(cr, a.px + a.pw, Y);
    cairo_line_to(cr, a.px + a.pw + 7, Y);
    cairo_stroke(cr);
    widest = std::max(widest, text(cr, a.px - 20, Y, num(y), 1, 0.5));
  }
  font(cr, kLabel);
  if (x_numbers && !xlabel.empty())
    text(cr, a.px + 0.5 * a.pw, a.py + a.ph + 20 + kTick + 24, xlabel, 0.5, 0);
  if (!ylabel.empty()) {
    if (y_label_vertical)
      text_vertical(cr, a.px - 20 - widest - 30, a.py + 0.5 * a.ph, ylabel);
    else
      text(cr, a.px - 20 - widest - 16, a.py + 0.5 * a.ph, ylabel, 1, 0.5);
  }
}

inline void clip_to(cairo_t* cr, const Axes& a) {
  cairo_save(cr);
  cairo_rectangle(cr, a.px, a.py, a.pw, a.ph);
  cairo_clip(cr);
}

/// The buffer zone [0, d] shaded light grey with a dashed line at x = d.
inline void draw_buffer_zone(cairo_t* cr, const Axes& a, const RunInfo& info) {
  if (!info.filling || info.buffer_length <= 0) return;
  clip_to(cr, a);
  cairo_set_source_rgb(cr, 0.93, 0.93, 0.93);
  cairo_rectangle(cr, a.X(0), a.py, a.X(info.buffer_length) - a.X(0), a.ph);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
  cairo_set_line_width(cr, 2);
  const double dash[] = {12, 8};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, a.X(info.buffer_length), a.py);
  cairo_line_to(cr, a.X(info.buffer_length), a.py + a.ph);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_restore(cr);
}

inline void draw_segments(cairo_t* cr, const Axes& a, const std::vector<Segment>& segs, double width) {
  clip_to(cr, a);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const auto& s : segs) {
    cairo_move_to(cr, a.X(s.x0), a.Y(s.y0));
    cairo_line_to(cr, a.X(s.x1), a.Y(s.y1));
  }
  cairo_stroke(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_restore(cr);
}

inline void disc(cairo_t* cr, const Axes& a, double x, double y, double r_data,
                 const std::array<double, 3>& c, double outline) {
  const double r = std::max(1.5, r_data * a.scale_x());
  cairo_arc(cr, a.X(x), a.Y(y), r, 0, 2 * M_PI);
  rgb(cr, c);
  if (outline > 0) {
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.15 * c[0], 0.15 * c[1], 0.15 * c[2]);
    cairo_set_line_width(cr, outline);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

/// Title line at the top left.
inline void title(cairo_t* cr, const std::string& s) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  font(cr, kTitle, true);
  text(cr, kLeft, 30, s, 0, 0);
}

/// Legend entries drawn left to right from (x, y) (the middle of the line), wrapping at the right.
struct LegendItem {
  std::string label;
  std::array<double, 3> colour;
  int kind = 0;  // 0 disc, 1 line, 2 dashed line, 3 dotted line, 4 swatch
};
/// Returns the y of the last line; with draw false only measures.
inline double legend_row(cairo_t* cr, double x, double y, const std::vector<LegendItem>& items, double right,
                         bool draw = true) {
  font(cr, kTick);
  const double x_start = x;
  for (const auto& it : items) {
    const double w = 60 + text_width(cr, it.label) + 46;
    if (x + w > right && x > x_start) {
      x = x_start;
      y += kTick * 1.6;
    }
    if (!draw) {
      x += w;
      continue;
    }
    rgb(cr, it.colour);
    if (it.kind == 0) {
      cairo_arc(cr, x + 18, y, 12, 0, 2 * M_PI);
      cairo_fill(cr);
    } else if (it.kind == 4) {
      cairo_rectangle(cr, x, y - 14, 48, 28);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
    } else {
      cairo_set_line_width(cr, 5);
      if (it.kind == 2) {
        const double dash[] = {16, 9};
        cairo_set_dash(cr, dash, 2, 0);
      } else if (it.kind == 3) {
        const double dash[] = {4, 8};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      }
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x + 48, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, x + 60, y, it.label, 0, 0.5);
    x += w;
  }
  return y;
}

}  // namespace moldfill::figures::plot
