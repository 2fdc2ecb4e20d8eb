#include "analysis/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

namespace moldfill::analysis {

using rundata::ParticleRow;
using rundata::same_time;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
      if (p.x >= f.front_x_center - h) {
        ++nf.n_near;
        if (std::abs(p.y - 0.5 * h) < 0.25 * h) ++nf.n_near_core;
      }
    }
    if (!any) continue;
    nf.fraction = nf.n_first_set ? static_cast<double>(nf.n_near) / nf.n_first_set : 0.0;
    nf.fraction_core = nf.n_first_set ? static_cast<double>(nf.n_near_core) / nf.n_first_set : 0.0;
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
  std::map<std::string, std::vector<double>> widths;
  for (const auto& b : w.bands)
    if (b.n >= 3) widths[b.wall].push_back(b.width());
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  };
  w.mean_band_width_bottom = mean(widths["bottom"]);
  w.mean_band_width_top = mean(widths["top"]);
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

double lattice_value(const FieldSnapshot& s, const std::vector<double>& f, double x, double y) {
  const double dx = s.length / (s.n_cols - 1);
  const double gx = std::clamp(x / dx, 0.0, s.n_cols - 1.0);
  const int i = std::min(static_cast<int>(gx), s.n_cols - 2);
  const auto [j, b] = s.row_at(y);  // the true rows (graded rows too)
  const double a = gx - i;
  auto at = [&](int I, int J) { return f[static_cast<std::size_t>(I + s.n_cols * J)]; };
  return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
         a * b * at(i + 1, j + 1);
}

namespace {

/// True when the lattice point (x, y) lies in the analysed fluid: φ ≥ 0.5, past the buffer zone,
/// outside every particle.
struct FluidMask {
  const FieldSnapshot& s;
  double buffer;
  std::vector<char> inside_particle;
  FluidMask(const FieldSnapshot& snap, const RunInfo& info) : s(snap), buffer(info.buffer_length) {
    inside_particle.assign(static_cast<std::size_t>(s.n_points()), 0);
    const double dx = s.length / (s.n_cols - 1), dy = s.height / (s.n_rows - 1);
    for (const auto& p : s.particles) {
      const int i0 = std::max(0, static_cast<int>(std::floor((p.x - p.r) / dx))),
                i1 = std::min(s.n_cols - 1, static_cast<int>(std::ceil((p.x + p.r) / dx)));
      int j0 = std::max(0, static_cast<int>(std::floor((p.y - p.r) / dy))),
          j1 = std::min(s.n_rows - 1, static_cast<int>(std::ceil((p.y + p.r) / dy)));
      if (!s.ys.empty())  // graded rows: the rows around the disc by their true y
        j0 = s.row_at(p.y - p.r).first, j1 = std::min(s.n_rows - 1, s.row_at(p.y + p.r).first + 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          if (std::hypot(i * dx - p.x, s.row_y(j) - p.y) <= p.r)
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

ShearStats shear_stats(const FieldSnapshot& s, const RunInfo& info, bool area_weighted) {
  // graded rows crowd the lattice at the walls: the statistics of the area are those of the lattice
  // resampled on uniform rows
  if (area_weighted && !s.ys.empty()) return shear_stats(io::on_uniform_rows(s), info);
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

std::vector<std::vector<double>> ring_samples(const FieldSnapshot& s, const RunInfo& info, double median,
                                              bool low_shear) {
  std::vector<std::vector<double>> out;
  constexpr int n = 72;
  for (const auto& p : s.particles) {
    const double r = p.r;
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
    std::vector<double> g(n);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      g[k] = lattice_value(s, s.shear_rate, p.x + 1.5 * r * std::cos(a), p.y + 1.5 * r * std::sin(a));
    }
    out.push_back(std::move(g));
  }
  return out;
}

RingMaxima shear_maxima_around_particles(const FieldSnapshot& s, const RunInfo& info, double median,
                                         bool low_shear) {
  RingMaxima rm;
  if (s.particles.empty()) return rm;
  constexpr int n = 72, kRingModes = 4;
  double sum_dist = 0;
  int within = 0;
  rm.ring_radius = 1.5 * s.particles.back().r;
  for (const auto& ring : ring_samples(s, info, median, low_shear)) {
    std::array<double, n> g{};
    std::copy(ring.begin(), ring.end(), g.begin());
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

std::vector<double> RingMaxima::angle_histogram_10deg() const {
  std::vector<double> hist(36, 0.0);
  for (const double a : angles) hist[static_cast<std::size_t>(std::min(35.0, a / 10.0))] += 1;
  return hist;
}

ArrivalSummary summarize_arrivals(const RunData& d, const std::vector<Arrival>& events, double t) {
  std::vector<Arrival> arr = events;
  arr.erase(std::remove_if(arr.begin(), arr.end(), [&](const Arrival& a) { return a.t > t + 1e-9; }),
            arr.end());
  std::map<int, std::vector<const Arrival*>> by_set;
  std::map<int, std::set<int>> ids_of_set;
  for (const auto& p : d.particles)
    if (p.t <= t + 1e-9) ids_of_set[p.set].insert(p.id);
  for (const auto& a : arr)
    if (!a.started_near_wall) by_set[a.set].push_back(&a);
  ArrivalSummary r;
  r.up_to_t = t;
  r.n_events = static_cast<int>(arr.size());
  for (const auto& [set, ids] : ids_of_set) {
    std::vector<double> ta, xa;
    for (const auto* a : by_set[set]) ta.push_back(a->t - a->t_first), xa.push_back(a->x);
    SetArrivals s;
    s.set = set;
    s.n_particles = static_cast<int>(ids.size());
    s.n_arrived = static_cast<int>(ta.size());
    for (const auto& a : arr) s.n_started_near_wall += a.set == set && a.started_near_wall;
    s.median_time_after_injection = quantile(ta, 0.5);
    s.first_time_after_injection = quantile(ta, 0.0);
    s.median_x = quantile(xa, 0.5);
    r.per_set.push_back(s);
  }
  return r;
}

RunAnalysis analyze(const RunData& d, const Options& opt) {
  const auto times = particle_times(d);
  RunAnalysis r;
  r.case_name = d.info.name;
  r.label = d.info.label;
  r.particle_radius = d.info.particle_radius;
  r.data_warnings = d.warnings;
  if (!times.empty()) {  // the particle findings (a run without particles has only its shear rate)
    ParticleFindings pf;
    const double t = resolve_time(times, opt.at);
    pf.analysis_time = t;
    pf.last_output_time = times.back();
    // first set near the front
    pf.near_front = first_set_near_front(d);
    for (const double ft : opt.front_times) {
      NearFrontAt e{ft, std::nullopt};
      const auto it = std::find_if(pf.near_front.begin(), pf.near_front.end(),
                                   [&](const NearFront& n) { return same_time(n.t, ft); });
      if (it != pf.near_front.end()) e.value = *it;
      pf.near_front_at.push_back(e);
    }
    pf.wall_order = wall_order(d, t);
    pf.core = newer_in_core(d, t, opt.slice_width);
    pf.slice_width = opt.slice_width;

    // concentration profiles
    std::vector<double> xs = opt.profile_x;
    if (xs.empty()) {
      double front = d.info.length;
      for (const auto& f : d.front)
        if (same_time(f.t, t)) front = f.front_x_wall;
      for (const double x : {2.0, 4.0, 6.0, 8.0})
        if (x + 0.5 * opt.profile_window <= front) xs.push_back(x);
    }
    for (const double x : xs)
      pf.profiles.push_back(concentration_profile(d, t, x, opt.profile_window, opt.profile_bins));

    // wall arrivals up to the analysis time (the events file has them all)
    pf.arrivals = summarize_arrivals(d, wall_arrivals(d), t);
    r.thermal = thermal_findings(d, t);
    r.measures = threshold_free_measures(d, t);
    r.particles = std::move(pf);
  } else {
    r.thermal = thermal_findings(d, d.frozen.empty() ? 0.0 : d.frozen.back().t);
  }

  // shear rate
  if (d.last && d.last->n_cols >= 2 && d.last->n_rows >= 2) {
    ShearFindings sf;
    sf.stats = shear_stats(*d.last, d.info);
    sf.low_shear = shear_maxima_around_particles(*d.last, d.info, sf.stats.p50, true);
    sf.high_shear = shear_maxima_around_particles(*d.last, d.info, sf.stats.p50, false);
    sf.low_shear_phase = ring_phase(ring_samples(*d.last, d.info, sf.stats.p50, true));
    sf.high_shear_phase = ring_phase(ring_samples(*d.last, d.info, sf.stats.p50, false));
    r.shear = std::move(sf);
  }
  return r;
}

}  // namespace moldfill::analysis
