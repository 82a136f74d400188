#include "analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Core>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

#include "core/random.hpp"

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

namespace {

void require_pairs(std::span<const double> a, std::span<const double> b, const char* what, std::size_t minimum) {
  if (a.size() != b.size())
    throw std::invalid_argument(fmt::format("{}: the samples are not paired ({} and {} values)", what, a.size(), b.size()));
  if (a.size() < minimum)
    throw std::invalid_argument(fmt::format("{} needs at least {} pairs (got {})", what, minimum, a.size()));
  require_finite(a, what);
  require_finite(b, what);
}

std::vector<double> differences(std::span<const double> a, std::span<const double> b) {
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

// The two-tailed normal p value of z.
double normal_p(double z) {
  return std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), std::abs(z))));
}

}  // namespace

PairedTResult paired_t_test(std::span<const double> a, std::span<const double> b) {
  require_pairs(a, b, "paired t-test", 2);
  const auto d = differences(a, b);
  const MeanVariance moments = mean_variance(d);
  const double n = static_cast<double>(d.size());
  PairedTResult result;
  result.mean_difference = moments.mean;
  result.degrees_of_freedom = n - 1.0;
  const boost::math::students_t t_distribution(result.degrees_of_freedom);
  const double standard_error = std::sqrt(moments.variance / n);
  const double t_critical = boost::math::quantile(boost::math::complement(t_distribution, 0.025));
  result.ci95_low = moments.mean - t_critical * standard_error;
  result.ci95_high = moments.mean + t_critical * standard_error;
  if (standard_error == 0.0) {
    // Every difference the same: certainly zero or certainly not.
    result.t = moments.mean == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), moments.mean);
    result.p_two_tailed = moments.mean == 0.0 ? 1.0 : 0.0;
    return result;
  }
  result.t = moments.mean / standard_error;
  result.p_two_tailed =
      std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(t_distribution, std::abs(result.t))));
  return result;
}

double wilcoxon_smallest_p(std::size_t pairs, std::size_t comparisons) {
  const double one_test = std::min(1.0, 2.0 / std::ldexp(1.0, static_cast<int>(std::min<std::size_t>(pairs, 1000))));
  return std::min(1.0, static_cast<double>(std::max<std::size_t>(comparisons, 1)) * one_test);
}

std::size_t wilcoxon_pairs_needed(std::size_t comparisons, double alpha) {
  std::size_t pairs = 1;
  while (wilcoxon_smallest_p(pairs, comparisons) >= alpha && pairs < 1000) ++pairs;
  return pairs;
}

WilcoxonResult wilcoxon_signed_rank(std::span<const double> a, std::span<const double> b) {
  require_pairs(a, b, "Wilcoxon signed-rank test", 1);
  std::vector<double> d;
  for (const double value : differences(a, b))
    if (value != 0.0) d.push_back(value);
  WilcoxonResult result;
  result.nonzero = d.size();
  if (d.empty()) return result;  // no evidence either way: p = 1

  // Mid-ranks of |d|.
  std::vector<std::size_t> order(d.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return std::abs(d[x]) < std::abs(d[y]); });
  std::vector<double> rank(d.size());
  double tie_term = 0.0;  // sum of t^3 - t over groups of tied |d|
  for (std::size_t start = 0; start < order.size();) {
    std::size_t end = start + 1;
    while (end < order.size() && std::abs(d[order[end]]) == std::abs(d[order[start]])) ++end;
    const double mid = (static_cast<double>(start + 1) + static_cast<double>(end)) / 2.0;
    for (std::size_t k = start; k < end; ++k) rank[order[k]] = mid;
    const double t = static_cast<double>(end - start);
    tie_term += t * t * t - t;
    start = end;
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) result.w_plus += rank[i];

  const std::size_t n = d.size();
  const double nd = static_cast<double>(n);
  result.exact = tie_term == 0.0 && n <= 50;
  if (result.exact) {
    // counts[w] = number of sign patterns of ranks 1..n whose positive ranks sum to w.
    const std::size_t maximum = n * (n + 1) / 2;
    std::vector<double> counts(maximum + 1, 0.0);
    counts[0] = 1.0;
    for (std::size_t r = 1; r <= n; ++r)
      for (std::size_t w = maximum; w >= r; --w) counts[w] += counts[w - r];
    const auto w = static_cast<std::size_t>(std::llround(result.w_plus));
    double below = 0.0, above = 0.0;
    for (std::size_t k = 0; k <= maximum; ++k) {
      if (k <= w) below += counts[k];
      if (k >= w) above += counts[k];
    }
    const double total = std::ldexp(1.0, static_cast<int>(n));
    result.p_two_tailed = std::min(1.0, 2.0 * std::min(below, above) / total);
    return result;
  }
  const double centre = nd * (nd + 1.0) / 4.0;
  const double variance = nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tie_term / 48.0;
  const double offset = result.w_plus - centre;
  const double corrected = offset == 0.0 ? 0.0 : offset - std::copysign(0.5, offset);
  result.z = variance > 0.0 ? corrected / std::sqrt(variance) : 0.0;
  result.p_two_tailed = normal_p(result.z);
  return result;
}

std::vector<double> holm_adjust(std::span<const double> p_values) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p_values.size(); ++i)
    if (!std::isnan(p_values[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p_values[x] < p_values[y]; });
  std::vector<double> adjusted(p_values.size(), kNaN);
  const double m = static_cast<double>(order.size());
  double running = 0.0;
  for (std::size_t j = 0; j < order.size(); ++j) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(j)) * p_values[order[j]]));
    adjusted[order[j]] = running;
  }
  return adjusted;
}

namespace {

// Percentile interval of a statistic over bootstrap resamples of n indices.
template <typename Statistic>
Interval bootstrap_percentile(std::size_t n, std::uint64_t seed, int replicates, Statistic statistic) {
  if (replicates < 2) throw std::invalid_argument("bootstrap: at least 2 replicates");
  Random random(seed);
  std::vector<std::size_t> indices(n);
  std::vector<double> values(static_cast<std::size_t>(replicates));
  for (auto& value : values) {
    for (auto& index : indices) index = static_cast<std::size_t>(random.below(n));
    value = statistic(indices);
  }
  std::sort(values.begin(), values.end());
  return {quantile_sorted(values, 0.025), quantile_sorted(values, 0.975)};
}

}  // namespace

Interval bootstrap_mean_ci(std::span<const double> samples, std::uint64_t seed, int replicates) {
  if (samples.empty()) throw std::invalid_argument("bootstrap: the sample is empty");
  require_finite(samples, "bootstrap");
  return bootstrap_percentile(samples.size(), seed, replicates, [&](const std::vector<std::size_t>& indices) {
    double sum = 0.0;
    for (const auto index : indices) sum += samples[index];
    return sum / static_cast<double>(indices.size());
  });
}

Summary summarise_with_bootstrap_ci(std::span<const double> samples, std::uint64_t seed) {
  Summary summary = summarise(samples);
  if (summary.count >= 2) {
    const Interval ci = bootstrap_mean_ci(samples, seed);
    summary.ci95_low = ci.low;
    summary.ci95_high = ci.high;
  }
  return summary;
}

Difference paired_mean_difference(std::span<const double> a, std::span<const double> b, std::uint64_t seed,
                                  int replicates) {
  require_pairs(a, b, "paired difference", 1);
  const auto d = differences(a, b);
  Difference result;
  result.mean_difference = mean_variance(d).mean;
  result.ci95 = bootstrap_mean_ci(d, seed, replicates);
  return result;
}

Ratio paired_ratio_of_means(std::span<const double> a, std::span<const double> b, std::uint64_t seed,
                            int replicates, double if_no_denominator) {
  require_pairs(a, b, "paired ratio", 1);
  const auto ratio = [&](double numerator, double denominator) {
    return denominator > 0.0 ? numerator / denominator : if_no_denominator;
  };
  double a_sum = 0.0, b_sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) a_sum += a[i], b_sum += b[i];
  const auto n = static_cast<double>(a.size());
  Ratio result;
  result.ratio = ratio(a_sum / n, b_sum / n);
  result.ci95 = bootstrap_percentile(a.size(), seed, replicates, [&](const std::vector<std::size_t>& indices) {
    double a_resampled = 0.0, b_resampled = 0.0;
    for (const auto index : indices) a_resampled += a[index], b_resampled += b[index];
    return ratio(a_resampled, b_resampled);
  });
  return result;
}

namespace {

// P(U <= u) under the null for samples of sizes m and n without ties: the
// number of arrangements with U = k obeys f(m, n, k) = f(m - 1, n, k - n) +
// f(m, n - 1, k) (is the largest value from a or from b?); divided by C(m+n, m).
double exact_u_lower_tail(std::size_t m, std::size_t n, double u) {
  const std::size_t top = m * n;
  // ways[j][k]: arrangements of i values from a and j from b with U = k, for the current i.
  std::vector<std::vector<double>> ways(n + 1, std::vector<double>(top + 1, 0.0));
  for (std::size_t j = 0; j <= n; ++j) ways[j][0] = 1.0;  // i = 0: U is 0
  for (std::size_t i = 1; i <= m; ++i) {
    std::vector<std::vector<double>> next(n + 1, std::vector<double>(top + 1, 0.0));
    next[0][0] = 1.0;  // j = 0: U is 0
    for (std::size_t j = 1; j <= n; ++j)
      for (std::size_t k = 0; k <= i * j; ++k)
        next[j][k] = (k >= j ? ways[j][k - j] : 0.0) + next[j - 1][k];
    ways = std::move(next);
  }
  double below = 0.0, total = 0.0;
  for (std::size_t k = 0; k <= top; ++k) {
    total += ways[n][k];
    if (static_cast<double>(k) <= u) below += ways[n][k];
  }
  return below / total;
}

}  // namespace

MannWhitneyResult mann_whitney_u(std::span<const double> a, std::span<const double> b) {
  if (a.empty() || b.empty())
    throw std::invalid_argument(
        fmt::format("Mann-Whitney U test needs at least one value in each sample (got {} and {})", a.size(), b.size()));
  require_finite(a, "Mann-Whitney U test, first sample");
  require_finite(b, "Mann-Whitney U test, second sample");
  const double m = static_cast<double>(a.size()), n = static_cast<double>(b.size());
  MannWhitneyResult result;
  for (const double x : a)
    for (const double y : b) result.u += x > y ? 1.0 : (x == y ? 0.5 : 0.0);
  result.superiority = result.u / (m * n);

  // Tie groups of the pooled sample, for the exactness rule and the variance.
  std::vector<double> pooled(a.begin(), a.end());
  pooled.insert(pooled.end(), b.begin(), b.end());
  std::sort(pooled.begin(), pooled.end());
  double tie_sum = 0.0;
  for (std::size_t i = 0; i < pooled.size();) {
    std::size_t j = i;
    while (j < pooled.size() && pooled[j] == pooled[i]) ++j;
    const double t = static_cast<double>(j - i);
    tie_sum += t * t * t - t;
    i = j;
  }
  const double total = m + n;
  result.exact = tie_sum == 0.0 && pooled.size() < 50;
  if (result.exact) {
    const double lower = exact_u_lower_tail(a.size(), b.size(), result.u);
    // P(U >= u) = P(U <= mn - u) by symmetry.
    const double upper = exact_u_lower_tail(a.size(), b.size(), m * n - result.u);
    result.p_two_tailed = std::min(1.0, 2.0 * std::min(lower, upper));
    return result;
  }
  const double variance = m * n / 12.0 * ((total + 1.0) - tie_sum / (total * (total - 1.0)));
  const double centred = result.u - m * n / 2.0;
  if (!(variance > 0.0)) return result;  // every value tied: no evidence either way
  const double corrected = centred - (centred > 0.0 ? 0.5 : centred < 0.0 ? -0.5 : 0.0);
  result.z = corrected / std::sqrt(variance);
  result.p_two_tailed = normal_p(result.z);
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
