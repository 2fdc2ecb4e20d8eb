// Statistics over the seeds of an ensemble (docs/method.md "Ensembles"): the sample mean, standard
// deviation and Student-t confidence interval of a finding, the paired t-test of two ensembles and
// Holm's step-down correction of a family of p-values, and the seeds a t-test would need for a given
// power. The Student t and noncentral t distributions are Boost.Math's
// (boost/math/distributions/students_t.hpp and non_central_t.hpp, Debian libboost-math-dev).
#pragma once

#include <vector>

namespace moldfill::analysis::stats {

/// The Student t distribution with nu > 0 degrees of freedom: its CDF and its q-quantile (0 < q < 1).
double student_t_cdf(double t, double nu);
double student_t_quantile(double q, double nu);

struct Summary {
  int n = 0;
  double mean = 0, sd = 0;         ///< sd: the sample standard deviation (divisor n − 1); NaN for n < 2
  double ci_low = 0, ci_high = 0;  ///< mean ∓ t_{0.975, n−1} sd / √n; NaN for n < 2
};
/// n, mean, SD and the two-sided Student-t interval of level `level` (default 95 %) of x.
/// NaN entries for an empty sample (mean) or n < 2 (sd, interval).
Summary summarize(const std::vector<double>& x, double level = 0.95);

struct PairedTest {
  int n = 0;
  double mean_difference = 0, sd_difference = 0;
  double ci_low = 0, ci_high = 0;  ///< Student-t interval of the mean difference
  double t = 0;                    ///< mean / (sd / √n)
  double p = 0;                    ///< two-sided: 2 (1 − F_{n−1}(|t|)); NaN when untestable
  bool testable = false;           ///< n >= 2 and the differences not all equal
};
/// An SD at or below this fraction of the sample's magnitude (max |x_i|) is rounding, not spread:
/// ten seeds of the same value 0.1 have an SD of 1.5e-17 from the rounding of their mean, which a
/// t-test would take for a certain effect (t ~ 1e16).
inline constexpr double kRoundingSpread = 1e-12;

/// The paired t-test of a − b (a[i] and b[i] the same seed). When every difference is equal (sd at
/// most kRoundingSpread × max |a_i|, |b_i|) the test is not testable: p NaN.
/// @throws std::invalid_argument when a and b differ in size.
PairedTest paired_t_test(const std::vector<double>& a, const std::vector<double>& b, double level = 0.95);

/// The one-sample t-test of mean(x) = mu: the paired test of x against mu in every entry (the
/// rounding scale includes |mu|).
PairedTest one_sample_t_test(const std::vector<double>& x, double mu = 0, double level = 0.95);

/// The power of the two-sided one-sample t-test of a zero mean (the paired t-test: of the
/// differences) at level alpha with n observations, against a true mean of `effect` standard
/// deviations: P(|T| > t_{1 − α/2, n − 1}) for T noncentral t with n − 1 degrees of freedom and
/// noncentrality effect √n (Boost.Math's non_central_t). alpha itself at effect 0; NaN for n < 2.
double t_test_power(double effect, int n, double alpha);

/// The smallest n ≥ 2 at which t_test_power(effect, n, alpha) reaches `power` (the number of seeds
/// that would decide a finding whose true mean and SD were the observed ones); 0 when effect is 0,
/// NaN or infinite (nothing to detect, or already certain), −1 when it is more than n_max.
int seeds_for_power(double effect, double alpha, double power = 0.8, int n_max = 100000);

/// Holm's step-down adjusted p-values of a family (same order as p; NaN entries are not counted in
/// the family and stay NaN): sorted ascending p_(1) ≤ ... ≤ p_(m), adjusted p_(i) =
/// max_{j ≤ i} min(1, (m − j + 1) p_(j)).
std::vector<double> holm(const std::vector<double>& p);

}  // namespace moldfill::analysis::stats
