#include "analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Core>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

namespace forage::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_finite(std::span<const double> samples, const char* what) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i])) {
      throw std::invalid_argument(
          fmt::format("{}: sample {} is not a finite number ({})", what, i, samples[i]));
    }
  }
}

Eigen::Map<const Eigen::ArrayXd> as_array(std::span<const double> samples) {
  return {samples.data(), static_cast<Eigen::Index>(samples.size())};
}

// Two-pass mean and sample variance (divisor n - 1): subtracting the mean
// first keeps the variance accurate for large values with small spread.
struct MeanVariance {
  double mean;
  double variance;
};

MeanVariance mean_variance(std::span<const double> samples) {
  const auto values = as_array(samples);
  const double mean = values.mean();
  const double n = static_cast<double>(samples.size());
  const double variance =
      samples.size() < 2 ? kNaN : (values - mean).square().sum() / (n - 1.0);
  return {mean, variance};
}

}  // namespace

double quantile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantile of an empty sample");
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument(fmt::format("quantile probability {} is outside [0, 1]", p));
  }
  // Hyndman & Fan type 7 (R's default): position h = (n - 1) p.
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= sorted.size()) return sorted.back();
  const double fraction = h - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[below + 1] - sorted[below]);
}

Summary summarise(std::span<const double> samples) {
  if (samples.empty()) throw std::invalid_argument("summarise: the sample is empty");
  require_finite(samples, "summarise");

  std::vector<double> sorted(samples.begin(), samples.end());
  std::sort(sorted.begin(), sorted.end());

  Summary summary;
  summary.count = sorted.size();
  const MeanVariance moments = mean_variance(samples);
  summary.mean = moments.mean;
  summary.sd = std::sqrt(moments.variance);  // NaN for a single sample
  if (summary.count >= 2) {
    const boost::math::students_t t_distribution(static_cast<double>(summary.count - 1));
    const double t_critical = boost::math::quantile(boost::math::complement(t_distribution, 0.025));
    const double half_width = t_critical * summary.sd / std::sqrt(static_cast<double>(summary.count));
    summary.ci95_low = summary.mean - half_width;
    summary.ci95_high = summary.mean + half_width;
  } else {
    summary.ci95_low = kNaN;
    summary.ci95_high = kNaN;
  }
  summary.min = sorted.front();
  summary.max = sorted.back();
  summary.q1 = quantile_sorted(sorted, 0.25);
  summary.median = quantile_sorted(sorted, 0.5);
  summary.q3 = quantile_sorted(sorted, 0.75);

  const double iqr = summary.q3 - summary.q1;
  const double low_fence = summary.q1 - 1.5 * iqr;
  const double high_fence = summary.q3 + 1.5 * iqr;
  // The sample is sorted: the whiskers are the first and last values inside the fences.
  const auto first_inside = std::lower_bound(sorted.begin(), sorted.end(), low_fence);
  const auto past_inside = std::upper_bound(sorted.begin(), sorted.end(), high_fence);
  summary.whisker_low = *first_inside;      // q1 itself is inside, so this exists
  summary.whisker_high = *(past_inside - 1);
  summary.outliers.assign(sorted.begin(), first_inside);
  summary.outliers.insert(summary.outliers.end(), past_inside, sorted.end());
  return summary;
}

WelchResult welch_t_test(std::span<const double> a, std::span<const double> b) {
  if (a.size() < 2 || b.size() < 2) {
    throw std::invalid_argument(fmt::format(
        "Welch t-test needs at least 2 values in each sample (got {} and {})", a.size(), b.size()));
  }
  require_finite(a, "Welch t-test, first sample");
  require_finite(b, "Welch t-test, second sample");

  const MeanVariance ma = mean_variance(a);
  const MeanVariance mb = mean_variance(b);
  const double na = static_cast<double>(a.size());
  const double nb = static_cast<double>(b.size());
  const double va_n = ma.variance / na;  // squared standard error of mean(a)
  const double vb_n = mb.variance / nb;
  const double standard_error_squared = va_n + vb_n;

  WelchResult result;
  result.mean_difference = ma.mean - mb.mean;
  if (standard_error_squared == 0.0) {
    // Both samples constant: no sampling variation, so the means are either
    // certainly equal or certainly different.
    result.degrees_of_freedom = kNaN;
    if (result.mean_difference == 0.0) {
      result.t = 0.0;
      result.p_two_tailed = 1.0;
    } else {
      result.t = std::copysign(std::numeric_limits<double>::infinity(), result.mean_difference);
      result.p_two_tailed = 0.0;
    }
    return result;
  }

  result.t = result.mean_difference / std::sqrt(standard_error_squared);
  // Welch–Satterthwaite.
  result.degrees_of_freedom = standard_error_squared * standard_error_squared /
                              (va_n * va_n / (na - 1.0) + vb_n * vb_n / (nb - 1.0));
  const boost::math::students_t t_distribution(result.degrees_of_freedom);
  // The complement (upper tail) keeps full relative precision for tiny p,
  // where 1 - cdf would round to 0.
  result.p_two_tailed =
      std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(t_distribution, std::abs(result.t))));
  return result;
}

std::string format_p_value(double p) {
  if (std::isnan(p)) return "n/a";
  if (p < 1e-4) return "<0.0001";
  return fmt::format("{:.4f}", p);
}

Share share_of(std::size_t successes, std::size_t trials) {
  if (successes > trials) {
    throw std::invalid_argument(
        fmt::format("share: {} successes out of only {} trials", successes, trials));
  }
  Share result;
  result.successes = successes;
  result.trials = trials;
  if (trials == 0) {
    result.share = result.ci95_low = result.ci95_high = kNaN;
    return result;
  }
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z = boost::math::quantile(boost::math::complement(boost::math::normal(), 0.025));
  // Wilson score interval.
  const double z2_n = z * z / n;
  const double centre = (p + z2_n / 2.0) / (1.0 + z2_n);
  const double half_width = z * std::sqrt(p * (1.0 - p) / n + z2_n / (4.0 * n)) / (1.0 + z2_n);
  result.share = p;
  result.ci95_low = std::max(0.0, centre - half_width);
  result.ci95_high = std::min(1.0, centre + half_width);
  return result;
}

}  // namespace forage::analysis
