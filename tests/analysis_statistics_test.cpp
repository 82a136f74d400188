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
