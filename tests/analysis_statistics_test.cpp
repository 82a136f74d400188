// Statistics against values computed independently of Boost.Math.
//
// Source of the reference values: unless stated otherwise, Python's mpmath
// 1.3.0 at 40 significant digits (scipy and R are not installed here). The
// Student's t tail P(T > |t|) was computed by numerical quadrature of the t
// density, gamma((nu+1)/2) / (sqrt(nu pi) gamma(nu/2)) (1 + x^2/nu)^(-(nu+1)/2),
// and cross-checked with mpmath's regularised incomplete beta
// I_{nu/(nu+t^2)}(nu/2, 1/2); the two agree to 17 digits. The 95% critical t
// was found by root-finding on that tail. Means, variances, t and the
// Welch–Satterthwaite df come from the textbook formulas in exact-ish
// arithmetic. Quartiles were worked out by hand with R's type-7 rule.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/statistics.hpp"

namespace fa = forage::analysis;

namespace {

// R's built-in `sleep` data (Student 1908): extra hours of sleep, groups 1 and 2.
const std::vector<double> kSleep1 = {0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
const std::vector<double> kSleep2 = {1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};

const std::vector<double> kA = {19.1, 21.4, 18.7, 22.9, 20.3, 24.8, 17.6, 21.0};
const std::vector<double> kB = {25.2, 23.9, 27.8, 22.1, 26.4, 29.3, 24.7};

}  // namespace

TEST(AnalysisWelch, MatchesRSleepExample) {
  // R's documented example t.test(extra ~ group, data = sleep) prints
  //   t = -1.8608, df = 17.776, p-value = 0.07939
  // (R itself is not installed here; mpmath reproduces it: t = -1.8608134674868531,
  // df = 17.77647351617849, p = 0.079394140187358138).
  const fa::WelchResult r = fa::welch_t_test(kSleep1, kSleep2);
  EXPECT_NEAR(r.t, -1.8608134674868531, 1e-12);
  EXPECT_NEAR(r.degrees_of_freedom, 17.77647351617849, 1e-10);
  EXPECT_NEAR(r.p_two_tailed, 0.079394140187358138, 1e-12);
  EXPECT_NEAR(r.mean_difference, 0.75 - 2.33, 1e-12);
  EXPECT_EQ(fa::format_p_value(r.p_two_tailed), "0.0794");
}

TEST(AnalysisWelch, UnequalSizesAndVariances) {
  // mpmath: t = -3.9664469581605972, df = 12.607275243058186, p = 0.0017055110553776673.
  const fa::WelchResult r = fa::welch_t_test(kA, kB);
  EXPECT_NEAR(r.t, -3.9664469581605972, 1e-12);
  EXPECT_NEAR(r.degrees_of_freedom, 12.607275243058186, 1e-10);
  EXPECT_NEAR(r.p_two_tailed, 0.0017055110553776673, 1e-14);
  // Swapping the samples flips t and keeps df and p.
  const fa::WelchResult swapped = fa::welch_t_test(kB, kA);
  EXPECT_NEAR(swapped.t, -r.t, 1e-12);
  EXPECT_NEAR(swapped.degrees_of_freedom, r.degrees_of_freedom, 1e-10);
  EXPECT_NEAR(swapped.p_two_tailed, r.p_two_tailed, 1e-15);
}

TEST(AnalysisWelch, TinyPValueKeepsRelativePrecision) {
  // Well separated samples: mpmath t = 77.07626093681504, df = 11.978609625668449,
  // p = 1.6033842943776817e-17 (1 - cdf would round to 0 in double).
  const std::vector<double> a = {100, 101, 102, 103, 104, 105};
  const std::vector<double> b = {10, 11, 12, 13, 14, 15, 16, 17};
  const fa::WelchResult r = fa::welch_t_test(a, b);
  EXPECT_NEAR(r.t, 77.07626093681504, 1e-10);
  EXPECT_NEAR(r.degrees_of_freedom, 11.978609625668449, 1e-10);
  EXPECT_NEAR(r.p_two_tailed / 1.6033842943776817e-17, 1.0, 1e-8);
  EXPECT_EQ(fa::format_p_value(r.p_two_tailed), "<0.0001");
}

TEST(AnalysisWelch, OneConstantSample) {
  // Zero variance in one sample only: df reduces to n_other - 1 = 4.
  // mpmath: t = 2.0924574973887471, df = 4, p = 0.10453999977837546.
  const fa::WelchResult r = fa::welch_t_test(std::vector<double>{5, 5, 5, 5}, std::vector<double>{1, 2, 3, 4, 6});
  EXPECT_NEAR(r.t, 2.0924574973887471, 1e-12);
  EXPECT_NEAR(r.degrees_of_freedom, 4.0, 1e-12);
  EXPECT_NEAR(r.p_two_tailed, 0.10453999977837546, 1e-12);
}

TEST(AnalysisWelch, BothConstantSamples) {
  const fa::WelchResult same = fa::welch_t_test(std::vector<double>{3, 3, 3}, std::vector<double>{3, 3});
  EXPECT_EQ(same.t, 0.0);
  EXPECT_EQ(same.p_two_tailed, 1.0);
  EXPECT_TRUE(std::isnan(same.degrees_of_freedom));

  const fa::WelchResult different = fa::welch_t_test(std::vector<double>{3, 3, 3}, std::vector<double>{7, 7});
  EXPECT_EQ(different.p_two_tailed, 0.0);
  EXPECT_TRUE(std::isinf(different.t));
  EXPECT_LT(different.t, 0.0);
  EXPECT_EQ(different.mean_difference, -4.0);
  EXPECT_EQ(fa::format_p_value(different.p_two_tailed), "<0.0001");
}

TEST(AnalysisWelch, RejectsTooSmallOrNonFiniteSamples) {
  const std::vector<double> two = {1, 2};
  EXPECT_THROW(fa::welch_t_test(std::vector<double>{1}, two), std::invalid_argument);
  EXPECT_THROW(fa::welch_t_test(two, std::vector<double>{}), std::invalid_argument);
  try {
    fa::welch_t_test(std::vector<double>{1}, two);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("at least 2"), std::string::npos) << error.what();
  }
  const std::vector<double> with_nan = {1, std::numeric_limits<double>::quiet_NaN(), 3};
  EXPECT_THROW(fa::welch_t_test(with_nan, two), std::invalid_argument);
}

TEST(AnalysisSummary, MeanSdConfidenceIntervalAndQuartiles) {
  // mpmath: mean 20.725, sd 2.3468824305570019, t(0.975, 7) = 2.3646242515927853,
  // CI [18.762957187449158, 22.687042812550843].
  // Type 7 by hand: sorted 17.6 18.7 19.1 20.3 21.0 21.4 22.9 24.8;
  // q1 at h = 1.75 -> 18.7 + 0.75*0.4 = 19.0; median at 3.5 -> 20.65;
  // q3 at 5.25 -> 21.4 + 0.25*1.5 = 21.775. Fences 14.8375 and 25.9375: no outliers.
  const fa::Summary s = fa::summarise(kA);
  EXPECT_EQ(s.count, 8u);
  EXPECT_NEAR(s.mean, 20.725, 1e-12);
  EXPECT_NEAR(s.sd, 2.3468824305570019, 1e-12);
  EXPECT_NEAR(s.ci95_low, 18.762957187449158, 1e-10);
  EXPECT_NEAR(s.ci95_high, 22.687042812550843, 1e-10);
  EXPECT_DOUBLE_EQ(s.min, 17.6);
  EXPECT_DOUBLE_EQ(s.max, 24.8);
  EXPECT_NEAR(s.q1, 19.0, 1e-12);
  EXPECT_NEAR(s.median, 20.65, 1e-12);
  EXPECT_NEAR(s.q3, 21.775, 1e-12);
  EXPECT_DOUBLE_EQ(s.whisker_low, 17.6);
  EXPECT_DOUBLE_EQ(s.whisker_high, 24.8);
  EXPECT_TRUE(s.outliers.empty());
}

TEST(AnalysisSummary, ConfidenceIntervalOfSleepGroup1) {
  // mpmath: [-0.52978041352623258, 2.0297804135262326], t(0.975, 9) = 2.2621571627982055.
  const fa::Summary s = fa::summarise(kSleep1);
  EXPECT_NEAR(s.mean, 0.75, 1e-12);
  EXPECT_NEAR(s.sd, 1.7890096577591625, 1e-12);
  EXPECT_NEAR(s.ci95_low, -0.52978041352623258, 1e-10);
  EXPECT_NEAR(s.ci95_high, 2.0297804135262326, 1e-10);
}

TEST(AnalysisSummary, TukeyWhiskersAndOutliers) {
  // Sorted 1..9, 100 and -50: n = 11, q1 at h = 2.5 -> 2.5, q3 at 7.5 -> 7.5,
  // IQR 5, fences -5 and 15: whiskers 1 and 9, outliers -50 and 100.
  const std::vector<double> values = {5, 100, 3, 1, 9, -50, 2, 8, 4, 7, 6};
  const fa::Summary s = fa::summarise(values);
  EXPECT_DOUBLE_EQ(s.q1, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 5.0);
  EXPECT_DOUBLE_EQ(s.q3, 7.5);
  EXPECT_DOUBLE_EQ(s.whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(s.whisker_high, 9.0);
  ASSERT_EQ(s.outliers.size(), 2u);
  EXPECT_DOUBLE_EQ(s.outliers[0], -50.0);
  EXPECT_DOUBLE_EQ(s.outliers[1], 100.0);
  EXPECT_DOUBLE_EQ(s.min, -50.0);
  EXPECT_DOUBLE_EQ(s.max, 100.0);
}

TEST(AnalysisSummary, EdgeCases) {
  EXPECT_THROW(fa::summarise(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(fa::summarise(std::vector<double>{1.0, std::numeric_limits<double>::infinity()}),
               std::invalid_argument);

  const fa::Summary one = fa::summarise(std::vector<double>{4.5});
  EXPECT_EQ(one.count, 1u);
  EXPECT_EQ(one.mean, 4.5);
  EXPECT_EQ(one.median, 4.5);
  EXPECT_EQ(one.q1, 4.5);
  EXPECT_EQ(one.whisker_high, 4.5);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_TRUE(std::isnan(one.ci95_low));

  const fa::Summary constant = fa::summarise(std::vector<double>{2, 2, 2, 2});
  EXPECT_EQ(constant.sd, 0.0);
  EXPECT_EQ(constant.ci95_low, 2.0);
  EXPECT_EQ(constant.ci95_high, 2.0);
  EXPECT_TRUE(constant.outliers.empty());
}

TEST(AnalysisSummary, QuantileType7) {
  const std::vector<double> sorted = {1, 2, 4, 8};
  EXPECT_DOUBLE_EQ(fa::quantile_sorted(sorted, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(fa::quantile_sorted(sorted, 1.0), 8.0);
  EXPECT_DOUBLE_EQ(fa::quantile_sorted(sorted, 0.5), 3.0);    // h = 1.5
  EXPECT_DOUBLE_EQ(fa::quantile_sorted(sorted, 0.9), 6.8);    // h = 2.7: 4 + 0.7*4
  EXPECT_THROW(fa::quantile_sorted(sorted, 1.5), std::invalid_argument);
  EXPECT_THROW(fa::quantile_sorted(std::vector<double>{}, 0.5), std::invalid_argument);
}

TEST(AnalysisFormat, PValues) {
  EXPECT_EQ(fa::format_p_value(0.0), "<0.0001");
  EXPECT_EQ(fa::format_p_value(9.9e-5), "<0.0001");
  EXPECT_EQ(fa::format_p_value(1e-4), "0.0001");
  EXPECT_EQ(fa::format_p_value(0.04999), "0.0500");
  EXPECT_EQ(fa::format_p_value(0.5), "0.5000");
  EXPECT_EQ(fa::format_p_value(1.0), "1.0000");
  EXPECT_EQ(fa::format_p_value(std::numeric_limits<double>::quiet_NaN()), "n/a");
}

TEST(AnalysisShare, WilsonInterval) {
  // Wilson score interval (the one R's prop.test(correct = FALSE) uses),
  // z = 1.959963984540054, computed with mpmath.
  const fa::Share s = fa::share_of(7, 20);
  EXPECT_DOUBLE_EQ(s.share, 0.35);
  EXPECT_NEAR(s.ci95_low, 0.181191824101082, 1e-12);
  EXPECT_NEAR(s.ci95_high, 0.567145723314764, 1e-12);

  const fa::Share none = fa::share_of(0, 10);
  EXPECT_EQ(none.share, 0.0);
  EXPECT_NEAR(none.ci95_low, 0.0, 1e-15);
  EXPECT_NEAR(none.ci95_high, 0.277532799862889, 1e-12);

  const fa::Share all = fa::share_of(10, 10);
  EXPECT_NEAR(all.ci95_low, 0.722467200137111, 1e-12);
  EXPECT_NEAR(all.ci95_high, 1.0, 1e-15);

  EXPECT_TRUE(std::isnan(fa::share_of(0, 0).share));
  EXPECT_THROW(fa::share_of(3, 2), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Paired tests, Holm, bootstrap. Reference values: mpmath 1.3.0 at 40 digits
// (t tails by quadrature of the t density as above, the critical t by root
// finding on it); Wilcoxon references by brute force in Python: every one of
// the 2^n sign patterns enumerated with exact fractions for the exact p, and
// the tie-corrected normal approximation with continuity correction from its
// textbook formula (erfc in mpmath). R's documented outputs are quoted where
// R prints them.

namespace {
// Twelve differences with distinct |d| (no ties): an exact Wilcoxon case.
const std::vector<double> kC = {3.1, -0.4, 2.2, 5.6, 1.2, -1.9, 0.7, 4.4, 2.9, -0.2, 1.8, 3.3};
}  // namespace

TEST(AnalysisPaired, TTestMatchesRSleepExample) {
  // R: t.test(extra ~ group, data = sleep, paired = TRUE) prints
  //   t = -4.0621, df = 9, p-value = 0.002833, 95% CI -2.4598858 -0.7001142
  // mpmath: t = -4.0621276833820361, p = 0.0028328901973842727,
  // CI [-2.4598857632769828, -0.70011423672301720].
  const fa::PairedTResult r = fa::paired_t_test(kSleep1, kSleep2);
  EXPECT_NEAR(r.t, -4.0621276833820361, 1e-12);
  EXPECT_EQ(r.degrees_of_freedom, 9.0);
  EXPECT_NEAR(r.p_two_tailed, 0.0028328901973842727, 1e-14);
  EXPECT_NEAR(r.mean_difference, -1.58, 1e-12);
  EXPECT_NEAR(r.ci95_low, -2.4598857632769828, 1e-12);
  EXPECT_NEAR(r.ci95_high, -0.70011423672301720, 1e-12);
  // Pairing matters: Welch on the same data gives p = 0.0794 (above).
  EXPECT_LT(r.p_two_tailed, fa::welch_t_test(kSleep1, kSleep2).p_two_tailed);
}

TEST(AnalysisPaired, TTestSecondCase) {
  // mpmath, the first 7 of kA against kB: t = -4.0117908228239611,
  // p = 0.0070240778662565605, CI [-7.9576543383051444, -1.9280599474091413].
  const std::vector<double> a(kA.begin(), kA.begin() + 7);
  const fa::PairedTResult r = fa::paired_t_test(a, kB);
  EXPECT_NEAR(r.t, -4.0117908228239611, 1e-12);
  EXPECT_NEAR(r.p_two_tailed, 0.0070240778662565605, 1e-14);
  EXPECT_NEAR(r.ci95_low, -7.9576543383051444, 1e-11);
  EXPECT_NEAR(r.ci95_high, -1.9280599474091413, 1e-11);
}

TEST(AnalysisPaired, TTestRefusesUnpairedAndHandlesConstantDifferences) {
  EXPECT_THROW(fa::paired_t_test(kA, kB), std::invalid_argument);  // 8 against 7
  const std::vector<double> x = {1, 2, 3}, shifted = {3, 4, 5};
  const auto r = fa::paired_t_test(x, shifted);
  EXPECT_EQ(r.p_two_tailed, 0.0);
  EXPECT_TRUE(std::isinf(r.t) && r.t < 0);
  EXPECT_EQ(fa::paired_t_test(x, x).p_two_tailed, 1.0);
}

TEST(AnalysisWilcoxon, TiedSleepDataUseTheCorrectedNormalApproximation) {
  // R: wilcox.test(extra ~ group, data = sleep, paired = TRUE) prints
  //   V = 0, p-value = 0.009091 (with a warning: ties and zeroes, so not exact).
  // One difference is zero (dropped: n = 9); |d| = 1.3 is tied.
  // Python/mpmath: z = -2.6086243336065097, p = 0.0090906980159250620.
  const fa::WilcoxonResult r = fa::wilcoxon_signed_rank(kSleep1, kSleep2);
  EXPECT_EQ(r.w_plus, 0.0);
  EXPECT_EQ(r.nonzero, 9u);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.z, -2.6086243336065097, 1e-12);
  EXPECT_NEAR(r.p_two_tailed, 0.0090906980159250620, 1e-14);
}

TEST(AnalysisWilcoxon, TiesAmongSevenPairs) {
  // First 7 of kA against kB: d has the tie |-6.1| twice, so midranks and the
  // normal approximation. Python: W+ = 1, z = -2.1166687833365083,
  // p = 0.034287967973591765.
  const std::vector<double> a(kA.begin(), kA.begin() + 7);
  const fa::WilcoxonResult r = fa::wilcoxon_signed_rank(a, kB);
  EXPECT_EQ(r.w_plus, 1.0);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.z, -2.1166687833365083, 1e-12);
  EXPECT_NEAR(r.p_two_tailed, 0.034287967973591765, 1e-14);
}

TEST(AnalysisWilcoxon, ExactWithoutTies) {
  // kC against zero: W+ = 69 of a maximum 78; enumerating the 4096 sign
  // patterns gives p = 2 * 33 / 4096 = 0.01611328125 exactly (R's
  // wilcox.test(kC) prints V = 69, p-value = 0.01611). The normal
  // approximation would say 0.0207 (Python: 0.020658377241239023).
  const std::vector<double> zero(kC.size(), 0.0);
  const fa::WilcoxonResult r = fa::wilcoxon_signed_rank(kC, zero);
  EXPECT_EQ(r.w_plus, 69.0);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_two_tailed, 0.01611328125);
  // Swapping the samples mirrors W+ and keeps p.
  const fa::WilcoxonResult swapped = fa::wilcoxon_signed_rank(zero, kC);
  EXPECT_EQ(swapped.w_plus, 78.0 - 69.0);
  EXPECT_DOUBLE_EQ(swapped.p_two_tailed, r.p_two_tailed);
}

TEST(AnalysisWilcoxon, AllZeroDifferencesGiveOne) {
  const auto r = fa::wilcoxon_signed_rank(kA, kA);
  EXPECT_EQ(r.nonzero, 0u);
  EXPECT_EQ(r.p_two_tailed, 1.0);
  EXPECT_THROW(fa::wilcoxon_signed_rank(kA, kB), std::invalid_argument);
}

TEST(AnalysisHolm, MatchesHandWorkedAdjustment) {
  // By hand (R's p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") gives the same):
  // sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04;
  // running maximum 0.02, 0.03, 0.06, 0.06; back in the given order:
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005};
  const auto adjusted = fa::holm_adjust(p);
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[0], 0.03, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[2], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[3], 0.02, 1e-15);
  // NaN is left out of the family (m = 2): 2 * 0.3 = 0.6, then max(0.6, 1 * 0.6).
  const std::vector<double> with_nan = {0.6, std::numeric_limits<double>::quiet_NaN(), 0.3};
  const auto adjusted_nan = fa::holm_adjust(with_nan);
  EXPECT_NEAR(adjusted_nan[2], 0.6, 1e-15);
  EXPECT_NEAR(adjusted_nan[0], 0.6, 1e-15);
  EXPECT_TRUE(std::isnan(adjusted_nan[1]));
  // Capped at 1: 2 * 0.6 = 1.2 -> 1, then max(1, 0.7) = 1.
  const std::vector<double> large = {0.7, 0.6};
  const auto capped = fa::holm_adjust(large);
  EXPECT_EQ(capped[0], 1.0);
  EXPECT_EQ(capped[1], 1.0);
}

TEST(AnalysisBootstrap, PercentileIntervalMatchesTheExactBootstrapDistribution) {
  // For x = {2, 3, 5, 11, 19} the bootstrap distribution of the mean has
  // 5^5 = 3125 equally likely resamples; enumerating them (Python, exact
  // fractions) puts its 2% and 3% quantiles at 3.0 and 3.2 and its 97% and
  // 98% at 14.0 and 14.2. With 10000 replicates the 2.5% and 97.5% estimates
  // are within a few tenths of a percent of probability, inside those bands.
  const std::vector<double> x = {2, 3, 5, 11, 19};
  const fa::Interval ci = fa::bootstrap_mean_ci(x, 12345, 10000);
  EXPECT_GE(ci.low, 3.0);
  EXPECT_LE(ci.low, 3.2);
  EXPECT_GE(ci.high, 14.0);
  EXPECT_LE(ci.high, 14.2);
  // Deterministic for a seed.
  const fa::Interval again = fa::bootstrap_mean_ci(x, 12345, 10000);
  EXPECT_EQ(ci.low, again.low);
  EXPECT_EQ(ci.high, again.high);
}

TEST(AnalysisBootstrap, NeverLeavesTheRangeOfTheData) {
  // A skewed count sample where mean -/+ t SE goes below zero (as the mystery
  // CPFA_j row did): the t interval's low end is negative, the bootstrap's is not.
  const std::vector<double> counts = {0, 0, 0, 1, 2, 0, 0, 450, 0, 3};
  const fa::Summary summary = fa::summarise(counts);
  EXPECT_LT(summary.ci95_low, 0.0);
  const fa::Interval ci = fa::bootstrap_mean_ci(counts, 7);
  EXPECT_GE(ci.low, 0.0);
  EXPECT_LE(ci.high, 450.0);
  EXPECT_LT(ci.low, summary.mean);
  EXPECT_GT(ci.high, summary.mean);
}

// Issue 33, cut 4: evolve's re-scored intervals, refine's and Python's came
// from the t-interval ("0.40 [-0.28, 1.08]"); they summarise with the bootstrap.
TEST(AnalysisBootstrap, TheSummaryEveryOutputReportsCarriesTheBootstrapInterval) {
  const std::vector<double> counts = {0, 0, 0, 1, 2, 0, 0, 450, 0, 3};
  const fa::Summary summary = fa::summarise_with_bootstrap_ci(counts, 7);
  const fa::Interval ci = fa::bootstrap_mean_ci(counts, 7);
  EXPECT_EQ(summary.ci95_low, ci.low);
  EXPECT_EQ(summary.ci95_high, ci.high);
  EXPECT_GE(summary.ci95_low, 0.0);
  // Everything else is summarise's.
  const fa::Summary plain = fa::summarise(counts);
  EXPECT_EQ(summary.mean, plain.mean);
  EXPECT_EQ(summary.sd, plain.sd);
  EXPECT_EQ(summary.median, plain.median);
  EXPECT_EQ(summary.outliers, plain.outliers);
  // One value has no interval, as the t-interval had none.
  const std::vector<double> one = {5};
  EXPECT_TRUE(std::isnan(fa::summarise_with_bootstrap_ci(one, 7).ci95_low));
}

TEST(AnalysisBootstrap, PairedDifferenceResamplesPairs) {
  // Differences sleep1 - sleep2 all <= 0: the interval of the mean difference
  // lies in [min d, max d] = [-4.6, 0] and contains the mean -1.58.
  const fa::Difference d = fa::paired_mean_difference(kSleep1, kSleep2, 3);
  EXPECT_NEAR(d.mean_difference, -1.58, 1e-12);
  EXPECT_GE(d.ci95.low, -4.6);
  EXPECT_LE(d.ci95.high, 0.0);
  EXPECT_LT(d.ci95.low, -1.58);
  EXPECT_GT(d.ci95.high, -1.58);
}

TEST(AnalysisBootstrap, PairedRatioResamplesPairsTogether) {
  // a = 2 b pair by pair: every resample of the pairs has ratio 2, so the
  // interval is the point [2, 2]; resampling a and b apart would widen it.
  const std::vector<double> b{10, 40, 5, 80, 25, 60, 15, 35};
  std::vector<double> a;
  for (const double value : b) a.push_back(2 * value);
  const fa::Ratio doubled = fa::paired_ratio_of_means(a, b, 11);
  EXPECT_DOUBLE_EQ(doubled.ratio, 2.0);
  EXPECT_DOUBLE_EQ(doubled.ci95.low, 2.0);
  EXPECT_DOUBLE_EQ(doubled.ci95.high, 2.0);
  // Noisy pairs: the interval brackets mean(a) / mean(b) and depends on the seed only.
  const std::vector<double> noisy{30, 70, 4, 150, 60, 100, 20, 90};
  const fa::Ratio ratio = fa::paired_ratio_of_means(noisy, b, 11);
  EXPECT_NEAR(ratio.ratio, 524.0 / 270.0, 1e-12);
  EXPECT_LT(ratio.ci95.low, ratio.ratio);
  EXPECT_GT(ratio.ci95.high, ratio.ratio);
  const fa::Ratio again = fa::paired_ratio_of_means(noisy, b, 11);
  EXPECT_EQ(again.ci95.low, ratio.ci95.low);
  EXPECT_EQ(again.ci95.high, ratio.ci95.high);
  // Nothing to divide by: the stated ratio.
  const std::vector<double> zeros(4, 0.0), some{1, 2, 3, 4};
  EXPECT_EQ(fa::paired_ratio_of_means(some, zeros, 1).ratio, 1.0);
  EXPECT_EQ(fa::paired_ratio_of_means(some, zeros, 1, 100, 0.0).ci95.high, 0.0);
  EXPECT_THROW(fa::paired_ratio_of_means(some, b, 1), std::invalid_argument);
}

// Mann-Whitney U. Exact reference p values: every split of the pooled values
// enumerated in Python (itertools.combinations), P(U <= u) and P(U >= u)
// counted. The tied case: R's normal approximation (tie-corrected variance,
// continuity correction 1/2) evaluated in Python with math.erfc.
TEST(AnalysisMannWhitney, ExactForSmallSamplesWithoutTies) {
  const std::vector<double> low{1, 2, 3}, high{4, 5, 6};
  const fa::MannWhitneyResult separated = fa::mann_whitney_u(low, high);
  EXPECT_TRUE(separated.exact);
  EXPECT_EQ(separated.u, 0.0);
  EXPECT_EQ(separated.superiority, 0.0);
  EXPECT_NEAR(separated.p_two_tailed, 0.1, 1e-12);  // 2 x 1 / C(6, 3), as R's wilcox.test
  const fa::MannWhitneyResult reversed = fa::mann_whitney_u(high, low);
  EXPECT_EQ(reversed.u, 9.0);
  EXPECT_NEAR(reversed.p_two_tailed, 0.1, 1e-12);

  const std::vector<double> a{1.1, 2.2, 3.3, 4.4, 7.5}, b{0.5, 1.5, 2.5, 5.0, 6.0, 8.0};
  const fa::MannWhitneyResult mixed = fa::mann_whitney_u(a, b);
  EXPECT_TRUE(mixed.exact);
  EXPECT_EQ(mixed.u, 14.0);
  EXPECT_NEAR(mixed.p_two_tailed, 0.9307359307359307, 1e-12);
}

TEST(AnalysisMannWhitney, NormalApproximationWithTies) {
  const std::vector<double> a{0, 0, 0, 1, 2, 5}, b{0, 0, 3, 4, 5, 6, 7};
  const fa::MannWhitneyResult result = fa::mann_whitney_u(a, b);
  EXPECT_FALSE(result.exact);
  EXPECT_EQ(result.u, 11.5);
  EXPECT_NEAR(result.z, -1.3244882236398328, 1e-12);
  EXPECT_NEAR(result.p_two_tailed, 0.18534095159102357, 1e-12);
  // Swapping the samples mirrors U and keeps p.
  const fa::MannWhitneyResult swapped = fa::mann_whitney_u(b, a);
  EXPECT_EQ(swapped.u, 6.0 * 7.0 - 11.5);
  EXPECT_NEAR(swapped.p_two_tailed, result.p_two_tailed, 1e-15);
}

TEST(AnalysisMannWhitney, AllTiedAndBadInput) {
  const std::vector<double> zeros{0, 0, 0}, more_zeros{0, 0};
  const fa::MannWhitneyResult tied = fa::mann_whitney_u(zeros, more_zeros);
  EXPECT_EQ(tied.p_two_tailed, 1.0);
  EXPECT_EQ(tied.superiority, 0.5);
  const std::vector<double> empty, bad{1.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THROW(fa::mann_whitney_u(empty, zeros), std::invalid_argument);
  EXPECT_THROW(fa::mann_whitney_u(zeros, bad), std::invalid_argument);
}

// What the signed-rank test can reject at all (issue 33, paper cut 5): with n
// pairs its smallest two-tailed p is 2 / 2^n, so 3 runs can never give p < 0.05.
TEST(Wilcoxon, SmallestPossiblePAndThePairsNeeded) {
  EXPECT_DOUBLE_EQ(fa::wilcoxon_smallest_p(3), 0.25);
  EXPECT_DOUBLE_EQ(fa::wilcoxon_smallest_p(6), 2.0 / 64);
  EXPECT_DOUBLE_EQ(fa::wilcoxon_smallest_p(6, 6), 6 * 2.0 / 64);  // Holm over 6 comparisons
  EXPECT_DOUBLE_EQ(fa::wilcoxon_smallest_p(3, 6), 1.0);           // 6 x 0.25, capped
  EXPECT_EQ(fa::wilcoxon_pairs_needed(1, 0.05), 6u);
  EXPECT_EQ(fa::wilcoxon_pairs_needed(6, 0.05), 8u);  // 6 x 2/256 = 0.047
  // The bound is the test's own: every difference of one sign reaches it.
  const std::vector<double> a{5, 6, 7, 8, 9, 10}, b{1, 1, 1, 1, 1, 1};
  EXPECT_NEAR(fa::wilcoxon_signed_rank(a, b).p_two_tailed, fa::wilcoxon_smallest_p(6), 1e-12);
}
