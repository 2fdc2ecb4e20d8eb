// The threshold-free measures of analyze (measures.h).
#include "analysis/measures.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "analysis/analysis.h"
#include "particles/wall_contacts.h"

namespace moldfill::analysis {

using rundata::ParticleRow;
using rundata::RunData;
using rundata::same_time;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_of(const std::vector<double>& v) {
  return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// The injection time of a set: set s ≥ 1 at (s − 1) × interval, set 0 (listed, random) at 0.
double injection_time(const RunData& d, int set) {
  return set >= 1 && d.info.injection_interval ? (set - 1) * *d.info.injection_interval : 0.0;
}

/// One first event of a particle at a wall and level.
struct Event {
  int id, set;
  std::string wall, level;
  double t, x, y;
};

/// The first events from particles.csv at the output times, by the rule of wall_contacts.csv.
std::vector<Event> events_at_output_times(const RunData& d) {
  const double h = d.info.height, R = d.info.particle_radius, c = d.info.contact_fraction;
  std::vector<ParticleRow> rows = d.particles;
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ParticleRow& a, const ParticleRow& b) { return a.t < b.t; });
  std::set<std::tuple<int, std::string, std::string>> seen;
  std::vector<Event> out;
  using particles::ContactLevel, particles::Wall;
  for (const auto& p : rows)
    for (const Wall w : {Wall::bottom, Wall::top}) {
      const double gap = particles::wall_gap(w, p.y, R, h);
      for (const ContactLevel l : {ContactLevel::contact, ContactLevel::near}) {
        const char *wall = particles::wall_name(w), *level = particles::contact_level_name(l);
        if (particles::at_level(l, gap, R, c) && seen.insert({p.id, wall, level}).second)
          out.push_back({p.id, p.set, wall, level, p.t, p.x, p.y});
      }
    }
  return out;
}

std::vector<Event> events_of(const RunData& d) {
  if (!d.wall_contacts) return events_at_output_times(d);
  std::vector<Event> out;
  for (const auto& r : *d.wall_contacts) out.push_back({r.id, r.set, r.wall, r.level, r.t, r.x, r.y});
  return out;
}

/// The output times of particles.csv up to t.
std::vector<double> output_times(const RunData& d, double t) {
  std::vector<double> r;
  for (const auto& p : d.particles)
    if (p.t <= t + 1e-9 && (r.empty() || !same_time(r.back(), p.t))) r.push_back(p.t);
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end(), same_time), r.end());
  return r;
}

DepositOverlap overlap_of(const std::string& name, const std::map<int, std::vector<double>>& x_by_set) {
  DepositOverlap o;
  o.deposits = name;
  std::vector<double> ps;
  for (auto it = x_by_set.begin(); it != x_by_set.end(); ++it) {
    const auto next = x_by_set.find(it->first + 1);
    if (next == x_by_set.end()) continue;
    SetPairOverlap p;
    p.set = it->first;
    p.n = static_cast<int>(it->second.size());
    p.n_next = static_cast<int>(next->second.size());
    p.p_downstream = prob_greater(it->second, next->second);
    if (std::isfinite(p.p_downstream)) ps.push_back(p.p_downstream);
    o.pairs.push_back(p);
  }
  o.mean_p_downstream = mean_of(ps);
  return o;
}

double circular_distance_to_diagonal(double deg) {
  return std::abs(std::fmod(std::fmod(deg, 90.0) + 90.0, 90.0) - 45.0);
}

}  // namespace

double prob_greater(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return kNaN;
  double s = 0;
  for (const double x : a)
    for (const double y : b) s += x > y ? 1.0 : (x == y ? 0.5 : 0.0);
  return s / (static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

double chance_within_of_diagonal(double step, double window) {
  if (!(step > 0)) return std::clamp(window / 45.0, 0.0, 1.0);
  // the sample angles in one period [0, 90): k step, k = 0 … n − 1
  const int n = static_cast<int>(std::lround(90.0 / step));
  int within = 0;
  for (int k = 0; k < n; ++k) within += circular_distance_to_diagonal(k * step) <= window + 1e-9;
  return static_cast<double>(within) / n;
}

double chance_mean_distance_to_diagonal(double step) {
  if (!(step > 0)) return 22.5;
  const int n = static_cast<int>(std::lround(90.0 / step));
  double s = 0;
  for (int k = 0; k < n; ++k) s += circular_distance_to_diagonal(k * step);
  return s / n;
}

FourthMode fourth_mode(std::span<const double> g) {
  const std::size_t n = g.size();
  FourthMode m;
  if (n < 9) return m;
  // the background a + b cos θ + c sin θ by least squares (the normal equations of the three
  // functions on the ring; on equally spaced samples they are the mean and the first mode)
  double A[3][3] = {}, r[3] = {};
  for (std::size_t k = 0; k < n; ++k) {
    const double th = 2 * M_PI * static_cast<double>(k) / static_cast<double>(n);
    const double f[3] = {1.0, std::cos(th), std::sin(th)};
    for (int i = 0; i < 3; ++i) {
      r[i] += f[i] * g[k];
      for (int j = 0; j < 3; ++j) A[i][j] += f[i] * f[j];
    }
  }
  // Gaussian elimination (the matrix is symmetric positive definite)
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const double f = A[j][i] / A[i][i];
      for (int k = i; k < 3; ++k) A[j][k] -= f * A[i][k];
      r[j] -= f * r[i];
    }
  double c[3];
  for (int i = 2; i >= 0; --i) {
    c[i] = r[i];
    for (int j = i + 1; j < 3; ++j) c[i] -= A[i][j] * c[j];
    c[i] /= A[i][i];
  }
  std::complex<double> z = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double th = 2 * M_PI * static_cast<double>(k) / static_cast<double>(n);
    const double resid = g[k] - (c[0] + c[1] * std::cos(th) + c[2] * std::sin(th));
    z += resid * std::polar(1.0, 4 * th);
  }
  z *= 2.0 / static_cast<double>(n);  // g ≈ A cos 4(θ − θ0): (2/n) ∑ g e^{4iθ} = A e^{4iθ0}
  m.amplitude = std::abs(z);
  double deg = std::arg(z) * 180 / M_PI / 4;  // in (−45, 45]
  if (deg < 0) deg += 90;
  m.phase_deg = deg >= 90 ? deg - 90 : deg;
  return m;
}

RingPhase ring_phase(const std::vector<std::vector<double>>& rings) {
  RingPhase p;
  p.n_particles = static_cast<int>(rings.size());
  p.chance_fraction_within_15 = chance_within_of_diagonal(0, 15);
  p.chance_mean_distance = chance_mean_distance_to_diagonal(0);
  if (rings.empty()) {
    p.mean_distance_to_diagonal = p.fraction_within_15 = p.mean_mode_phase = kNaN;
    p.mean_mode_distance_to_diagonal = p.resultant_length = p.rayleigh_p = p.mean_relative_amplitude = kNaN;
    return p;
  }
  std::vector<double> dist, rel;
  std::complex<double> unit = 0, weighted = 0;
  int within = 0;
  for (const auto& g : rings) {
    const FourthMode m = fourth_mode(g);
    const double d = circular_distance_to_diagonal(m.phase_deg);
    dist.push_back(d);
    within += d <= 15 + 1e-9;
    const double mean = std::accumulate(g.begin(), g.end(), 0.0) / static_cast<double>(g.size());
    rel.push_back(mean > 0 ? m.amplitude / mean : kNaN);
    const std::complex<double> e = std::polar(1.0, 4 * m.phase_deg * M_PI / 180);
    unit += e;
    weighted += m.amplitude * e;
  }
  const double n = static_cast<double>(rings.size());
  p.mean_distance_to_diagonal = mean_of(dist);
  p.fraction_within_15 = within / n;
  double deg = std::arg(weighted) * 180 / M_PI / 4;
  if (deg < 0) deg += 90;
  p.mean_mode_phase = deg >= 90 ? deg - 90 : deg;
  p.mean_mode_distance_to_diagonal = circular_distance_to_diagonal(p.mean_mode_phase);
  p.resultant_length = std::abs(unit) / n;
  // Rayleigh's test (Zar, Biostatistical Analysis, eq. 27.4): R = n r̄,
  // p ≈ exp(√(1 + 4n + 4(n² − R²)) − (1 + 2n))
  const double Rn = n * p.resultant_length;
  p.rayleigh_p = std::clamp(std::exp(std::sqrt(1 + 4 * n + 4 * (n * n - Rn * Rn)) - (1 + 2 * n)), 0.0, 1.0);
  std::vector<double> rel_ok;
  for (const double v : rel)
    if (std::isfinite(v)) rel_ok.push_back(v);
  p.mean_relative_amplitude = mean_of(rel_ok);
  return p;
}

Measures threshold_free_measures(const RunData& d, double t) {
  Measures m;
  const double dbuf = d.info.buffer_length;
  if (d.wall_contacts) {
    m.contacts_source = "wall_contacts.csv (every step)";
    m.contacts_resolution = d.info.dt;
  } else {
    const auto times = output_times(d, std::numeric_limits<double>::infinity());
    m.contacts_source = "particles.csv (output times)";
    m.contacts_resolution = times.size() > 1 ? times[1] - times[0] : 0.0;
    m.warnings.push_back(fmt::format(
        "the run has no wall_contacts.csv (a run of a version before it): the first wall contacts, "
        "their overlap and the cumulative arrivals are detected at the output times (every {:g}), so "
        "their t and x are known only to one output interval",
        m.contacts_resolution));
  }
  const auto events = events_of(d);
  // particles near a wall at their injection time: not deposits of the fountain flow
  std::set<int> started_near;
  for (const auto& e : events)
    if (e.level == "near" && same_time(e.t, std::max(injection_time(d, e.set), 0.0)))
      started_near.insert(e.id);
  if (!d.wall_contacts)  // at output times: near at the particle's first output (analysis.h's rule)
    for (const auto& a : wall_arrivals(d))
      if (a.started_near_wall) started_near.insert(a.id);
  std::map<int, std::set<int>> ids_of_set;
  for (const auto& p : d.particles)
    if (p.t <= t + 1e-9) ids_of_set[p.set].insert(p.id);
  const auto times = output_times(d, t);

  for (const char* level : {"contact", "near"}) {
    FirstContacts fc;
    fc.level = level;
    fc.gap_over_radius = std::string(level) == "contact" ? d.info.contact_fraction : 1.0;
    std::map<int, FirstContact> first;  // id → the earliest event of either wall past the buffer
    std::map<int, int> left_out;        // set → started near a wall
    for (const auto& e : events) {
      if (e.level != level || e.t > t + 1e-9 || e.x < dbuf) continue;
      if (started_near.count(e.id)) continue;
      const auto it = first.find(e.id);
      if (it != first.end() && it->second.t <= e.t) continue;
      first[e.id] = {e.id, e.set, e.wall, e.t, e.t - injection_time(d, e.set), e.x, e.y};
    }
    for (const int id : started_near)
      for (const auto& [set, ids] : ids_of_set)
        if (ids.count(id)) ++left_out[set];
    for (const auto& [id, f] : first) fc.events.push_back(f);
    std::stable_sort(fc.events.begin(), fc.events.end(), [](const FirstContact& a, const FirstContact& b) {
      return a.t < b.t || (a.t == b.t && a.id < b.id);
    });
    std::map<int, std::vector<double>> xs, ts;
    for (const auto& e : fc.events) xs[e.set].push_back(e.x), ts[e.set].push_back(e.t_after_injection);
    for (const auto& [set, ids] : ids_of_set) {
      FirstContactSet s;
      s.set = set;
      s.n_particles = static_cast<int>(ids.size());
      const auto& x = xs[set];
      const auto& tt = ts[set];
      s.n_events = static_cast<int>(x.size());
      s.n_left_out_started_near_wall = left_out[set];
      s.x_mean = mean_of(x);
      s.x_median = quantile(x, 0.5);
      s.x_min = quantile(x, 0.0);
      s.x_max = quantile(x, 1.0);
      s.t_mean = mean_of(tt);
      s.t_median = quantile(tt, 0.5);
      s.t_min = quantile(tt, 0.0);
      fc.per_set.push_back(s);
    }
    // cumulative arrivals at the output times
    CumulativeArrivals ca;
    ca.level = level;
    ca.t = times;
    for (const auto& [set, ids] : ids_of_set) {
      ca.sets.push_back(set);
      std::vector<int> n(times.size(), 0);
      for (std::size_t k = 0; k < times.size(); ++k)
        for (const auto& e : fc.events) n[k] += e.set == set && e.t <= times[k] + 1e-9;
      ca.n_by_set.push_back(n);
    }
    ca.n_total.assign(times.size(), 0);
    for (const auto& row : ca.n_by_set)
      for (std::size_t k = 0; k < row.size(); ++k) ca.n_total[k] += row[k];
    m.cumulative_arrivals.push_back(ca);
    std::map<int, std::vector<double>> x_by_set;
    for (const auto& e : fc.events) x_by_set[e.set].push_back(e.x);
    for (const auto& [set, ids] : ids_of_set) x_by_set[set];  // empty sets too
    m.deposit_overlap.push_back(overlap_of(std::string("first_contact_") + level, x_by_set));
    m.first_contacts.push_back(std::move(fc));
  }
  // the deposits of the wall order at t (near a wall past the buffer zone, not injected there)
  {
    const double h = d.info.height, dia = 2 * d.info.particle_radius;
    std::set<int> started_there;
    for (const auto& a : wall_arrivals(d))
      if (a.started_near_wall) started_there.insert(a.id);
    std::map<int, std::vector<double>> x_by_set;
    for (const auto& p : d.particles) {
      if (!same_time(p.t, t)) continue;
      x_by_set[p.set];
      if (std::min(p.y, h - p.y) > dia || p.x < dbuf || started_there.count(p.id)) continue;
      x_by_set[p.set].push_back(p.x);
    }
    m.deposit_overlap.insert(m.deposit_overlap.begin(), overlap_of("near_wall_at_analysis_time", x_by_set));
  }
  return m;
}

PairedDisplacement paired_displacement(const RunData& a, const RunData& b, double t) {
  PairedDisplacement pd;
  pd.t = t;
  const double h = a.info.height;
  // each particle's first row: the time and place of its injection, its slot in the pattern
  auto first_rows = [](const RunData& d) {
    std::map<int, ParticleRow> f;
    for (const auto& p : d.particles) {
      const auto it = f.find(p.id);
      if (it == f.end() || p.t < it->second.t) f[p.id] = p;
    }
    return f;
  };
  auto rows_at = [t](const RunData& d) {
    std::map<int, ParticleRow> r;
    for (const auto& p : d.particles)
      if (same_time(p.t, t)) r[p.id] = p;
    return r;
  };
  // (set, slot): the same seed draws the same injection pattern in both fluids, so a slot is named
  // by its set, time and place of injection, read back from the CSV (the same digits in both runs);
  // never by id: a skipped injection in one run shifts every later id
  using Slot = std::tuple<int, long long, long long, long long>;
  const auto slot = [](const ParticleRow& f) {
    return Slot{f.set, std::llround(f.t * 1e6), std::llround(f.x * 1e8), std::llround(f.y * 1e8)};
  };
  const auto fa = first_rows(a), fb = first_rows(b);
  const auto ra = rows_at(a), rb = rows_at(b);
  for (const auto* d : {&a, &b}) {
    if (!d->info.injection_interval) continue;
    for (const auto& [id, f] : d == &a ? fa : fb)
      pd.n_first_row_not_at_injection +=
          f.set >= 1 && !same_time(f.t, (f.set - 1) * *d->info.injection_interval);
  }
  std::map<Slot, int> slot_b;  // slot -> id in b, for the particles b has at t
  for (const auto& [id, q] : rb) slot_b[slot(fb.at(id))] = id;
  std::vector<double> dx, dy, dist, dc;
  std::map<int, std::vector<std::array<double, 4>>> by_set;
  for (const auto& [id, p] : ra) {
    const auto it = slot_b.find(slot(fa.at(id)));
    if (it == slot_b.end()) {
      ++pd.n_only_one_run;
      continue;
    }
    pd.n_id_shifted += it->second != id;
    const ParticleRow& q = rb.at(it->second);
    const double ddx = p.x - q.x, ddy = p.y - q.y;
    const double ddc = std::abs(p.y - 0.5 * h) - std::abs(q.y - 0.5 * h);
    dx.push_back(ddx), dy.push_back(ddy), dist.push_back(std::hypot(ddx, ddy)), dc.push_back(ddc);
    by_set[p.set].push_back({ddx, ddy, std::hypot(ddx, ddy), ddc});
  }
  pd.n_only_one_run += static_cast<int>(rb.size() - dx.size());  // b's particles left unpaired
  pd.n_paired = static_cast<int>(dx.size());
  pd.dx_mean = mean_of(dx);
  pd.dx_median = quantile(dx, 0.5);
  pd.dy_mean = mean_of(dy);
  pd.distance_mean = mean_of(dist);
  double ss = 0;
  for (const double v : dist) ss += v * v;
  pd.distance_rms = dist.empty() ? kNaN : std::sqrt(ss / static_cast<double>(dist.size()));
  pd.d_centre_distance_mean = mean_of(dc);
  for (const auto& [set, v] : by_set) {
    PairedSet s;
    s.set = set;
    s.n = static_cast<int>(v.size());
    for (const auto& e : v)
      s.dx_mean += e[0], s.dy_mean += e[1], s.distance_mean += e[2], s.d_centre_distance_mean += e[3];
    s.dx_mean /= s.n, s.dy_mean /= s.n, s.distance_mean /= s.n, s.d_centre_distance_mean /= s.n;
    pd.per_set.push_back(s);
  }
  return pd;
}

}  // namespace moldfill::analysis
