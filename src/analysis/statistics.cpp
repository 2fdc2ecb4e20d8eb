#include "analysis/statistics.h"

#include <algorithm>
#include <boost/math/distributions/non_central_t.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace moldfill::analysis::stats {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double student_t_cdf(double t, double nu) {
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  return boost::math::cdf(boost::math::students_t_distribution<double>(nu), t);
}

double student_t_quantile(double q, double nu) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(nu), q);
}

Summary summarize(const std::vector<double>& x, double level) {
  Summary s;
  s.n = static_cast<int>(x.size());
  s.mean = s.sd = s.ci_low = s.ci_high = kNaN;
  if (x.empty()) return s;
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / s.n;
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  const double half = student_t_quantile(0.5 + level / 2, s.n - 1) * s.sd / std::sqrt(double(s.n));
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  return s;
}

PairedTest paired_t_test(const std::vector<double>& a, const std::vector<double>& b, double level) {
  if (a.size() != b.size()) throw std::invalid_argument("paired_t_test: samples of different sizes");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const Summary s = summarize(d, level);
  PairedTest r;
  r.n = s.n;
  r.mean_difference = s.mean;
  r.sd_difference = s.sd;
  r.ci_low = s.ci_low;
  r.ci_high = s.ci_high;
  r.t = r.p = kNaN;
  if (s.n < 2) return r;
  const double se = s.sd / std::sqrt(double(s.n));
  r.t = s.mean / se;  // ±inf or NaN for sd = 0
  double scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) scale = std::max({scale, std::abs(a[i]), std::abs(b[i])});
  r.testable = s.sd > kRoundingSpread * scale && std::isfinite(r.t);
  if (r.testable) r.p = 2 * student_t_cdf(-std::abs(r.t), s.n - 1);
  return r;
}

PairedTest one_sample_t_test(const std::vector<double>& x, double mu, double level) {
  return paired_t_test(x, std::vector<double>(x.size(), mu), level);
}

double t_test_power(double effect, int n, double alpha) {
  if (n < 2 || std::isnan(effect)) return kNaN;
  const double nu = n - 1;
  const double tc = student_t_quantile(1 - alpha / 2, nu);
  if (effect == 0) return alpha;
  const double lambda = std::abs(effect) * std::sqrt(double(n));
  try {
    const boost::math::non_central_t_distribution<double> t(nu, lambda);
    return boost::math::cdf(boost::math::complement(t, tc)) + boost::math::cdf(t, -tc);
  } catch (const std::exception&) {
    // Boost's series cannot take a noncentrality past ~65 536 (it truncates lambda^2 / 2 to an
    // int). There P(T <= tc) = P(Z + lambda <= tc S), S = sqrt(chi2_nu / nu), is below
    // P(S >= lambda / (2 tc)) + P(Z <= -lambda / 2): negligible when lambda > 80 tc.
    if (lambda > 80 * tc) return 1.0;
    return kNaN;
  }
}

int seeds_for_power(double effect, double alpha, double power, int n_max) {
  if (effect == 0 || !std::isfinite(effect)) return 0;
  auto enough = [&](int n) { return t_test_power(effect, n, alpha) >= power; };
  // power grows with n: double n from 2 until it is enough (so that a large effect is never
  // evaluated at a large n), then bisect; the smallest n with enough() lies in (lo, hi]
  int lo = 1, hi = 2;
  while (!enough(hi)) {
    if (hi >= n_max) return -1;
    lo = hi, hi = std::min(2 * hi, n_max);
  }
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (enough(mid) ? hi : lo) = mid;
  }
  return hi;
}

std::vector<double> holm(const std::vector<double>& p) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isnan(p[i])) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> r(p.size(), kNaN);
  const double m = static_cast<double>(idx.size());
  double running = 0;
  for (std::size_t j = 0; j < idx.size(); ++j) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(j)) * p[idx[j]]));
    r[idx[j]] = running;
  }
  return r;
}

}  // namespace moldfill::analysis::stats
