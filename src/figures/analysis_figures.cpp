// The figures of `moldfill analyze` (figures/analysis_*.png), drawn with the plot primitives of
// figures/plot.h from the typed results of analysis::analyze.
#include "figures/analysis_figures.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include "figures/plot.h"
#include "figures/run_figures.h"

namespace moldfill::figures {

namespace {

using namespace plot;
using analysis::RunAnalysis;
using rundata::RunData;

constexpr std::array<double, 3> kRunColour[] = {{0.86, 0.08, 0.08}, {0.10, 0.45, 0.90}};

/// Panels stacked vertically, each drawn by its callback inside its axes (clipped), then framed.
struct PanelSpec {
  std::string title, xlabel, ylabel;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  std::function<void(cairo_t*, const Axes&)> draw;
  std::vector<LegendItem> legend;
};

void draw_panels(const std::string& png, const std::string& heading, const std::vector<PanelSpec>& panels,
                 double ph = 520) {
  constexpr double top = 110, gap = 330;
  const double h = top + panels.size() * (ph + gap) + 20;
  Canvas cv(kWidth, static_cast<int>(h));
  cairo_t* cr = cv.cr();
  title(cr, heading);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const auto& p = panels[k];
    Axes a;
    a.px = kLeft + 60;
    a.pw = kWidth - a.px - kRight;
    a.py = top + 70 + k * (ph + gap);
    a.ph = ph;
    a.x0 = p.x0, a.x1 = p.x1, a.y0 = p.y0, a.y1 = p.y1;
    cairo_set_source_rgb(cr, 0, 0, 0);
    font(cr, kLabel, false);
    text(cr, a.px, a.py - 30, p.title, 0, 1);
    clip_to(cr, a);
    if (p.draw) p.draw(cr, a);
    cairo_restore(cr);
    draw_axes(cr, a, p.xlabel, p.ylabel, true, 10, 5, true);
    if (!p.legend.empty()) legend_row(cr, a.px, a.py + a.ph + 175, p.legend, kWidth - 10);
  }
  cv.save(png);
}

void polyline(cairo_t* cr, const Axes& a, const std::vector<std::array<double, 2>>& pts,
              const std::array<double, 3>& c, double width, bool dashed = false) {
  if (pts.size() < 2) return;
  rgb(cr, c);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (dashed) {
    const double dash[] = {16, 9};
    cairo_set_dash(cr, dash, 2, 0);
  }
  for (std::size_t k = 0; k < pts.size(); ++k)
    (k ? cairo_line_to : cairo_move_to)(cr, a.X(pts[k][0]), a.Y(pts[k][1]));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

void dot(cairo_t* cr, const Axes& a, double x, double y, double r, const std::array<double, 3>& c) {
  rgb(cr, c);
  cairo_arc(cr, a.X(x), a.Y(y), r, 0, 2 * M_PI);
  cairo_fill(cr);
}

void vline(cairo_t* cr, const Axes& a, double x, double grey = 0.6) {
  cairo_set_source_rgb(cr, grey, grey, grey);
  cairo_set_line_width(cr, 2);
  const double dash[] = {8, 8};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, a.X(x), a.py);
  cairo_line_to(cr, a.X(x), a.py + a.ph);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

std::string short_num(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "n/a"; }

/// The mean distance of the maxima to the diagonals ("n/a" without maxima).
std::string distance_text(const analysis::RingMaxima& m) {
  return m.n_maxima ? short_num(m.mean_distance_to_diagonal) : "n/a";
}

int max_set(const RunData& d) {
  int m = 1;
  for (const auto& p : d.particles) m = std::max(m, p.set);
  return m;
}

}  // namespace

std::vector<std::string> draw_analysis_figures(const std::string& figdir, const std::vector<RunData>& runs,
                                               const std::vector<RunAnalysis>& results) {
  fs::create_directories(figdir);
  const fs::path dir(figdir);
  std::vector<std::string> written;
  const std::size_t n = std::min(runs.size(), results.size());
  std::string names;
  for (std::size_t r = 0; r < n; ++r) names += (r ? " vs " : "") + runs[r].info.name;

  // 1. first-set particles near the front against t
  {
    double t_max = 0;
    std::vector<LegendItem> legend;
    for (std::size_t r = 0; r < n; ++r) {
      if (!results[r].particles) continue;
      for (const auto& e : results[r].particles->near_front) t_max = std::max(t_max, e.t);
      legend.push_back({runs[r].info.label, kRunColour[r], 1});
    }
    PanelSpec p{"fraction of the first set within one gap height H behind the centre-line front",
                "t",
                "fraction",
                0,
                std::max(1.0, t_max),
                0,
                1.05,
                nullptr,
                legend};
    p.draw = [&](cairo_t* cr, const Axes& a) {
      for (const double t : {3.0, 4.0, 7.0}) vline(cr, a, t);
      for (std::size_t r = 0; r < n; ++r) {
        if (!results[r].particles) continue;
        std::vector<std::array<double, 2>> pts;
        for (const auto& e : results[r].particles->near_front)
          if (e.n_first_set > 0) pts.push_back({e.t, static_cast<double>(e.n_near) / e.n_first_set});
        polyline(cr, a, pts, kRunColour[r], 5);
        for (const auto& q : pts) dot(cr, a, q[0], q[1], 7, kRunColour[r]);
      }
    };
    const std::string f = (dir / "analysis_near_front.png").string();
    draw_panels(f, names + ": first set at the front (dashed: t = 3, 4, 7)", {p});
    written.push_back(f);
  }

  // 2. wall order: near-wall particles, x against set, with the 10-90 % bands
  {
    std::vector<PanelSpec> panels;
    for (std::size_t r = 0; r < n; ++r) {
      if (!results[r].particles) continue;
      const int ns = max_set(runs[r]);
      const analysis::WallOrder& w = results[r].particles->wall_order;
      const double t = w.t;
      for (const char* wall : {"bottom", "top"}) {
        const bool bottom_wall = std::string(wall) == "bottom";
        PanelSpec p;
        p.title = fmt::format(
            "{} at t = {:g}, {} wall: rank correlation of x with set {}, mean band width {}",
            runs[r].info.name, t, wall, short_num(bottom_wall ? w.rank_corr_bottom : w.rank_corr_top),
            short_num(bottom_wall ? w.mean_band_width_bottom : w.mean_band_width_top));
        p.xlabel = "x (along the wall)";
        p.ylabel = "set";
        p.x0 = 0, p.x1 = runs[r].info.length, p.y0 = 0.3, p.y1 = ns + 0.7;
        const RunData* d = &runs[r];
        const std::string wall_s = wall;
        auto started = std::make_shared<std::set<int>>();
        for (const auto& e : analysis::wall_arrivals(runs[r]))
          if (e.started_near_wall) started->insert(e.id);
        p.draw = [d, &w, t, wall_s, started](cairo_t* cr, const Axes& a) {
          const double h = d->info.height, dia = 2 * d->info.particle_radius;
          for (const auto& q : d->particles) {
            if (std::abs(q.t - t) > 1e-9 * std::max(1.0, t)) continue;
            const double dist = std::min(q.y, h - q.y);
            const bool bottom = q.y <= h - q.y;
            if (dist > dia || bottom != (wall_s == "bottom") || q.x < d->info.buffer_length) continue;
            // spread the dots of one set by their wall distance so that neighbours stay visible
            const double y = q.set - 0.3 + 0.6 * dist / dia;
            if (started->count(q.id)) {  // injected at the wall: left out of the order, hollow
              rgb(cr, set_colour(q.set));
              cairo_set_line_width(cr, 2.5);
              cairo_arc(cr, a.X(q.x), a.Y(y), 7, 0, 2 * M_PI);
              cairo_stroke(cr);
            } else {
              dot(cr, a, q.x, y, 7, set_colour(q.set));
            }
          }
          for (const auto& b : w.bands) {
            if (b.wall != wall_s) continue;
            const double s = b.set;
            cairo_set_source_rgb(cr, 0, 0, 0);
            cairo_set_line_width(cr, 4);
            cairo_move_to(cr, a.X(b.x_p10), a.Y(s + 0.42));
            cairo_line_to(cr, a.X(b.x_p90), a.Y(s + 0.42));
            cairo_stroke(cr);
          }
        };
        panels.push_back(p);
      }
    }
    const std::string f = (dir / "analysis_wall_order.png").string();
    draw_panels(f, names + ": particles at the walls (hollow: injected there)", panels, 420);
    written.push_back(f);
  }

  // 3. gap-wise concentration profiles
  {
    std::vector<PanelSpec> panels;
    static const std::vector<analysis::Profile> none;
    const auto& prof0 = results[0].particles ? results[0].particles->profiles : none;
    for (std::size_t k = 0; k < prof0.size(); ++k) {
      double fmax = 0.05;
      for (std::size_t r = 0; r < n; ++r) {
        if (!results[r].particles) continue;
        const auto& pr = results[r].particles->profiles;
        if (k < pr.size())
          for (const double v : pr[k].area_fraction) fmax = std::max(fmax, v);
      }
      PanelSpec p;
      p.title = fmt::format("x = {:g} \xC2\xB1 {:g} at t = {:g}", prof0[k].x, 0.5 * prof0[k].window,
                            results[0].particles->analysis_time);
      p.xlabel = "y (across the gap)";
      p.ylabel = "area fraction";
      p.x0 = 0, p.x1 = runs[0].info.height, p.y0 = 0, p.y1 = 1.1 * fmax;
      for (std::size_t r = 0; r < n; ++r)
        if (results[r].particles) p.legend.push_back({runs[r].info.name, kRunColour[r], 1});
      p.draw = [&results, n, k](cairo_t* cr, const Axes& a) {
        for (std::size_t r = 0; r < n; ++r) {
          if (!results[r].particles) continue;
          const auto& pr = results[r].particles->profiles;
          if (k >= pr.size()) continue;
          const auto& y = pr[k].y;
          const auto& f = pr[k].area_fraction;
          const double dy = y.size() > 1 ? y[1] - y[0] : 1;
          std::vector<std::array<double, 2>> pts;
          for (std::size_t i = 0; i < y.size(); ++i) {
            pts.push_back({y[i] - 0.5 * dy, f[i]});
            pts.push_back({y[i] + 0.5 * dy, f[i]});
          }
          polyline(cr, a, pts, kRunColour[r], 5);
        }
      };
      panels.push_back(p);
    }
    if (!panels.empty()) {
      const std::string f = (dir / "analysis_profiles.png").string();
      draw_panels(f, names + ": gap-wise particle area fraction", panels, 360);
      written.push_back(f);
    }
  }

  // 4. wall arrivals: where and when each particle first comes within one diameter of a wall
  {
    std::vector<PanelSpec> panels;
    for (std::size_t r = 0; r < n; ++r) {
      if (runs[r].particles.empty()) continue;
      const auto arr = std::make_shared<std::vector<analysis::Arrival>>(analysis::wall_arrivals(runs[r]));
      double t_max = 1;
      for (const auto& p : runs[r].particles) t_max = std::max(t_max, p.t);
      // brace-initialized: assigning the short labels trips g++ 12's false -Wrestrict
      PanelSpec p{fmt::format("{}: first arrival within one diameter of a wall (hollow: started there)",
                              runs[r].info.name),
                  "t",
                  "x",
                  0,
                  t_max,
                  0,
                  runs[r].info.length,
                  nullptr,
                  {}};
      p.draw = [arr](cairo_t* cr, const Axes& a) {
        for (const auto& e : *arr) {
          if (e.started_near_wall) {
            rgb(cr, set_colour(e.set));
            cairo_set_line_width(cr, 2);
            cairo_arc(cr, a.X(e.t), a.Y(e.x), 7, 0, 2 * M_PI);
            cairo_stroke(cr);
          } else {
            dot(cr, a, e.t, e.x, 8, set_colour(e.set));
          }
        }
      };
      panels.push_back(p);
    }
    const std::string f = (dir / "analysis_wall_arrivals.png").string();
    draw_panels(f, names + ": wall arrivals coloured by set", panels, 600);
    written.push_back(f);
  }

  // 5. first wall contacts (every step, or the output times of older runs) and cumulative arrivals
  if (std::any_of(results.begin(), results.begin() + static_cast<long>(n),
                  [](const RunAnalysis& a) { return a.measures.has_value(); })) {
    std::vector<PanelSpec> panels;
    for (std::size_t r = 0; r < n; ++r) {
      if (!results[r].measures) continue;
      const auto m = std::make_shared<analysis::Measures>(*results[r].measures);
      double t_max = 1;
      for (const auto& p : runs[r].particles) t_max = std::max(t_max, p.t);
      std::vector<LegendItem> sets;
      for (int k = 1; k <= std::min(max_set(runs[r]), 9); ++k)
        sets.push_back({fmt::format("set {}", k), set_colour(k), 1});
      PanelSpec p{fmt::format("{}: first wall contact, {} (small: gap <= R, large: < {:g} R)",
                              runs[r].info.name, runs[r].wall_contacts ? "every step" : "output times",
                              m->first_contacts[0].gap_over_radius),
                  "t",
                  "x",
                  0,
                  t_max,
                  0,
                  runs[r].info.length,
                  nullptr,
                  sets};
      p.draw = [m](cairo_t* cr, const Axes& a) {
        for (const auto& fc : m->first_contacts)
          for (const auto& e : fc.events)
            dot(cr, a, e.t, e.x, fc.level == "contact" ? 10 : 5, set_colour(e.set));
      };
      panels.push_back(p);
      const auto& ca = m->cumulative_arrivals[1];  // the near level
      int n_max = 1;
      for (const auto& row : ca.n_by_set)
        for (const int v : row) n_max = std::max(n_max, v);
      PanelSpec q{fmt::format("{}: cumulative wall arrivals (gap <= R) by set", runs[r].info.name),
                  "t",
                  "particles",
                  0,
                  t_max,
                  0,
                  n_max * 1.05,
                  nullptr,
                  {}};
      q.draw = [m](cairo_t* cr, const Axes& a) {
        const auto& c = m->cumulative_arrivals[1];
        for (std::size_t k = 0; k < c.sets.size(); ++k) {
          std::vector<std::array<double, 2>> pts;
          for (std::size_t i = 0; i < c.t.size(); ++i)
            pts.push_back({c.t[i], static_cast<double>(c.n_by_set[k][i])});
          polyline(cr, a, pts, set_colour(c.sets[k]), 4);
        }
      };
      panels.push_back(q);
    }
    const std::string f = (dir / "analysis_wall_contacts.png").string();
    draw_panels(f, names + ": first wall contacts coloured by set", panels, 520);
    written.push_back(f);
  }

  // 6. shear rate: distribution and the angles of the maxima around particles
  if (std::any_of(results.begin(), results.begin() + static_cast<long>(n),
                  [](const RunAnalysis& a) { return a.shear.has_value(); })) {
    double fmax = 0.01, amax = 0.01;
    std::vector<LegendItem> legend;
    for (std::size_t r = 0; r < n; ++r) {
      if (!results[r].shear) continue;
      const auto& sh = *results[r].shear;
      for (const double v : sh.stats.fraction) fmax = std::max(fmax, v);
      for (const auto* m : {&sh.low_shear, &sh.high_shear}) {
        const double nm = std::max(1, m->n_maxima);
        for (const double v : m->angle_histogram_10deg()) amax = std::max(amax, v / nm);
      }
      legend.push_back(
          {fmt::format("{} (mean {:.3g}, median {:.3g})", runs[r].info.name, sh.stats.mean, sh.stats.p50),
           kRunColour[r], 1});
    }
    PanelSpec h{"distribution of the shear rate over the fluid past the buffer zone, outside the particles",
                "log10 shear rate",
                "fraction",
                -3,
                2,
                0,
                1.1 * fmax,
                nullptr,
                legend};
    h.draw = [&results, n](cairo_t* cr, const Axes& a) {
      for (std::size_t r = 0; r < n; ++r) {
        if (!results[r].shear) continue;
        const auto& e = results[r].shear->stats.log10_edges;
        const auto& f = results[r].shear->stats.fraction;
        std::vector<std::array<double, 2>> pts;
        for (std::size_t i = 0; i < f.size(); ++i) {
          pts.push_back({e[i], f[i]});
          pts.push_back({e[i + 1], f[i]});
        }
        polyline(cr, a, pts, kRunColour[r], 5);
      }
    };
    std::vector<LegendItem> alegend;
    for (std::size_t r = 0; r < n; ++r) {
      if (!results[r].shear || !results[r].has_particles()) continue;
      const auto& m = results[r].shear->low_shear;
      const auto& mh = results[r].shear->high_shear;
      alegend.push_back({fmt::format("{}, low-shear regions: {} particles, mean distance to diagonal {} deg",
                                     runs[r].info.name, m.n_particles_used, distance_text(m)),
                         kRunColour[r], 1});
      alegend.push_back(
          {fmt::format("sheared regions: {} particles, {} deg", mh.n_particles_used, distance_text(mh)),
           kRunColour[r], 2});
    }
    PanelSpec g{
        "shear-rate maxima on the ring r = 1.5 R (solid: low-shear regions, dashed: sheared; grey: "
        "45, 135, 225, 315 deg)",
        "angle from the flow direction (deg)",
        "fraction",
        0,
        360,
        0,
        1.1 * amax,
        nullptr,
        alegend};
    g.draw = [&results, n](cairo_t* cr, const Axes& a) {
      for (const double t : {45.0, 135.0, 225.0, 315.0}) vline(cr, a, t, 0.4);
      for (std::size_t r = 0; r < n; ++r) {
        if (!results[r].shear || !results[r].has_particles()) continue;
        for (const auto* m : {&results[r].shear->low_shear, &results[r].shear->high_shear}) {
          const double nm = std::max(1, m->n_maxima);
          const auto hist = m->angle_histogram_10deg();
          std::vector<std::array<double, 2>> pts;
          for (std::size_t i = 0; i < hist.size(); ++i) {
            pts.push_back({10.0 * i, hist[i] / nm});
            pts.push_back({10.0 * (i + 1), hist[i] / nm});
          }
          polyline(cr, a, pts, kRunColour[r], 5, m == &results[r].shear->high_shear);
        }
      }
    };
    const std::string f = (dir / "analysis_shear.png").string();
    draw_panels(f, names + ": shear rate at the last output time", {h, g});
    written.push_back(f);
  }

  // 6. the frozen layer (thermal runs): the skin along the mold at whole times, each station over time
  if (n > 0 && results[0].thermal && !results[0].thermal->stations.empty()) {
    const auto& th = *results[0].thermal;
    const RunData& d = runs[0];
    double t_max = 0, d_max = 1e-3;
    for (const auto& st : th.stations)
      for (std::size_t k = 0; k < st.t.size(); ++k) {
        t_max = std::max(t_max, st.t[k]);
        for (const double v : {st.bottom[k], st.top[k]})
          if (std::isfinite(v)) d_max = std::max(d_max, v);
      }
    std::vector<double> times;  // whole times with rows, and the last
    for (const auto& t : th.stations.front().t)
      if (std::abs(t - std::round(t)) < 1e-9 || t == th.stations.front().t.back()) times.push_back(t);
    auto colour = [&](std::size_t k, std::size_t m) {
      return set_colour(1 + static_cast<int>((k * 9) / std::max<std::size_t>(1, m)));
    };
    std::vector<LegendItem> lt;
    for (std::size_t k = 0; k < times.size(); ++k)
      lt.push_back({fmt::format("t = {:g}", times[k]), colour(k, times.size()), 1});
    lt.push_back({"bottom solid, top dashed", {0.3, 0.3, 0.3}, 2});
    PanelSpec along{fmt::format("frozen thickness (θ < {:g}) along the mold, from frozen.csv's stations",
                                th.no_flow_temperature),
                    "x",
                    "thickness / H",
                    0,
                    d.info.length,
                    0,
                    1.1 * d_max,
                    nullptr,
                    lt};
    along.draw = [&, times](cairo_t* cr, const Axes& a) {
      for (std::size_t k = 0; k < times.size(); ++k)
        for (const bool bottom : {true, false}) {
          std::vector<std::array<double, 2>> pts;
          for (double x = 0; x <= d.info.length + 1e-9; x += d.info.length / 400)
            pts.push_back({x, analysis::skin_thickness(d, times[k], x, bottom)});
          polyline(cr, a, pts, colour(k, times.size()), 4, !bottom);
        }
    };
    std::vector<LegendItem> ls;
    for (std::size_t k = 0; k < th.stations.size(); ++k)
      ls.push_back({fmt::format("x = {:g}", th.stations[k].x), colour(k, th.stations.size()), 1});
    PanelSpec over{"frozen thickness at each station against t (bottom solid, top dashed)",
                   "t",
                   "thickness / H",
                   0,
                   std::max(1.0, t_max),
                   0,
                   1.1 * d_max,
                   nullptr,
                   ls};
    over.draw = [&](cairo_t* cr, const Axes& a) {
      for (std::size_t k = 0; k < th.stations.size(); ++k)
        for (const bool bottom : {true, false}) {
          std::vector<std::array<double, 2>> pts;
          const auto& st = th.stations[k];
          for (std::size_t m = 0; m < st.t.size(); ++m) {
            const double v = bottom ? st.bottom[m] : st.top[m];
            if (std::isfinite(v)) pts.push_back({st.t[m], v});
          }
          polyline(cr, a, pts, colour(k, th.stations.size()), 4, !bottom);
        }
    };
    const std::string f = (dir / "analysis_frozen_layer.png").string();
    draw_panels(f,
                fmt::format("{}: the frozen layer ({} of {} particles against it at t = {:g})",
                            runs[0].info.name, th.in_contact.size(), th.n_particles, th.contact_t),
                {along, over});
    written.push_back(f);
  }
  return written;
}

}  // namespace moldfill::figures
