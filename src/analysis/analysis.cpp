#include "analysis/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

#include "io/vtk.h"

namespace moldfill::analysis {

namespace fs = std::filesystem;
using io::ParticleRow;
using io::RunData;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_time(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j) + 1;
    for (std::size_t k = i; k <= j; ++k) r[idx[k]] = avg;
    i = j + 1;
  }
  return r;
}

/// The output times of particles.csv in order.
std::vector<double> particle_times(const RunData& d) {
  std::vector<double> t;
  for (const auto& p : d.particles)
    if (t.empty() || !same_time(t.back(), p.t)) t.push_back(p.t);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end(), same_time), t.end());
  return t;
}

std::vector<ParticleRow> particles_at(const RunData& d, double t) {
  std::vector<ParticleRow> r;
  for (const auto& p : d.particles)
    if (same_time(p.t, t)) r.push_back(p);
  return r;
}

double wall_distance(const ParticleRow& p, double h) { return std::min(p.y, h - p.y); }

std::string wall_of(const ParticleRow& p, double h) { return p.y <= h - p.y ? "bottom" : "top"; }

nlohmann::json num_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n < 3) return kNaN;
  const auto ra = ranks(std::vector<double>(a.begin(), a.begin() + static_cast<long>(n)));
  const auto rb = ranks(std::vector<double>(b.begin(), b.begin() + static_cast<long>(n)));
  const double m = 0.5 * static_cast<double>(n + 1);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sab += (ra[i] - m) * (rb[i] - m);
    saa += (ra[i] - m) * (ra[i] - m);
    sbb += (rb[i] - m) * (rb[i] - m);
  }
  if (saa <= 0 || sbb <= 0) return kNaN;
  return sab / std::sqrt(saa * sbb);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

double disc_area_between(double yc, double r, double a, double b) {
  // area of the disc below the line y = yc + u: u sqrt(r² − u²) + r² asin(u / r) + π r² / 2
  auto below = [r](double u) {
    if (u <= -r) return 0.0;
    if (u >= r) return M_PI * r * r;
    return u * std::sqrt(r * r - u * u) + r * r * std::asin(u / r) + 0.5 * M_PI * r * r;
  };
  return std::max(0.0, below(b - yc) - below(a - yc));
}

std::vector<NearFront> first_set_near_front(const RunData& d) {
  std::vector<NearFront> r;
  const double h = d.info.height;
  for (const auto& f : d.front) {
    NearFront nf;
    nf.t = f.t;
    nf.front_x_center = f.front_x_center;
    bool any = false;
    for (const auto& p : d.particles) {
      if (!same_time(p.t, f.t)) continue;
      any = true;
      if (p.set != 1) continue;
      ++nf.n_first_set;
      if (p.x >= f.front_x_center - h) ++nf.n_near;
    }
    if (!any) continue;
    nf.fraction = nf.n_first_set ? static_cast<double>(nf.n_near) / nf.n_first_set : 0.0;
    r.push_back(nf);
  }
  return r;
}

WallOrder wall_order(const RunData& d, double t) {
  WallOrder w;
  w.t = t;
  const double h = d.info.height, dia = 2 * d.info.particle_radius;
  // particles injected within a diameter of a wall creep along it from the gate without passing
  // the front: they are not deposits of the fountain flow and are left out (counted)
  std::set<int> started_there;
  for (const auto& a : wall_arrivals(d))
    if (a.started_near_wall) started_there.insert(a.id);
  std::map<std::string, std::vector<ParticleRow>> near;
  for (const auto& p : particles_at(d, t)) {
    if (wall_distance(p, h) > dia || p.x < d.info.buffer_length) continue;
    if (started_there.count(p.id)) {
      ++w.n_started_near_wall;
      continue;
    }
    near[wall_of(p, h)].push_back(p);
  }
  std::vector<double> xs_all, sets_all;
  long concordant = 0, discordant = 0;
  for (const char* wall : {"bottom", "top"}) {
    const auto& v = near[wall];
    std::vector<double> xs, sets;
    std::map<int, std::vector<double>> by_set;
    for (const auto& p : v) {
      xs.push_back(p.x);
      sets.push_back(p.set);
      by_set[p.set].push_back(p.x);
    }
    for (std::size_t i = 0; i < v.size(); ++i)
      for (std::size_t j = i + 1; j < v.size(); ++j) {
        if (v[i].set == v[j].set || v[i].x == v[j].x) continue;
        // chronological from the gate outwards: the older (smaller) set nearer the gate (smaller x)
        ((v[i].set < v[j].set) == (v[i].x < v[j].x) ? concordant : discordant) += 1;
      }
    xs_all.insert(xs_all.end(), xs.begin(), xs.end());
    sets_all.insert(sets_all.end(), sets.begin(), sets.end());
    const double rho = spearman(xs, sets);
    if (std::string(wall) == "bottom") {
      w.n_bottom = static_cast<int>(v.size());
      w.rank_corr_bottom = rho;
    } else {
      w.n_top = static_cast<int>(v.size());
      w.rank_corr_top = rho;
    }
    for (const auto& [set, x] : by_set) {
      WallBand b;
      b.set = set;
      b.wall = wall;
      b.n = static_cast<int>(x.size());
      b.x_min = *std::min_element(x.begin(), x.end());
      b.x_max = *std::max_element(x.begin(), x.end());
      b.x_p10 = quantile(x, 0.1);
      b.x_median = quantile(x, 0.5);
      b.x_p90 = quantile(x, 0.9);
      w.bands.push_back(b);
    }
  }
  w.rank_corr_both = spearman(xs_all, sets_all);
  w.discordant_pairs = concordant + discordant > 0
                           ? static_cast<double>(discordant) / static_cast<double>(concordant + discordant)
                           : kNaN;
  return w;
}

CoreOrder newer_in_core(const RunData& d, double t, double slice_width) {
  CoreOrder c;
  c.t = t;
  const auto ps = particles_at(d, t);
  if (ps.empty() || !(slice_width > 0)) return c;
  double x_lo = ps.front().x, x_hi = ps.front().x;
  for (const auto& p : ps) x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
  const double start = std::floor(x_lo / slice_width) * slice_width;
  double weighted = 0;
  int weight = 0;
  for (double x0 = start; x0 <= x_hi; x0 += slice_width) {
    CoreSlice s;
    s.x0 = x0;
    s.x1 = x0 + slice_width;
    std::vector<double> dist, sets;
    for (const auto& p : ps)
      if (p.x >= s.x0 && p.x < s.x1) {
        dist.push_back(std::abs(p.y - 0.5 * d.info.height));
        sets.push_back(p.set);
      }
    s.n = static_cast<int>(dist.size());
    s.rank_corr = s.n >= 5 ? spearman(dist, sets) : kNaN;
    if (std::isfinite(s.rank_corr)) {
      weighted += s.n * s.rank_corr;
      weight += s.n;
      ++c.n_slices_used;
      if (s.rank_corr < 0) ++c.n_slices_negative;
    }
    c.slices.push_back(s);
  }
  c.mean_rank_corr = weight > 0 ? weighted / weight : kNaN;
  return c;
}

Profile concentration_profile(const RunData& d, double t, double x, double window, int bins) {
  Profile pr;
  pr.x = x;
  pr.window = window;
  const double h = d.info.height, r = d.info.particle_radius, dy = h / bins;
  pr.y.resize(bins);
  pr.area_fraction.assign(bins, 0.0);
  for (int k = 0; k < bins; ++k) pr.y[k] = (k + 0.5) * dy;
  for (const auto& p : particles_at(d, t)) {
    if (std::abs(p.x - x) > 0.5 * window) continue;
    ++pr.n_particles;
    for (int k = 0; k < bins; ++k) pr.area_fraction[k] += disc_area_between(p.y, r, k * dy, (k + 1) * dy);
  }
  for (auto& a : pr.area_fraction) a /= window * dy;
  return pr;
}

std::vector<Arrival> wall_arrivals(const RunData& d) {
  const double h = d.info.height, dia = 2 * d.info.particle_radius;
  std::map<int, Arrival> first;  // id → the particle's first row (t_first) and, once near, the arrival
  std::map<int, bool> arrived;
  std::vector<ParticleRow> rows = d.particles;
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ParticleRow& a, const ParticleRow& b) { return a.t < b.t; });
  std::vector<Arrival> out;
  for (const auto& p : rows) {
    auto it = first.find(p.id);
    if (it == first.end()) {
      Arrival a;
      a.id = p.id;
      a.set = p.set;
      a.t_first = p.t;
      it = first.emplace(p.id, a).first;
    }
    if (arrived[p.id] || wall_distance(p, h) > dia) continue;
    arrived[p.id] = true;
    Arrival a = it->second;
    a.t = p.t;
    a.x = p.x;
    a.y = p.y;
    a.wall = wall_of(p, h);
    a.started_near_wall = same_time(p.t, a.t_first);
    out.push_back(a);
  }
  std::stable_sort(out.begin(), out.end(), [](const Arrival& a, const Arrival& b) {
    return a.t < b.t || (a.t == b.t && a.id < b.id);
  });
  return out;
}

double lattice_value(const io::FieldSnapshot& s, const std::vector<double>& f, double x, double y) {
  const double dx = s.length / (s.n_cols - 1), dy = s.height / (s.n_rows - 1);
  const double gx = std::clamp(x / dx, 0.0, s.n_cols - 1.0), gy = std::clamp(y / dy, 0.0, s.n_rows - 1.0);
  const int i = std::min(static_cast<int>(gx), s.n_cols - 2),
            j = std::min(static_cast<int>(gy), s.n_rows - 2);
  const double a = gx - i, b = gy - j;
  auto at = [&](int I, int J) { return f[static_cast<std::size_t>(I + s.n_cols * J)]; };
  return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
         a * b * at(i + 1, j + 1);
}

namespace {

/// True when the lattice point (x, y) lies in the analysed fluid: φ ≥ 0.5, past the buffer zone,
/// outside every particle.
struct FluidMask {
  const io::FieldSnapshot& s;
  double buffer;
  std::vector<char> inside_particle;
  FluidMask(const io::FieldSnapshot& snap, const io::FigureRunInfo& info)
      : s(snap), buffer(info.buffer_length) {
    inside_particle.assign(static_cast<std::size_t>(s.n_points()), 0);
    const double dx = s.length / (s.n_cols - 1), dy = s.height / (s.n_rows - 1);
    for (const auto& p : s.particles) {
      const int i0 = std::max(0, static_cast<int>(std::floor((p.x - p.r) / dx))),
                i1 = std::min(s.n_cols - 1, static_cast<int>(std::ceil((p.x + p.r) / dx)));
      const int j0 = std::max(0, static_cast<int>(std::floor((p.y - p.r) / dy))),
                j1 = std::min(s.n_rows - 1, static_cast<int>(std::ceil((p.y + p.r) / dy)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          if (std::hypot(i * dx - p.x, j * dy - p.y) <= p.r)
            inside_particle[static_cast<std::size_t>(i + s.n_cols * j)] = 1;
    }
  }
  bool fluid(int k) const {
    const double dx = s.length / (s.n_cols - 1);
    return s.phi[static_cast<std::size_t>(k)] >= 0.5 && (k % s.n_cols) * dx >= buffer - 1e-12 &&
           !inside_particle[static_cast<std::size_t>(k)];
  }
};

}  // namespace

ShearStats shear_stats(const io::FieldSnapshot& s, const io::FigureRunInfo& info) {
  ShearStats st;
  st.t = s.t;
  const FluidMask mask(s, info);
  std::vector<double> g;
  for (int k = 0; k < s.n_points(); ++k)
    if (mask.fluid(k)) g.push_back(s.shear_rate[static_cast<std::size_t>(k)]);
  st.n_points = static_cast<int>(g.size());
  if (g.empty()) return st;
  st.mean = std::accumulate(g.begin(), g.end(), 0.0) / g.size();
  st.p10 = quantile(g, 0.1);
  st.p50 = quantile(g, 0.5);
  st.p90 = quantile(g, 0.9);
  st.p99 = quantile(g, 0.99);
  st.max = *std::max_element(g.begin(), g.end());
  // histogram of log10 γ̇ in 0.1-decade bins from 1e-3 to 1e2 (values outside go to the end bins)
  constexpr double lo = -3, hi = 2, w = 0.1;
  const int nb = static_cast<int>(std::lround((hi - lo) / w));
  for (int b = 0; b <= nb; ++b) st.log10_edges.push_back(lo + b * w);
  st.fraction.assign(nb, 0.0);
  for (const double v : g) {
    const double l = std::log10(std::max(v, 1e-300));
    const int b = std::clamp(static_cast<int>(std::floor((l - lo) / w)), 0, nb - 1);
    st.fraction[b] += 1.0 / g.size();
  }
  return st;
}

RingMaxima shear_maxima_around_particles(const io::FieldSnapshot& s, const io::FigureRunInfo& info,
                                         double median, bool low_shear) {
  RingMaxima rm;
  if (s.particles.empty()) return rm;
  constexpr int n = 72, kRingModes = 4;
  double sum_dist = 0;
  int within = 0;
  for (const auto& p : s.particles) {
    const double r = p.r;
    rm.ring_radius = 1.5 * r;
    if (p.y < 3 * r || p.y > s.height - 3 * r || p.x < info.buffer_length + 3 * r || p.x > s.length - 3 * r)
      continue;
    // the whole 3R ring in the fluid, its mean below the median: a low-shear region
    bool in_fluid = true;
    double bg = 0;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n, x = p.x + 3 * r * std::cos(a), y = p.y + 3 * r * std::sin(a);
      in_fluid = in_fluid && lattice_value(s, s.phi, x, y) >= 0.5;
      bg += lattice_value(s, s.shear_rate, x, y) / n;
    }
    if (!in_fluid || (bg < median) != low_shear) continue;
    std::array<double, n> g{};
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      g[k] = lattice_value(s, s.shear_rate, p.x + rm.ring_radius * std::cos(a),
                           p.y + rm.ring_radius * std::sin(a));
    }
    ++rm.n_particles_used;
    // low-pass to the Fourier modes 0..4 (the lattice spacing is R/2: the raw ring samples carry
    // interpolation ripple that would give spurious maxima); at most four maxima remain
    std::array<double, n> sm{};
    for (int m = 0; m <= kRingModes; ++m) {
      double a = 0, b = 0;
      for (int k = 0; k < n; ++k) {
        a += g[k] * std::cos(2 * M_PI * m * k / n);
        b += g[k] * std::sin(2 * M_PI * m * k / n);
      }
      const double w = (m == 0 ? 1.0 : 2.0) / n;
      for (int k = 0; k < n; ++k)
        sm[k] += w * (a * std::cos(2 * M_PI * m * k / n) + b * std::sin(2 * M_PI * m * k / n));
    }
    g = sm;
    for (int k = 0; k < n; ++k) {
      const double prev = g[(k + n - 1) % n], next = g[(k + 1) % n];
      if (!(g[k] > prev && g[k] >= next)) continue;
      const double deg = 360.0 * k / n;
      rm.angles.push_back(deg);
      // distance to the nearest of 45, 135, 225, 315 degrees
      const double m = std::fmod(deg, 90.0);
      const double dist = std::abs(m - 45.0);
      sum_dist += dist;
      if (dist <= 15.0 + 1e-9) ++within;
    }
  }
  rm.n_maxima = static_cast<int>(rm.angles.size());
  if (rm.n_maxima > 0) {
    rm.mean_distance_to_diagonal = sum_dist / rm.n_maxima;
    rm.fraction_within_15 = static_cast<double>(within) / rm.n_maxima;
  }
  return rm;
}

namespace {

double resolve_time(const std::vector<double>& times, std::optional<double> at) {
  if (times.empty())
    throw std::invalid_argument("analyze: the run has no particles (particles.csv is empty)");
  if (!at) return times.back();
  for (const double t : times)
    if (same_time(t, *at)) return t;
  throw std::invalid_argument(
      fmt::format("analyze: --at {}: no output at that time; particles.csv has output "
                  "times {} … {} (every {})",
                  *at, times.front(), times.back(), times.size() > 1 ? times[1] - times[0] : 0.0));
}

}  // namespace

nlohmann::json analyze(const RunData& d, const Options& opt) {
  using nlohmann::json;
  const auto times = particle_times(d);
  json j;
  j["case_name"] = d.info.name;
  j["label"] = d.info.label;
  j["has_particles"] = !times.empty();
  j["particle_radius"] = d.info.particle_radius;
  j["definitions"] = {
      {"near_front", "first-set particle with x >= front_x_center(t) - H"},
      {"near_wall",
       "particle centre within one diameter (2R) of the wall (wall order: past the buffer zone, x >= d)"},
      {"wall_order",
       "Spearman rank correlation of x against set number over near-wall particles "
       "(-1: older sets further from the gate)"},
      {"band", "x from the 10th to the 90th percentile of one set's near-wall particles"},
      {"newer_in_core",
       "Spearman correlation of |y - H/2| against set number per cross-section, "
       "count-weighted mean (negative: newer sets nearer the centre line)"},
      {"shear_rate", "nodal shear rate over fluid (phi >= 0.5), outside particles, x >= buffer length"},
      {"maxima_angles",
       "local maxima of the shear rate on the ring r = 1.5R around particles in low-shear "
       "regions (mean on r = 3R below the fluid median), degrees from +x"}};

  if (!times.empty()) {  // the particle findings (a run without particles has only its shear rate)
    const double t = resolve_time(times, opt.at);
    j["analysis_time"] = t;
    j["last_output_time"] = times.back();
    // first set near the front
    const auto nf = first_set_near_front(d);
    json nfj = json::array();
    for (const double ft : opt.front_times) {
      json e = {{"t", ft}};
      const auto it =
          std::find_if(nf.begin(), nf.end(), [&](const NearFront& n) { return same_time(n.t, ft); });
      if (it == nf.end()) {
        e["reached"] = false;
      } else {
        e["reached"] = true;
        e["front_x_center"] = it->front_x_center;
        e["n_first_set"] = it->n_first_set;
        e["n_near_front"] = it->n_near;
        e["fraction"] = it->fraction;
      }
      nfj.push_back(e);
    }
    json series = json::array();
    for (const auto& n : nf) series.push_back({n.t, n.n_near, n.n_first_set});
    j["first_set_near_front"] = {{"at", nfj}, {"series_t_near_total", series}};

    // wall order
    const WallOrder w = wall_order(d, t);
    json bands = json::array();
    std::map<std::string, std::vector<double>> widths;
    for (const auto& b : w.bands) {
      bands.push_back({{"set", b.set},
                       {"wall", b.wall},
                       {"n", b.n},
                       {"x_min", b.x_min},
                       {"x_p10", b.x_p10},
                       {"x_median", b.x_median},
                       {"x_p90", b.x_p90},
                       {"x_max", b.x_max},
                       {"width", b.width()}});
      if (b.n >= 3) widths[b.wall].push_back(b.width());
    }
    auto mean = [](const std::vector<double>& v) {
      return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    };
    j["wall_order"] = {{"t", t},
                       {"n_near_wall", {{"bottom", w.n_bottom}, {"top", w.n_top}}},
                       {"rank_correlation",
                        {{"bottom", num_or_null(w.rank_corr_bottom)},
                         {"top", num_or_null(w.rank_corr_top)},
                         {"both", num_or_null(w.rank_corr_both)}}},
                       {"discordant_pair_fraction", num_or_null(w.discordant_pairs)},
                       {"n_left_out_started_near_wall", w.n_started_near_wall},
                       {"mean_band_width",
                        {{"bottom", num_or_null(mean(widths["bottom"]))},
                         {"top", num_or_null(mean(widths["top"]))},
                         {"note", "sets with at least 3 near-wall particles"}}},
                       {"bands", bands}};

    // newer in the core
    const CoreOrder c = newer_in_core(d, t, opt.slice_width);
    json slices = json::array();
    for (const auto& s : c.slices)
      slices.push_back(
          {{"x0", s.x0}, {"x1", s.x1}, {"n", s.n}, {"rank_correlation", num_or_null(s.rank_corr)}});
    j["newer_in_core"] = {{"t", t},
                          {"slice_width", opt.slice_width},
                          {"mean_rank_correlation", num_or_null(c.mean_rank_corr)},
                          {"n_slices_used", c.n_slices_used},
                          {"n_slices_negative", c.n_slices_negative},
                          {"slices", slices}};

    // concentration profiles
    std::vector<double> xs = opt.profile_x;
    if (xs.empty()) {
      double front = d.info.length;
      for (const auto& f : d.front)
        if (same_time(f.t, t)) front = f.front_x_wall;
      for (const double x : {2.0, 4.0, 6.0, 8.0})
        if (x + 0.5 * opt.profile_window <= front) xs.push_back(x);
    }
    json profiles = json::array();
    for (const double x : xs) {
      const Profile p = concentration_profile(d, t, x, opt.profile_window, opt.profile_bins);
      profiles.push_back({{"x", p.x},
                          {"window", p.window},
                          {"n_particles", p.n_particles},
                          {"y", p.y},
                          {"area_fraction", p.area_fraction}});
    }
    j["concentration_profiles"] = {{"t", t}, {"profiles", profiles}};

    // wall arrivals up to the analysis time (the events file has them all)
    std::vector<Arrival> arr = wall_arrivals(d);
    arr.erase(std::remove_if(arr.begin(), arr.end(), [&](const Arrival& a) { return a.t > t + 1e-9; }),
              arr.end());
    std::map<int, std::vector<const Arrival*>> by_set;
    std::map<int, std::set<int>> ids_of_set;
    for (const auto& p : d.particles)
      if (p.t <= t + 1e-9) ids_of_set[p.set].insert(p.id);
    for (const auto& a : arr)
      if (!a.started_near_wall) by_set[a.set].push_back(&a);
    json per_set = json::array();
    for (const auto& [set, ids] : ids_of_set) {
      std::vector<double> ta, xa;
      for (const auto* a : by_set[set]) ta.push_back(a->t - a->t_first), xa.push_back(a->x);
      int started = 0;
      for (const auto& a : arr) started += a.set == set && a.started_near_wall;
      per_set.push_back({{"set", set},
                         {"n_particles", ids.size()},
                         {"n_arrived", ta.size()},
                         {"n_started_near_wall", started},
                         {"median_time_after_injection", num_or_null(quantile(ta, 0.5))},
                         {"first_time_after_injection", num_or_null(quantile(ta, 0.0))},
                         {"median_x", num_or_null(quantile(xa, 0.5))}});
    }
    j["wall_arrivals"] = {
        {"up_to_t", t}, {"n_events", arr.size()}, {"per_set", per_set}, {"events_file", "wall_arrivals.csv"}};
  }

  // shear rate
  if (d.last && d.last->n_cols >= 2 && d.last->n_rows >= 2) {
    const ShearStats st = shear_stats(*d.last, d.info);
    auto maxima_json = [&](bool low) {
      const RingMaxima rm = shear_maxima_around_particles(*d.last, d.info, st.p50, low);
      std::vector<double> hist(36, 0.0);
      for (const double a : rm.angles) hist[static_cast<std::size_t>(std::min(35.0, a / 10.0))] += 1;
      return json{
          {"selection", low ? "3R-ring mean below the fluid median" : "3R-ring mean at or above the median"},
          {"n_particles_used", rm.n_particles_used},
          {"n_maxima", rm.n_maxima},
          {"ring_radius", rm.ring_radius},
          {"mean_distance_to_diagonal_deg", rm.n_maxima ? json(rm.mean_distance_to_diagonal) : json()},
          {"fraction_within_15deg_of_diagonal", rm.n_maxima ? json(rm.fraction_within_15) : json()},
          {"uniform_expectation", {{"mean_distance_deg", 22.5}, {"fraction_within_15deg", 1.0 / 3.0}}},
          {"angle_histogram_10deg", hist}};
    };
    j["shear_rate"] = {{"t", st.t},
                       {"n_points", st.n_points},
                       {"mean", st.mean},
                       {"p10", st.p10},
                       {"p50", st.p50},
                       {"p90", st.p90},
                       {"p99", st.p99},
                       {"max", st.max},
                       {"histogram", {{"log10_edges", st.log10_edges}, {"fraction", st.fraction}}},
                       {"maxima_around_particles", maxima_json(true)},
                       {"maxima_around_particles_high_shear", maxima_json(false)}};
  }
  return j;
}

namespace {

void write_arrivals_csv(const std::string& path, const std::vector<Arrival>& arr) {
  std::string text = "id,set,t_first,t,x,y,wall,started_near_wall\n";
  for (const auto& a : arr)
    text += fmt::format("{},{},{},{},{:.10g},{:.10g},{},{}\n", a.id, a.set, a.t_first, a.t, a.x, a.y, a.wall,
                        a.started_near_wall ? 1 : 0);
  io::write_file_atomically(path, text);
}

std::string fmt_num(const nlohmann::json& v, const char* spec = "{:.3g}") {
  return v.is_number() ? fmt::format(fmt::runtime(spec), v.get<double>()) : std::string("n/a");
}

void print_headline(const nlohmann::json& j) {
  if (!j["has_particles"].get<bool>()) {
    std::printf("%s (no particles)\n", j["label"].get<std::string>().c_str());
  } else {
    std::printf("%s (analysis at t = %g)\n", j["label"].get<std::string>().c_str(),
                j["analysis_time"].get<double>());
    for (const auto& e : j["first_set_near_front"]["at"]) {
      if (e["reached"].get<bool>())
        std::printf("  first set within H behind the front at t = %g: %d of %d\n", e["t"].get<double>(),
                    e["n_near_front"].get<int>(), e["n_first_set"].get<int>());
    }
    const auto& w = j["wall_order"];
    std::printf(
        "  wall order (rank corr. of x with set; +1 = chronological from the gate): bottom %s, top %s, both "
        "%s; "
        "mean band width bottom %s, top %s\n",
        fmt_num(w["rank_correlation"]["bottom"]).c_str(), fmt_num(w["rank_correlation"]["top"]).c_str(),
        fmt_num(w["rank_correlation"]["both"]).c_str(), fmt_num(w["mean_band_width"]["bottom"]).c_str(),
        fmt_num(w["mean_band_width"]["top"]).c_str());
    std::printf("  newer in the core (rank corr. of |y - H/2| with set): %s over %d sections (%d negative)\n",
                fmt_num(j["newer_in_core"]["mean_rank_correlation"]).c_str(),
                j["newer_in_core"]["n_slices_used"].get<int>(),
                j["newer_in_core"]["n_slices_negative"].get<int>());
  }
  if (j.contains("shear_rate")) {
    const auto& s = j["shear_rate"];
    std::printf("  shear rate at t = %g: mean %s, median %s, p99 %s\n", s["t"].get<double>(),
                fmt_num(s["mean"]).c_str(), fmt_num(s["p50"]).c_str(), fmt_num(s["p99"]).c_str());
    if (j["has_particles"].get<bool>()) {
      const auto& m = s["maxima_around_particles"];
      const auto& mh = s["maxima_around_particles_high_shear"];
      std::printf(
          "  gamma-dot maxima on r = 1.5R, mean distance to +-45/+-135 deg (uniform 22.5): low-shear "
          "regions %s deg (%d maxima, %d particles), sheared regions %s deg (%d maxima, %d particles)\n",
          fmt_num(m["mean_distance_to_diagonal_deg"]).c_str(), m["n_maxima"].get<int>(),
          m["n_particles_used"].get<int>(), fmt_num(mh["mean_distance_to_diagonal_deg"]).c_str(),
          mh["n_maxima"].get<int>(), mh["n_particles_used"].get<int>());
    }
  }
}

}  // namespace

int analyze_command(const std::string& outdir, const std::optional<std::string>& compare,
                    const Options& opt) {
  std::vector<RunData> runs;
  runs.push_back(io::load_run(outdir));
  if (compare) runs.push_back(io::load_run(*compare));
  std::vector<nlohmann::json> results;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k == 0 && runs[k].particles.empty())
      throw std::invalid_argument("analyze: '" + (k ? *compare : outdir) +
                                  "' has no particles (particles.csv missing or empty): the analysis is of "
                                  "particle-laden filling runs (a neat run can be the --compare run)");
    Options o = opt;
    if (k > 0 && opt.at) {
      // the other run may end earlier: analyse it at the same time if it has that output
      const auto times = particle_times(runs[k]);
      if (std::none_of(times.begin(), times.end(), [&](double t) { return same_time(t, *opt.at); }))
        o.at.reset();
    }
    if (k > 0 && opt.profile_x.empty()) {
      // the same cross-sections in both runs
      for (const auto& p : results[0]["concentration_profiles"]["profiles"]) o.profile_x.push_back(p["x"]);
    }
    results.push_back(analyze(runs[k], o));
  }
  nlohmann::json out = results[0];
  out["run"] = outdir;
  if (compare) {
    nlohmann::json c = results[1];
    c["run"] = *compare;
    out["compare"] = c;
    if (results[0].contains("shear_rate") && results[1].contains("shear_rate")) {
      const double a = results[0]["shear_rate"]["mean"], b = results[1]["shear_rate"]["mean"];
      const double ma = results[0]["shear_rate"]["p50"], mb = results[1]["shear_rate"]["p50"];
      out["shear_rate_ratio_to_compare"] = {{"mean", b > 0 ? nlohmann::json(a / b) : nlohmann::json()},
                                            {"median", mb > 0 ? nlohmann::json(ma / mb) : nlohmann::json()}};
    }
  }
  const fs::path dir(opt.write_to.empty() ? outdir : opt.write_to);
  fs::create_directories(dir);
  io::write_file_atomically((dir / "analysis.json").string(), out.dump(2) + "\n");
  write_arrivals_csv((dir / "wall_arrivals.csv").string(), wall_arrivals(runs[0]));
  std::vector<std::string> written = {(dir / "analysis.json").string(), (dir / "wall_arrivals.csv").string()};
  const auto figs = draw_analysis_figures((dir / "figures").string(), runs, results);
  written.insert(written.end(), figs.begin(), figs.end());
  for (const auto& r : results) print_headline(r);
  if (out.contains("shear_rate_ratio_to_compare") && out["shear_rate_ratio_to_compare"]["mean"].is_number())
    std::printf("  shear rate mean / compare's: %.3g\n",
                out["shear_rate_ratio_to_compare"]["mean"].get<double>());
  for (const auto& w : written) std::printf("%s\n", w.c_str());
  return 0;
}

}  // namespace moldfill::analysis
