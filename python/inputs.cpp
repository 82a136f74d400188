// What a run is made of, from Python: the genome spec, strategies (files in and
// out) and scenarios. Every check is the command line's own (the same loaders).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "core/random.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "evaluators/output_schema.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "ga/algorithm.hpp"
#include "ga/settings.hpp"
#include "python/module.hpp"
#include "sim/strategy_library.hpp"

namespace py = pybind11;

namespace forage::python {

namespace {

py::dict genome_spec() {
  const ga::GenomeSpec& spec = evaluators::cpfa_genome_spec();
  py::list names, keys, draws;
  for (std::size_t g = 0; g < spec.genes().size(); ++g) {
    names.append(spec.genes()[g].name);
    keys.append(sim::cpfa_parameter_info()[g].key);
    draws.append(spec.genes()[g].draw == ga::InitialDraw::uniform ? "uniform" : "exponential");
  }
  py::array_t<double> rates(spec.size()), knees(spec.size());
  for (Eigen::Index g = 0; g < spec.size(); ++g) {
    rates.mutable_at(g) = spec.gene(g).rate;
    knees.mutable_at(g) = spec.gene(g).knee;
  }
  py::dict result;
  result["names"] = names;
  result["keys"] = keys;
  result["low"] = py::array_t<double>(spec.size(), spec.low().data());
  result["high"] = py::array_t<double>(spec.size(), spec.high().data());
  result["draw"] = draws;
  result["rate"] = rates;
  result["knee"] = knees;
  return result;
}

// The GA's default encoding, as spelled in params/ga.yaml.
std::string default_encoding() {
  return std::string(ga::encoding_names[static_cast<std::size_t>(ga::GaSettings().encoding)]);
}

// `count` genomes drawn as the GA draws its first generation with `encoding`, from Random(seed).
py::array_t<double> initial_genomes(py::ssize_t count, std::uint64_t seed, const std::string& encoding_name) {
  if (count < 0) throw py::value_error("count must be at least 0");
  const auto found = std::find(ga::encoding_names.begin(), ga::encoding_names.end(), encoding_name);
  if (found == ga::encoding_names.end())
    throw py::value_error(fmt::format("encoding '{}': expected natural or scaled", encoding_name));
  const auto encoding = static_cast<ga::Encoding>(found - ga::encoding_names.begin());
  const ga::GenomeSpec& spec = evaluators::cpfa_genome_spec();
  py::array_t<double> genomes({count, static_cast<py::ssize_t>(spec.size())});
  Random random(seed);
  Eigen::VectorXd genome(spec.size());
  auto view = genomes.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < count; ++i) {
    ga::draw_initial(spec, encoding, random, genome);
    for (Eigen::Index g = 0; g < spec.size(); ++g) view(i, g) = genome(g);
  }
  return genomes;
}

sim::StrategyFile load_strategy(const std::string& path_or_name) {
  return sim::find_strategy_option(path_or_name).file;  // names matched as on the command line
}

sim::StrategyFile cpfa_strategy(const py::array_t<double, py::array::c_style | py::array::forcecast>& genome,
                                const std::string& name, const std::string& evolved_for) {
  if (genome.ndim() != 1) throw py::value_error("genome: expected a 1-D array of the 7 CPFA parameters");
  if (!evolved_for.empty()) sim::parse_distribution(evolved_for, "evolved_for");
  sim::StrategyFile file;
  file.name = name;
  file.evolved_for = evolved_for;
  file.strategy = parameters_from_genome(genome.data(), genome.shape(0), "genome");
  return file;
}

const sim::CpfaParameters& cpfa_of(const sim::StrategyFile& file, const char* what) {
  const auto* parameters = std::get_if<sim::CpfaParameters>(&file.strategy);
  if (!parameters)
    throw py::value_error(fmt::format("{}: strategy {} is {}, not a CPFA parameter set", what, file.name,
                                      sim::algorithm_name(file.strategy)));
  return *parameters;
}

py::array_t<double> genome_of(const sim::CpfaParameters& parameters) {
  const Eigen::VectorXd genome = evaluators::genome_from_cpfa(parameters);
  return py::array_t<double>(genome.size(), genome.data());
}

py::dict strategy_parameters(const sim::StrategyFile& file) {
  py::dict result;
  if (const auto* cpfa = std::get_if<sim::CpfaParameters>(&file.strategy)) {
    const std::vector<double> values = sim::to_vector(*cpfa);
    for (std::size_t g = 0; g < values.size(); ++g) result[sim::cpfa_parameter_info()[g].key] = values[g];
  } else if (const auto* adma = std::get_if<sim::AdmaSettings>(&file.strategy)) {
    result["uniform_strategy"] = genome_of(adma->uniform_strategy);
    result["clustered_strategy"] = genome_of(adma->clustered_strategy);
    result["uniform_strategy_file"] = adma->uniform_strategy_file;
    result["clustered_strategy_file"] = adma->clustered_strategy_file;
    result["pickup_threshold"] = adma->pickup_threshold;
    result["nest_threshold"] = adma->nest_threshold;
    // The reading (docs/model.md section 6, "Readings"), by the ADMA file's
    // keys; a key the reading does not use is None, as the file refuses it.
    const bool gate = adma->response == sim::AdmaResponse::gate;
    const bool radius = adma->pickup_radius > 0.0;
    const bool recent = adma->nest_window > 0.0;
    result["response"] = gate ? "gate" : "hill";
    result["response_exponent"] = gate ? py::object(py::none()) : py::object(py::float_(adma->response_exponent));
    result["pickup_count"] = gate ? py::object(py::float_(adma->pickup_count)) : py::object(py::none());
    result["nest_count"] = gate ? py::object(py::float_(adma->nest_count)) : py::object(py::none());
    result["pickup_region"] = radius ? "radius" : "survey";
    result["pickup_radius"] = radius ? py::object(py::float_(adma->pickup_radius)) : py::object(py::none());
    result["nest_stimulus"] = recent ? "recent" : "active";
    result["nest_window"] = recent ? py::object(py::float_(adma->nest_window)) : py::object(py::none());
    result["nest_returns_to_uniform"] = adma->nest_returns_to_uniform;
  }
  return result;
}

std::string strategy_yaml(const sim::StrategyFile& file) {
  return sim::cpfa_strategy_to_yaml(file.name, file.evolved_for, cpfa_of(file, "to_yaml"), file.provenance);
}

// Written atomically; an existing file is kept unless `overwrite` (as `forage export`).
void save_strategy(const sim::StrategyFile& file, const std::string& path, bool overwrite) {
  const std::string text = evaluators::strategy_file_head() + strategy_yaml(file);
  check_output_path(path, "path");
  if (std::filesystem::exists(path) && !overwrite)
    throw InputError(fmt::format("path {}: the file exists; nothing was written (pass overwrite=True)", path));
  write_file_atomically(path, text);
}

std::string strategy_repr(const sim::StrategyFile& file) {
  return fmt::format("forage.Strategy(name='{}', algorithm='{}')", file.name, sim::algorithm_name(file.strategy));
}

// A keyword value as the text `--set key=value` would carry.
std::string setting_text(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();  // shortest round trip
  return py::str(value).cast<std::string>();
}

sim::Scenario make_scenario(const std::string& file, const py::kwargs& settings) {
  std::vector<std::string> assignments;
  for (const auto& [key, value] : settings)
    assignments.push_back(py::str(key).cast<std::string>() + "=" + setting_text(value));
  try {
    Overrides overrides(assignments);
    sim::Scenario scenario = sim::load_scenario(file, &overrides);
    overrides.reject_unused(sim::scenario_keys());
    return scenario;
  } catch (const InputError& error) {
    // The checks are the command line's; the message names the keyword, not --set.
    std::string message = error.what();
    for (std::size_t at = 0; (at = message.find("--set ", at)) != std::string::npos;) message.erase(at, 6);
    throw InputError("Scenario: " + message);
  }
}

py::dict scenario_settings(const sim::Scenario& scenario) {
  const auto& whole = sim::scenario_whole_number_keys();
  const auto& text_keys = sim::scenario_text_keys();
  py::dict result;
  for (const auto& entry : YAML::Load(sim::scenario_to_yaml(scenario))) {
    const std::string key = entry.first.Scalar(), value = entry.second.Scalar();
    if (std::find(text_keys.begin(), text_keys.end(), key) != text_keys.end())
      result[key.c_str()] = value;
    else if (std::find(whole.begin(), whole.end(), key) != whole.end())
      result[key.c_str()] = std::stoll(value);
    else
      result[key.c_str()] = std::stod(value);
  }
  return result;
}

}  // namespace

sim::CpfaParameters parameters_from_genome(const double* values, py::ssize_t count, const std::string& where) {
  const ga::GenomeSpec& spec = evaluators::cpfa_genome_spec();
  if (count != spec.size())
    throw py::value_error(fmt::format("{}: expected {} values (the CPFA parameters {}), got {}", where, spec.size(),
                                      fmt::join(spec.names(), ", "), count));
  for (Eigen::Index g = 0; g < spec.size(); ++g) {
    const double value = values[g];
    if (!std::isfinite(value) || value < spec.low()(g) || value > spec.high()(g))
      throw py::value_error(fmt::format("{}: {} = {} is outside its bounds [{}, {}]", where, spec.gene(g).name, value,
                                        spec.low()(g), spec.high()(g)));
  }
  return sim::cpfa_from_vector(std::vector<double>(values, values + count));
}

const sim::Scenario& scenario_or_default(const py::object& scenario) {
  static const sim::Scenario default_scenario = sim::default_scenario();
  if (scenario.is_none()) return default_scenario;
  if (py::isinstance<sim::Scenario>(scenario)) return scenario.cast<const sim::Scenario&>();
  throw py::type_error(fmt::format("scenario: expected a forage.Scenario, got {} (write scenario=forage.Scenario(...), "
                                   "for example forage.Scenario(duration=60))",
                                   py::str(py::type::of(scenario).attr("__name__")).cast<std::string>()));
}

void bind_inputs(py::module_& module) {
  module.def("genome_spec", &genome_spec,
             "The CPFA genome: gene names (symbols), strategy-file keys, low and high bounds, initial draw and its "
             "rate, and the knee of the scaled encoding (0: linear), in genome order.");
  module.def("initial_genomes", &initial_genomes, py::arg("count"), py::arg("seed") = 1,
             py::arg("encoding") = default_encoding(),
             "count x 7 genomes drawn as forage's GA draws its first generation, from the given seed: encoding "
             "'scaled' (the GA's default) draws uniformly on the logarithmic-near-zero scale of p_r, omega, "
             "lambda_id and lambda_pd (uniform elsewhere); 'natural' is the initial draw of docs/model.md section 4 (uniform within bounds; "
             "lambda_id and lambda_pd exponential).");
  module.def("distributions", &sim::distribution_names, "The resource distribution names.");
  module.def(
      "trial_seeds",
      [](std::uint64_t seed, int trials) {
        if (trials < 0) throw py::value_error("trials must be at least 0");
        const auto seeds = evaluators::trial_seeds(seed, trials);
        return py::array_t<std::uint64_t>(static_cast<py::ssize_t>(seeds.size()), seeds.data());
      },
      py::arg("seed"), py::arg("trials"),
      "The seed of each trial of evaluate(..., seed=seed) (and of `forage evaluate --seed`): pass one to trace().");

  py::class_<sim::StrategyFile>(module, "Strategy",
                                "What a swarm runs: a CPFA parameter set, ADMA settings or DDSA. Made by "
                                "load_strategy() or cpfa_strategy().")
      .def_readonly("name", &sim::StrategyFile::name)
      .def_readonly("evolved_for", &sim::StrategyFile::evolved_for)
      .def_property_readonly("algorithm", [](const sim::StrategyFile& file) { return sim::algorithm_name(file.strategy); })
      .def_property_readonly(
          "genome", [](const sim::StrategyFile& file) { return genome_of(cpfa_of(file, "genome")); },
          "The 7 CPFA parameters in genome order (CPFA strategies only).")
      .def_property_readonly("parameters", &strategy_parameters,
                             "CPFA: the parameters by strategy-file key; ADMA: its two genomes, thresholds and reading "
                             "(response, response_exponent, pickup_count, nest_count, pickup_region, pickup_radius, "
                             "nest_stimulus, nest_window, nest_returns_to_uniform; None where the reading has no "
                             "such setting).")
      .def("to_yaml", &strategy_yaml, "The strategy file's text (CPFA strategies).")
      .def("save", &save_strategy, py::arg("path"), py::arg("overwrite") = false,
           "Write the strategy file atomically; an existing file is refused unless overwrite=True.")
      .def("__repr__", &strategy_repr);
  module.def("load_strategy", &load_strategy, py::arg("path_or_name"),
             "A strategy file, or a shipped name (CPFA_u, CPFA_c, CPFA_p, CPFA_j, CPFA_m, adma, ddsa), resolved as "
             "`forage evaluate` does.");
  module.def("cpfa_strategy", &cpfa_strategy, py::arg("genome"), py::arg("name") = "CPFA_python",
             py::arg("evolved_for") = "", "A CPFA strategy from a genome (7 values within the genome_spec() bounds).");

  py::class_<sim::Scenario>(module, "Scenario",
                            "Every setting of the simulated world. Scenario() is the default; Scenario(file) reads a "
                            "scenario file; keywords override settings (Scenario(robots=6, duration=120)), checked "
                            "as `--set key=value` is.")
      .def(py::init(&make_scenario), py::arg("file") = "")
      .def_property_readonly("settings", &scenario_settings, "Every setting by name.")
      .def("to_yaml", &sim::scenario_to_yaml, "The scenario as a scenario file's text.")
      .def("__repr__", [](const sim::Scenario& scenario) {
        return fmt::format("forage.Scenario({})", py::repr(scenario_settings(scenario)).cast<std::string>());
      });
}

}  // namespace forage::python
