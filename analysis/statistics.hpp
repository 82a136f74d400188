#pragma once
// Descriptive statistics, Welch's two-sample t-test, the Mann-Whitney U test and shares (proportions)
// for comparing foraging algorithms. Knows nothing of robots: it takes samples.
//
// Distribution functions (Student's t, normal) come from Boost.Math; nothing
// here is a hand-written special function.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace forage::analysis {

// Everything a results table and a box plot need about one sample.
//
// Quantiles (q1, median, q3) use linear interpolation between order
// statistics: Hyndman & Fan type 7, the default of R's quantile() and of
// numpy.percentile. For sorted x[0..n-1] the p-quantile is at position
// h = (n - 1) p, interpolated between x[floor h] and x[floor h + 1].
//
// Whiskers follow Tukey: each reaches the most extreme sample still within
// 1.5 IQR of its box edge (IQR = q3 - q1); samples beyond are outliers.
struct Summary {
  std::size_t count = 0;
  double mean = 0.0;
  // Sample standard deviation (divisor n - 1). NaN when count == 1.
  double sd = 0.0;
  // Two-sided 95% confidence interval of the mean. From summarise_with_bootstrap_ci:
  // the bootstrap percentile interval, the one every forage output reports
  // (it stays within [min, max]; a t-interval of skewed deliveries went
  // negative). From summarise: mean -/+ t(0.975, n-1) sd/sqrt(n), Student's t
  // from Boost.Math, which only the fidelity table still prints (its published
  // tables in docs/fidelity.md were made with it). NaN when count == 1.
  double ci95_low = 0.0;
  double ci95_high = 0.0;
  double min = 0.0;
  double max = 0.0;
  double median = 0.0;
  double q1 = 0.0;
  double q3 = 0.0;
  double whisker_low = 0.0;
  double whisker_high = 0.0;
  // Samples outside the whiskers, ascending.
  std::vector<double> outliers;
};

// Throws std::invalid_argument for an empty sample or a non-finite value.
Summary summarise(std::span<const double> samples);
// summarise with the bootstrap percentile 95% interval of the mean
// (bootstrap_mean_ci with `seed`, 10000 resamples) as its ci95.
Summary summarise_with_bootstrap_ci(std::span<const double> samples, std::uint64_t seed);

// The p-quantile (0 <= p <= 1) of an ascending, non-empty sample, type 7 (see
// Summary). Throws std::invalid_argument for an empty sample or p outside [0, 1].
double quantile_sorted(std::span<const double> sorted, double p);

// Welch's unequal-variance two-sample t-test of mean(a) against mean(b).
struct WelchResult {
  // (mean(a) - mean(b)) / sqrt(var(a)/n_a + var(b)/n_b); +-infinity when both
  // samples are constant with different values, 0 when both are the same constant.
  double t = 0.0;
  // Welch–Satterthwaite degrees of freedom. NaN when both samples have zero
  // variance (the formula is 0/0 there and no t distribution is involved).
  double degrees_of_freedom = 0.0;
  // Two-tailed p value, 2 P(T > |t|), from Boost.Math's Student's t
  // complement (accurate for tiny p). Both samples constant: 1 when equal, 0 when not.
  double p_two_tailed = 1.0;
  double mean_difference = 0.0;  // mean(a) - mean(b)
};

// Throws std::invalid_argument when either sample has fewer than 2 values or
// holds a non-finite value.
WelchResult welch_t_test(std::span<const double> a, std::span<const double> b);

// Paired t-test of mean(a - b) = 0 (a[i] and b[i] share seed i).
struct PairedTResult {
  double t = 0.0;  // mean(d) / (sd(d) / sqrt(n)); +-infinity when d is constant and non-zero, 0 when all zero
  double degrees_of_freedom = 0.0;  // n - 1
  double p_two_tailed = 1.0;        // Boost.Math's Student's t complement; 1 / 0 for constant d as above
  double mean_difference = 0.0;     // mean(a - b)
  double ci95_low = 0.0;            // mean(d) -/+ t(0.975, n - 1) sd(d) / sqrt(n)
  double ci95_high = 0.0;
};
// Throws std::invalid_argument for samples of different sizes, fewer than 2
// pairs or non-finite values.
PairedTResult paired_t_test(std::span<const double> a, std::span<const double> b);

// Wilcoxon signed-rank test of the differences d = a - b (paired samples).
// Zero differences are dropped (Wilcoxon's convention, as R's wilcox.test);
// tied |d| get their mean rank. With no ties and at most 50 non-zero
// differences the p value is exact (the null distribution of W+ by counting
// the 2^n sign patterns, two-tailed as 2 min(P(W+ <= w), P(W+ >= w)), capped
// at 1); otherwise it is the normal approximation with the tie-corrected
// variance n(n+1)(2n+1)/24 - sum(t^3 - t)/48 and a continuity correction of
// 1/2 (R's wilcox.test(..., paired = TRUE, exact = NULL, correct = TRUE)).
struct WilcoxonResult {
  double w_plus = 0.0;        // sum of the ranks of the positive differences (R's V)
  std::size_t nonzero = 0;    // pairs with d != 0
  bool exact = true;          // which p value (see above)
  double z = 0.0;             // the normal approximation's statistic (0 when exact)
  double p_two_tailed = 1.0;  // 1 when every difference is zero
};
WilcoxonResult wilcoxon_signed_rank(std::span<const double> a, std::span<const double> b);

// What the signed-rank test can say at all with n pairs: its smallest
// two-tailed p (every difference of one sign, exact: 2 / 2^n, at most 1),
// times `comparisons` for the smallest a Holm-adjusted family can give. At
// or above alpha no difference, however large, can be called significant.
double wilcoxon_smallest_p(std::size_t pairs, std::size_t comparisons = 1);
// The fewest pairs at which that smallest p is below alpha.
std::size_t wilcoxon_pairs_needed(std::size_t comparisons, double alpha);

// Holm's step-down adjustment of a family of p values, returned in the
// given order: sorted ascending p_(1) <= ... <= p_(m), the adjusted p_(i) is
// max over j <= i of min(1, (m - j + 1) p_(j)). NaN p values are left NaN and
// not counted in m.
std::vector<double> holm_adjust(std::span<const double> p_values);

// Bootstrap percentile 95% interval of the mean: `replicates` resamples of
// the sample (with replacement, indices from core/random.hpp seeded with
// `seed`), the 2.5% and 97.5% type-7 quantiles of their means. It never
// leaves [min, max] of the data. Deterministic for a given seed.
struct Interval {
  double low = 0.0;
  double high = 0.0;
};
Interval bootstrap_mean_ci(std::span<const double> samples, std::uint64_t seed, int replicates = 10000);

// The effect size of a paired comparison: the difference of means, mean(a) -
// mean(b), with a bootstrap percentile 95% interval that resamples the pairs
// (the seeds) together.
struct Difference {
  double mean_difference = 0.0;
  Interval ci95;
};
Difference paired_mean_difference(std::span<const double> a, std::span<const double> b, std::uint64_t seed,
                                  int replicates = 10000);

// The ratio of two paired samples' means, mean(a) / mean(b) (each summed in
// order), with a bootstrap percentile 95% interval that resamples the pairs
// (the seeds) together, each replicate's ratio taken of its sums. A mean or
// a replicate's sum of b that is not positive gives `if_no_denominator`
// (1 where b is a best to match: nothing to beat is matched by anything).
struct Ratio {
  double ratio = 0.0;
  Interval ci95;
};
Ratio paired_ratio_of_means(std::span<const double> a, std::span<const double> b, std::uint64_t seed,
                            int replicates = 10000, double if_no_denominator = 1.0);

// Mann-Whitney U test (Wilcoxon rank-sum) of two independent samples: does a
// tend to be larger or smaller than b? No assumption of normality, which suits
// optimisers' results (skewed, often many zeros). U counts the pairs (x in a,
// y in b) with x > y, ties counted one half. With no ties and n_a + n_b < 50
// the p value is exact (the null distribution of U by counting), two-tailed as
// min(1, 2 min(P(U <= u), P(U >= u))); otherwise the normal approximation with
// the tie-corrected variance and a continuity correction of 1/2 (as R's
// wilcox.test(a, b, exact = NULL, correct = TRUE)).
struct MannWhitneyResult {
  double u = 0.0;              // U of a (R's W)
  double superiority = 0.5;    // U / (n_a n_b): chance a random a beats a random b (ties half)
  bool exact = true;           // which p value (see above)
  double z = 0.0;              // the normal approximation's statistic (0 when exact)
  double p_two_tailed = 1.0;   // 1 when every value is tied
};
// Throws std::invalid_argument for an empty sample or a non-finite value.
MannWhitneyResult mann_whitney_u(std::span<const double> a, std::span<const double> b);

// "<0.0001" below 1e-4, otherwise four decimals ("0.0123", "1.0000"); "n/a" for NaN.
std::string format_p_value(double p);

// A share of successes among trials, with the Wilson score 95% interval
// (which stays inside [0, 1] and behaves at 0 and at all successes, unlike the
// normal approximation).
struct Share {
  std::size_t successes = 0;
  std::size_t trials = 0;
  double share = 0.0;  // successes / trials; NaN when trials == 0
  double ci95_low = 0.0;
  double ci95_high = 0.0;
};

// Throws std::invalid_argument when successes > trials. trials == 0 gives NaN
// share and interval (there is nothing to estimate).
Share share_of(std::size_t successes, std::size_t trials);

}  // namespace forage::analysis
