// The comparison statistics of `forage compare`, for samples from Python.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "analysis/statistics.hpp"
#include "python/module.hpp"

namespace py = pybind11;

namespace forage::python {

namespace {

using Sample = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::span<const double> values_of(const Sample& sample, const char* what) {
  if (sample.ndim() != 1) throw py::value_error(std::string(what) + ": expected a 1-D sample");
  return {sample.data(), static_cast<std::size_t>(sample.shape(0))};
}

py::dict summarise(const Sample& sample, std::uint64_t seed) {
  const analysis::Summary summary = analysis::summarise_with_bootstrap_ci(values_of(sample, "sample"), seed);
  py::dict result;
  result["count"] = summary.count;
  result["mean"] = summary.mean;
  result["sd"] = summary.sd;
  result["ci95_low"] = summary.ci95_low;
  result["ci95_high"] = summary.ci95_high;
  result["min"] = summary.min;
  result["max"] = summary.max;
  result["median"] = summary.median;
  result["q1"] = summary.q1;
  result["q3"] = summary.q3;
  result["whisker_low"] = summary.whisker_low;
  result["whisker_high"] = summary.whisker_high;
  result["outliers"] = summary.outliers;
  return result;
}

py::dict welch_t_test(const Sample& a, const Sample& b) {
  const analysis::WelchResult test = analysis::welch_t_test(values_of(a, "a"), values_of(b, "b"));
  py::dict result;
  result["t"] = test.t;
  result["degrees_of_freedom"] = test.degrees_of_freedom;
  result["p_two_tailed"] = test.p_two_tailed;
  result["mean_difference"] = test.mean_difference;
  return result;
}

py::dict share_of(std::size_t successes, std::size_t trials) {
  const analysis::Share share = analysis::share_of(successes, trials);
  py::dict result;
  result["successes"] = share.successes;
  result["trials"] = share.trials;
  result["share"] = share.share;
  result["ci95_low"] = share.ci95_low;
  result["ci95_high"] = share.ci95_high;
  return result;
}

}  // namespace

void bind_statistics(py::module_& module) {
  module.def("summarise", &summarise, py::arg("sample"), py::arg("seed") = 1,
             "Mean, SD (n - 1), 95% CI of the mean (bootstrap percentile, 10000 resamples drawn with `seed`: the "
             "interval `forage evaluate` and `forage compare` give), min, max, quartiles (type 7, as "
             "numpy.percentile), Tukey whiskers and outliers: the figures of `forage compare`'s tables and box plots.");
  module.def("welch_t_test", &welch_t_test, py::arg("a"), py::arg("b"),
             "Welch's two-sample t-test of mean(a) against mean(b): t, degrees_of_freedom, p_two_tailed, "
             "mean_difference.");
  module.def("share_of", &share_of, py::arg("successes"), py::arg("trials"),
             "A share with its Wilson score 95% interval.");
  module.def("format_p_value", &analysis::format_p_value, py::arg("p"), "A p value as `forage compare` prints it.");
}

}  // namespace forage::python
