#include "figures/ensemble_figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>

#include "analysis/ensemble.h"
#include "analysis/statistics.h"
#include "figures/plot.h"
#include "figures/run_figures.h"

namespace moldfill::figures {

namespace {

using nlohmann::json;
namespace P = plot;

constexpr int kColumns = 4, kRows = 6;
constexpr double kPanelW = P::kWidth / double(kColumns), kPanelH = 430, kTop = 150;

const std::array<double, 3> kThis = set_colour(1), kOther = set_colour(3);

double get(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

double at(const json& j, std::size_t i) {
  return j.is_array() && i < j.size() && j[i].is_number() ? j[i].get<double>()
                                                          : std::numeric_limits<double>::quiet_NaN();
}

/// path shortened from the left to fit width w.
std::string fitted(cairo_t* cr, std::string s, double w) {
  if (P::text_width(cr, s) <= w) return s;
  while (s.size() > 4 && P::text_width(cr, "..." + s) > w) s.erase(0, 1);
  return "..." + s;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void pad() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    const double d = hi - lo > 0 ? 0.08 * (hi - lo) : std::max(1e-12, 0.05 * std::abs(hi) + 1e-12);
    lo -= d, hi += d;
  }
};

P::Axes panel_axes(int slot) {
  const int c = slot % kColumns, r = slot / kColumns;
  P::Axes a;
  a.px = c * kPanelW + 150;
  a.py = kTop + r * kPanelH + 70;
  a.pw = kPanelW - 190;
  a.ph = kPanelH - 140;
  return a;
}

void panel_title(cairo_t* cr, int slot, const std::string& s) {
  const int c = slot % kColumns, r = slot / kColumns;
  P::font(cr, 24, true);
  cairo_set_source_rgb(cr, 0, 0, 0);
  P::text(cr, c * kPanelW + 20, kTop + r * kPanelH + 40, fitted(cr, s, kPanelW - 40), 0, 1);
}

void interval(cairo_t* cr, const P::Axes& a, double x, const json& f, const std::array<double, 3>& col) {
  P::rgb(cr, col);
  const double lo = f["ci95"][0].is_number() ? f["ci95"][0].get<double>() : NAN;
  const double hi = f["ci95"][1].is_number() ? f["ci95"][1].get<double>() : NAN;
  // the seeds' values
  int i = 0;
  for (const auto& [seed, v] : f["values"].items()) {
    const double jitter = 0.22 * (((i++ * 7) % 11) / 10.0 - 0.5);
    cairo_arc(cr, a.X(x - 0.3 + jitter), a.Y(v.get<double>()), 6, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  cairo_set_line_width(cr, 6);
  if (std::isfinite(lo) && std::isfinite(hi)) {
    cairo_move_to(cr, a.X(x + 0.1), a.Y(lo));
    cairo_line_to(cr, a.X(x + 0.1), a.Y(hi));
    for (double y : {lo, hi}) {
      cairo_move_to(cr, a.X(x + 0.02), a.Y(y));
      cairo_line_to(cr, a.X(x + 0.18), a.Y(y));
    }
    cairo_stroke(cr);
  }
  const double m = get(f, "mean");
  if (std::isfinite(m)) {
    cairo_set_line_width(cr, 4);
    cairo_move_to(cr, a.X(x - 0.05), a.Y(m));
    cairo_line_to(cr, a.X(x + 0.25), a.Y(m));
    cairo_stroke(cr);
  }
}

void add_range(Range& r, const json& f) {
  for (const auto& [seed, v] : f["values"].items()) r.add(v.get<double>());
  r.add(at(f["ci95"], 0));
}

class Pages {
 public:
  Pages(std::string dir, std::string stem, std::string heading, std::string who, int total)
      : dir_(std::move(dir)),
        stem_(std::move(stem)),
        heading_(std::move(heading)),
        who_(std::move(who)),
        left_(total) {}
  /// The canvas and slot of the next panel.
  std::pair<cairo_t*, int> next() {
    if (!canvas_ || slot_ == kColumns * kRows) flush(), start();
    return {canvas_->cr(), slot_++};
  }
  std::vector<std::string> finish() {
    flush();
    return written_;
  }

 private:
  void start() {
    const int rows = std::clamp((left_ + kColumns - 1) / kColumns, 1, kRows);
    left_ -= rows * kColumns;
    canvas_ = std::make_unique<P::Canvas>(P::kWidth, int(kTop + rows * kPanelH + 20));
    slot_ = 0;
    cairo_t* cr = canvas_->cr();
    P::font(cr, P::kLabel, true);
    cairo_set_source_rgb(cr, 0, 0, 0);
    P::text(cr, 30, 55, heading_ + fmt::format(" (page {})", written_.size() + 1), 0, 1);
    P::font(cr, P::kTick);
    P::text(cr, 30, 105, fitted(cr, who_, P::kWidth - 60), 0, 1);
  }
  void flush() {
    if (!canvas_ || slot_ == 0) return;
    const std::string f = fmt::format("{}/{}_{:02d}.png", dir_, stem_, written_.size() + 1);
    canvas_->save(f);
    written_.push_back(f);
    canvas_.reset();
  }
  std::string dir_, stem_, heading_, who_;
  int left_ = 0;  // panels not yet on a page
  std::unique_ptr<P::Canvas> canvas_;
  int slot_ = 0;
  std::vector<std::string> written_;
};

/// The finding's seeds differ by more than rounding: the test ensemble.json's findings are planned
/// with (analysis/ensemble.cpp), whose rule, stats::kRoundingSpread, leaves out ten seeds of 0.025
/// with an SD of 4e-18 from the rounding of their mean (an axis over that range has no ticks).
bool varies(const json& f) {
  std::vector<double> x;
  if (f.contains("values") && f["values"].is_object())
    for (const auto& v : f["values"])
      if (v.is_number()) x.push_back(v.get<double>());
  return analysis::stats::one_sample_t_test(x).testable;
}

}  // namespace

std::vector<std::string> draw_ensemble_figures(const std::string& dir, const json& e) {
  // the pages of an earlier drawing go first: fewer pages now (or none, one seed) leave none stale
  std::error_code ec;
  std::vector<std::filesystem::path> old;
  for (const auto& f : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = f.path().filename().string();
    if ((n.starts_with("ensemble_findings_") || n.starts_with("ensemble_arrays_")) && n.ends_with(".png"))
      old.push_back(f.path());
  }
  for (const auto& f : old) std::filesystem::remove(f, ec);
  const json& fa = e["findings"];
  const bool cmp = e.contains("compare");
  const json empty = json::object();
  const json& fb = cmp ? e["compare"]["findings"] : empty;
  const json& paired = cmp ? e["paired"]["findings"] : empty;
  const std::string who = cmp ? fmt::format("red: {}, blue: {}", e["ensemble"].get<std::string>(),
                                            e["compare"]["ensemble"].get<std::string>())
                              : "red: " + e["ensemble"].get<std::string>();
  std::vector<std::string> files;

  std::map<std::string, std::vector<std::string>> families;  // family -> paths, in order
  std::vector<std::string> family_order, shown;
  for (const auto& [path, f] : fa.items()) {
    if (path.find('[') != std::string::npos) {
      const std::string fam = analysis::ensemble::family_of(path);
      if (!families.count(fam)) family_order.push_back(fam);
      families[fam].push_back(path);
    } else if (varies(f) || (fb.contains(path) && varies(fb[path]))) {
      shown.push_back(path);
    }
  }
  Pages scalars(dir, "ensemble_findings",
                "Each finding over the seeds (dots), its mean (bar) and 95 % t-interval", who,
                static_cast<int>(shown.size()));
  for (const auto& path : shown) {
    const json& f = fa[path];
    const bool in_b = fb.contains(path);
    auto [cr, slot] = scalars.next();
    Range r;
    add_range(r, f);
    r.add(at(f["ci95"], 1));
    if (in_b) add_range(r, fb[path]), r.add(at(fb[path]["ci95"], 1));
    r.pad();
    P::Axes a = panel_axes(slot);
    a.x0 = 0.4, a.x1 = in_b ? 2.6 : 1.6, a.y0 = r.lo, a.y1 = r.hi;
    panel_title(cr, slot, path);
    P::draw_axes(cr, a, "", "", false, 2, 4);
    interval(cr, a, 1, f, kThis);
    if (in_b) interval(cr, a, 2, fb[path], kOther);
    if (paired.contains(path)) {
      const double p = get(paired[path], "p_holm");
      P::font(cr, 24);
      cairo_set_source_rgb(cr, 0, 0, 0);
      P::text(cr, a.px + 10, a.py + a.ph + 40,
              std::isfinite(p) ? fmt::format("paired t, Holm p = {:.3g}", p)
                               : std::string("paired t: untestable"),
              0, 1);
    }
  }
  for (const auto& f : scalars.finish()) files.push_back(f);

  std::vector<std::string> shown_families;
  for (const auto& fam : family_order)
    if (std::any_of(families[fam].begin(), families[fam].end(),
                    [&](const std::string& p) { return varies(fa[p]) || (fb.contains(p) && varies(fb[p])); }))
      shown_families.push_back(fam);
  Pages arrays(dir, "ensemble_arrays",
               "Array findings by element (x: the element's place): mean and 95 % t-interval", who,
               static_cast<int>(shown_families.size()));
  for (const auto& fam : shown_families) {
    const auto& paths = families[fam];
    auto [cr, slot] = arrays.next();
    Range r;
    for (const auto& p : paths) {
      r.add(at(fa[p]["ci95"], 0)), r.add(at(fa[p]["ci95"], 1)), r.add(get(fa[p], "mean"));
      if (fb.contains(p)) r.add(at(fb[p]["ci95"], 0)), r.add(at(fb[p]["ci95"], 1)), r.add(get(fb[p], "mean"));
    }
    r.pad();
    P::Axes a = panel_axes(slot);
    a.x0 = -0.5, a.x1 = paths.size() - 0.5, a.y0 = r.lo, a.y1 = r.hi;
    panel_title(cr, slot, fam);
    P::draw_axes(cr, a, "", "", true, 5, 4);
    P::clip_to(cr, a);
    for (int side = 0; side < (cmp ? 2 : 1); ++side) {
      const json& F = side == 0 ? fa : fb;
      P::rgb(cr, side == 0 ? kThis : kOther);
      const double dx = cmp ? (side == 0 ? -0.12 : 0.12) : 0;
      cairo_set_line_width(cr, 3);
      for (std::size_t i = 0; i < paths.size(); ++i) {
        if (!F.contains(paths[i])) continue;
        const json& f = F[paths[i]];
        const double lo = at(f["ci95"], 0), hi = at(f["ci95"], 1), m = get(f, "mean");
        if (std::isfinite(lo) && std::isfinite(hi)) {
          cairo_move_to(cr, a.X(i + dx), a.Y(lo));
          cairo_line_to(cr, a.X(i + dx), a.Y(hi));
          cairo_stroke(cr);
        }
        if (std::isfinite(m)) {
          cairo_arc(cr, a.X(i + dx), a.Y(m), 5, 0, 2 * M_PI);
          cairo_fill(cr);
        }
      }
    }
    cairo_restore(cr);
  }
  for (const auto& f : arrays.finish()) files.push_back(f);
  return files;
}

}  // namespace moldfill::figures
