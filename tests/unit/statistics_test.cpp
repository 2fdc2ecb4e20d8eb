// The ensemble statistics (analysis/statistics.h) against hand-computed and tabulated values: the
// Student t quantile and CDF, mean / SD / t-interval of a small sample, the paired t-test, Holm, and
// the power of the t-test (tabulated sample sizes and a Monte Carlo estimate).
#include "analysis/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace moldfill {
namespace {

using namespace analysis::stats;

TEST(Statistics, StudentTQuantileMatchesTables) {
  // two-sided 95 % (q = 0.975), 90 % and 99 % critical values, tables to 9 decimals
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.302652730, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.776445105, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.262157163, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228138852, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272456, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.95, 5), 2.015048373, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.995, 20), 2.845339710, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.025, 9), -2.262157163, 1e-6);
}

TEST(Statistics, StudentTCdfMatchesClosedForms) {
  // nu = 1 (Cauchy): 1/2 + atan(t)/pi; nu = 2: 1/2 + t / (2 sqrt(t^2 + 2));
  // nu = 4: 1/2 + (3/4) u (1 - u^2/3), u = t / sqrt(t^2 + 4)
  EXPECT_NEAR(student_t_cdf(1.0, 1), 0.75, 1e-12);
  EXPECT_NEAR(student_t_cdf(-3.0, 1), 0.5 + std::atan(-3.0) / M_PI, 1e-12);
  EXPECT_NEAR(student_t_cdf(2.0, 2), 0.908248290463863, 1e-12);
  const double t = 1.7, u = t / std::sqrt(t * t + 4);
  EXPECT_NEAR(student_t_cdf(t, 4), 0.5 + 0.75 * u * (1 - u * u / 3), 1e-12);
  EXPECT_NEAR(student_t_cdf(2.262157163, 9), 0.975, 1e-6);
  EXPECT_NEAR(student_t_cdf(0.0, 7), 0.5, 1e-15);
  EXPECT_EQ(student_t_cdf(INFINITY, 3), 1.0);
}

TEST(Statistics, MeanSdAndTIntervalOfASmallSample) {
  // 1..5: mean 3, SD sqrt(2.5), half width t_{0.975,4} sqrt(2.5 / 5) = 2.776445105 / sqrt(2)
  const Summary s = summarize({1, 2, 3, 4, 5});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.sd, std::sqrt(2.5), 1e-15);
  const double half = 2.776445105 / std::sqrt(2.0);
  EXPECT_NEAR(s.ci_low, 3 - half, 1e-8);
  EXPECT_NEAR(s.ci_high, 3 + half, 1e-8);
  const Summary one = summarize({4.0});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.sd) && std::isnan(one.ci_low) && std::isnan(one.ci_high));
  EXPECT_TRUE(std::isnan(summarize({}).mean));
}

TEST(Statistics, PairedTTest) {
  // differences 0.2, -0.1, 0.8, 0.5, 0.6: mean 0.4, SD sqrt(0.125), t = 0.4 / sqrt(0.125 / 5) = 2.5298221;
  // p = 2 (1 - F_4(t)) = 0.0646768939563531 by the closed form of F_4 above
  const PairedTest r = paired_t_test({5.1, 4.8, 6.0, 5.5, 5.9}, {4.9, 4.9, 5.2, 5.0, 5.3});
  EXPECT_EQ(r.n, 5);
  EXPECT_TRUE(r.testable);
  EXPECT_NEAR(r.mean_difference, 0.4, 1e-12);
  EXPECT_NEAR(r.sd_difference, std::sqrt(0.125), 1e-12);
  EXPECT_NEAR(r.t, 2.5298221281347035, 1e-9);
  EXPECT_NEAR(r.p, 0.0646768939563531, 1e-9);
  const double half = 2.776445105 * std::sqrt(0.125 / 5);
  EXPECT_NEAR(r.ci_low, 0.4 - half, 1e-8);
  EXPECT_NEAR(r.ci_high, 0.4 + half, 1e-8);
  // the sign: b - a gives -t and the same p
  const PairedTest s = paired_t_test({4.9, 4.9, 5.2, 5.0, 5.3}, {5.1, 4.8, 6.0, 5.5, 5.9});
  EXPECT_NEAR(s.t, -r.t, 1e-12);
  EXPECT_NEAR(s.p, r.p, 1e-15);
  // equal differences: nothing to test
  const PairedTest c = paired_t_test({1, 2, 3}, {0, 1, 2});
  EXPECT_FALSE(c.testable);
  EXPECT_TRUE(std::isnan(c.p));
  EXPECT_THROW(paired_t_test({1, 2}, {1}), std::invalid_argument);
}

TEST(Statistics, ASampleOfOneValueUpToRoundingIsNoTest) {
  // ten seeds of 0.1: the mean's rounding leaves an SD of ~1e-17, which is not spread
  const std::vector<double> tenths(10, 0.1), zeros(10, 0.0);
  const Summary s = summarize(tenths);
  ASSERT_GT(s.sd, 0);
  ASSERT_LT(s.sd, 1e-15);
  const PairedTest t = paired_t_test(tenths, zeros);
  EXPECT_FALSE(t.testable);
  EXPECT_TRUE(std::isnan(t.p));
  // a spread of 1e-9 on values of 0.1 is one
  std::vector<double> spread = tenths;
  spread[3] += 1e-9;
  EXPECT_TRUE(paired_t_test(spread, zeros).testable);
  // the scale is the values', not the differences': tiny values with a relative spread are tested
  const std::vector<double> tiny = {1e-18, 2e-18, 3e-18}, none(3, 0.0);
  EXPECT_TRUE(paired_t_test(tiny, none).testable);
}

TEST(Statistics, HolmOnKnownSets) {
  // sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1: 0.02, 0.03, 0.06, 0.04 -> monotone 0.06
  const auto h = holm({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_NEAR(h[0], 0.03, 1e-15);
  EXPECT_NEAR(h[1], 0.06, 1e-15);
  EXPECT_NEAR(h[2], 0.06, 1e-15);
  EXPECT_NEAR(h[3], 0.02, 1e-15);
  // untestable entries are not in the family
  const auto n = holm({0.01, NAN, 0.04});
  EXPECT_NEAR(n[0], 0.02, 1e-15);
  EXPECT_TRUE(std::isnan(n[1]));
  EXPECT_NEAR(n[2], 0.04, 1e-15);
  // capped at 1
  const auto c = holm({0.6, 0.5});
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(c[1], 1.0);
  EXPECT_TRUE(holm({}).empty());
}

TEST(Statistics, TTestPowerAndTheSeedsItNeeds) {
  // At no effect the test rejects at its level; n < 2 is no test.
  EXPECT_NEAR(t_test_power(0, 10, 0.05), 0.05, 1e-15);
  EXPECT_TRUE(std::isnan(t_test_power(1, 1, 0.05)));
  // The one-sample (paired) t-test, two-sided, alpha 0.05, power 0.8: the sample sizes of the
  // usual tables (Cohen 1988, Table 2.4.1; G*Power's "t tests - means: difference from constant"):
  // d = 0.2 -> 199, 0.5 -> 34, 0.8 -> 15, 1.0 -> 10 (actual power 0.8031 at d = 1, n = 10).
  EXPECT_EQ(seeds_for_power(0.2, 0.05), 199);
  EXPECT_EQ(seeds_for_power(0.5, 0.05), 34);
  EXPECT_EQ(seeds_for_power(-0.8, 0.05), 15);  // the sign of the effect does not matter
  EXPECT_EQ(seeds_for_power(1.0, 0.05), 10);
  EXPECT_NEAR(t_test_power(1.0, 10, 0.05), 0.8031, 5e-4);
  EXPECT_LT(t_test_power(1.0, 9, 0.05), 0.8);
  // a stricter level (a Holm family of 10) needs more seeds; nothing to detect, or too much
  EXPECT_GT(seeds_for_power(1.0, 0.005), 10);
  EXPECT_EQ(seeds_for_power(0, 0.05), 0);
  EXPECT_EQ(seeds_for_power(NAN, 0.05), 0);
  EXPECT_EQ(seeds_for_power(1e-4, 0.05, 0.8, 1000), -1);
  EXPECT_EQ(seeds_for_power(1e-4, 0.05, 0.8, 1000 + 7), -1);  // n_max not a power of 2
  // a finding nearly the same in every seed (mean / SD in the thousands): decided by the fewest
  // seeds, and no error from the noncentral t's series (noncentrality past 65 536 at n = 100 000)
  EXPECT_EQ(seeds_for_power(3000, 0.05), 2);
  EXPECT_EQ(t_test_power(3000, 100000, 0.05), 1.0);
  // large effects at a strict level (a family of 22), against a numerical integration of the
  // noncentral t over the chi distribution (Simpson's rule on 4 000 intervals, done by a script
  // of the repository's history: docs/runs/ensemble_statements.py at 129c4f0)
  EXPECT_EQ(seeds_for_power(2.0, 0.05 / 22), 9);
  EXPECT_EQ(seeds_for_power(-3.0, 0.05 / 22), 6);
  EXPECT_EQ(seeds_for_power(5.0, 0.05 / 22), 5);
  EXPECT_EQ(seeds_for_power(10.0, 0.05 / 22), 4);
  // A Monte Carlo estimate of the power at d = 0.7, n = 8 (40 000 samples, standard error 0.0025)
  // agrees with the noncentral t's within four standard errors.
  std::mt19937_64 rng(20261223);
  std::normal_distribution<double> z(0.7, 1.0);
  const int n = 8, samples = 40000;
  const double tc = student_t_quantile(0.975, n - 1);
  int rejected = 0;
  for (int k = 0; k < samples; ++k) {
    std::vector<double> x(n);
    for (double& v : x) v = z(rng);
    const Summary s = summarize(x);
    rejected += std::abs(s.mean / (s.sd / std::sqrt(double(n)))) > tc;
  }
  const double mc = double(rejected) / samples, p = t_test_power(0.7, n, 0.05);
  EXPECT_NEAR(mc, p, 4 * std::sqrt(p * (1 - p) / samples)) << "noncentral t " << p;
}

}  // namespace
}  // namespace moldfill
