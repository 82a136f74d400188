// Running the simulator from Python: evaluate() (a batch of strategies on the
// trials of `forage evaluate`, in parallel, the GIL released) and trace() (one
// trial step by step, the swarm sampled for plotting).
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "evaluators/strategy_evaluation.hpp"
#include "evaluators/trial_runner.hpp"
#include "python/module.hpp"
#include "sim/shown_state.hpp"
#include "sim/world.hpp"

namespace py = pybind11;

namespace forage::python {

namespace {

using GenomeArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The strategies of a call: a Strategy, a sequence of them, or genomes (one
// row of 7 CPFA parameters each, or a single row).
std::vector<sim::Strategy> strategies_from(const py::object& given) {
  std::vector<sim::Strategy> strategies;
  if (py::isinstance<sim::StrategyFile>(given)) {
    strategies.push_back(given.cast<const sim::StrategyFile&>().strategy);
    return strategies;
  }
  if ((py::isinstance<py::list>(given) || py::isinstance<py::tuple>(given)) && py::len(given) > 0 &&
      py::isinstance<sim::StrategyFile>(given.cast<py::sequence>()[0])) {
    for (const auto& item : given.cast<py::sequence>()) {
      if (!py::isinstance<sim::StrategyFile>(item))
        throw py::value_error("strategies: a list must hold only forage.Strategy objects (or pass genomes as an array)");
      strategies.push_back(item.cast<const sim::StrategyFile&>().strategy);
    }
    return strategies;
  }
  const auto genomes = GenomeArray::ensure(given);
  if (!genomes) throw py::value_error("strategies: expected a forage.Strategy, a list of them, or an N x 7 array of genomes");
  if (genomes.ndim() == 1) {
    strategies.emplace_back(parameters_from_genome(genomes.data(), genomes.shape(0), "genome"));
    return strategies;
  }
  if (genomes.ndim() != 2) throw py::value_error("genomes: expected an N x 7 array (one genome per row)");
  for (py::ssize_t row = 0; row < genomes.shape(0); ++row)
    strategies.emplace_back(
        parameters_from_genome(genomes.data(row, 0), genomes.shape(1), fmt::format("genome {} (row {})", row, row)));
  return strategies;
}

// One N x trials array per RunResult field, named as the --csv columns.
py::dict results_as_arrays(const std::vector<sim::RunResult>& results, py::ssize_t rows, py::ssize_t trials) {
  const auto column = [&](auto field, auto zero) {
    py::array_t<decltype(zero)> array({rows, trials});
    auto view = array.template mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < rows; ++i)
      for (py::ssize_t t = 0; t < trials; ++t)
        view(i, t) = static_cast<decltype(zero)>(field(results[static_cast<std::size_t>(i * trials + t)]));
    return array;
  };
  py::dict arrays;
  arrays["delivered"] = column([](const sim::RunResult& r) { return r.resources_delivered; }, std::int64_t{});
  arrays["deliveries_per_minute"] = column([](const sim::RunResult& r) { return r.deliveries_per_minute; }, 0.0);
  arrays["collisions"] = column([](const sim::RunResult& r) { return r.collisions; }, std::int64_t{});
  arrays["pheromones_laid"] = column([](const sim::RunResult& r) { return r.pheromones_laid; }, std::int64_t{});
  arrays["site_fidelity_returns"] =
      column([](const sim::RunResult& r) { return r.site_fidelity_returns; }, std::int64_t{});
  arrays["distance_driven"] = column([](const sim::RunResult& r) { return r.distance_driven; }, 0.0);
  arrays["uniform_strategy_choices"] =
      column([](const sim::RunResult& r) { return r.uniform_strategy_choices; }, std::int64_t{});
  arrays["clustered_strategy_choices"] =
      column([](const sim::RunResult& r) { return r.clustered_strategy_choices; }, std::int64_t{});
  arrays["initially_isolated_resources"] =
      column([](const sim::RunResult& r) { return r.initially_isolated_resources; }, std::int64_t{});
  arrays["initial_resources"] = column([](const sim::RunResult& r) { return r.initial_resources; }, std::int64_t{});
  arrays["delivery_hash"] = column([](const sim::RunResult& r) { return r.delivery_hash; }, std::uint64_t{});
  py::list placed;
  for (const auto& result : results) placed.append(result.placed_distribution);
  arrays["placed_distribution"] = py::module_::import("numpy").attr("array")(placed).attr("reshape")(rows, trials);
  return arrays;
}

py::dict evaluate(const py::object& given, const std::string& distribution_name, int trials, std::uint64_t seed,
                  int threads, const py::object& scenario_object) {
  // Everything is checked and copied while holding the GIL; the trials run without it.
  const sim::Distribution distribution = sim::parse_distribution(distribution_name, "distribution");
  if (trials < 1) throw py::value_error(fmt::format("trials = {}: expected at least 1", trials));
  if (threads < 0 || threads > 1024) throw py::value_error(fmt::format("threads = {}: expected 0 to 1024", threads));
  const sim::Scenario scenario = scenario_or_default(scenario_object);
  const std::vector<sim::Strategy> strategies = strategies_from(given);
  const std::vector<std::uint64_t> seeds = evaluators::trial_seeds(seed, trials);
  std::vector<evaluators::TrialTask> tasks;
  tasks.reserve(strategies.size() * seeds.size());
  for (const auto& strategy : strategies)  // strategy-major, as --csv and CpfaProblem order them
    for (const std::uint64_t trial_seed : seeds) tasks.push_back({&strategy, distribution, trial_seed});
  std::vector<sim::RunResult> results;
  {
    py::gil_scoped_release release;
    evaluators::OpenMpTrialRunner runner(threads);
    results = runner.run(scenario, tasks);
  }
  return results_as_arrays(results, static_cast<py::ssize_t>(strategies.size()), trials);
}

py::dict result_as_dict(const sim::RunResult& result) {
  py::dict values;
  values["delivered"] = result.resources_delivered;
  values["deliveries_per_minute"] = result.deliveries_per_minute;
  values["collisions"] = result.collisions;
  values["pheromones_laid"] = result.pheromones_laid;
  values["site_fidelity_returns"] = result.site_fidelity_returns;
  values["distance_driven"] = result.distance_driven;
  values["uniform_strategy_choices"] = result.uniform_strategy_choices;
  values["clustered_strategy_choices"] = result.clustered_strategy_choices;
  values["initially_isolated_resources"] = result.initially_isolated_resources;
  values["initial_resources"] = result.initial_resources;
  values["placed_distribution"] = result.placed_distribution;
  values["delivery_hash"] = result.delivery_hash;
  return values;
}

py::array_t<double> resource_positions(const sim::ResourceField& resources) {
  std::vector<double> xy;
  for (int index = 0; index < resources.placed(); ++index)
    if (resources.present(index)) xy.insert(xy.end(), {resources.x(index), resources.y(index)});
  py::array_t<double> array({static_cast<py::ssize_t>(xy.size() / 2), py::ssize_t{2}});
  std::copy(xy.begin(), xy.end(), array.mutable_data());
  return array;
}

py::dict trace(const py::object& given, const std::string& distribution_name, std::uint64_t seed, int trial,
               std::optional<double> interval, const py::object& scenario_object) {
  if (trial < 0) throw py::value_error(fmt::format("trial = {}: expected 0 or more (the first trial is 0)", trial));
  const sim::Distribution distribution = sim::parse_distribution(distribution_name, "distribution");
  const std::vector<sim::Strategy> strategies = strategies_from(given);
  if (strategies.size() != 1) throw py::value_error("trace: expected one strategy (or one genome)");
  // The clock the run uses: DDSA brings its own.
  const sim::Scenario scenario = sim::effective_scenario(scenario_or_default(scenario_object), strategies[0]);
  const auto every =
      interval ? static_cast<std::int64_t>(std::llround(*interval * scenario.ticks_per_second)) : std::int64_t{1};
  if (interval && (!(*interval > 0) || every < 1))
    throw py::value_error(fmt::format("interval = {}: expected at least one tick ({} s), or None for every tick",
                                      *interval, 1.0 / scenario.ticks_per_second));

  // `seed` is a base seed, as everywhere else: the run is evaluate()'s trial `trial`.
  sim::World world(scenario, strategies[0], distribution, evaluators::trial_seeds(seed, trial + 1).back());
  py::dict trace;
  trace["resources_start"] = resource_positions(world.resources());
  const std::size_t robots = static_cast<std::size_t>(world.robot_count());
  std::vector<double> time, x, y, heading;
  std::vector<std::uint8_t> state;
  std::vector<std::int64_t> delivered;
  const auto sample = [&] {
    time.push_back(world.time());
    delivered.push_back(world.resources_delivered());
    for (int robot = 0; robot < world.robot_count(); ++robot) {
      x.push_back(world.robot_x(robot));
      y.push_back(world.robot_y(robot));
      heading.push_back(world.robot_heading(robot));
      // The replay's and the viewer's states (sim/shown_state.hpp, docs/replay-format.md).
      state.push_back(static_cast<std::uint8_t>(sim::shown_state(world.robot_activity(robot), world.robot_carrying(robot))));
    }
  };
  {
    py::gil_scoped_release release;
    sample();
    const std::int64_t end = world.scenario().total_ticks();  // DDSA brings its own clock
    while (world.tick() < end && !world.finished()) {
      world.run_until(std::min(end, world.tick() + every));
      sample();
    }
  }
  const auto samples = static_cast<py::ssize_t>(time.size());
  const auto robot_count = static_cast<py::ssize_t>(robots);
  const auto matrix = [&](const auto& values) {
    using Value = typename std::decay_t<decltype(values)>::value_type;
    py::array_t<Value> array({samples, robot_count});
    std::copy(values.begin(), values.end(), array.mutable_data());
    return array;
  };
  trace["time"] = py::array_t<double>(samples, time.data());
  trace["x"] = matrix(x);
  trace["y"] = matrix(y);
  trace["heading"] = matrix(heading);
  trace["state"] = matrix(state);
  trace["delivered"] = py::array_t<std::int64_t>(samples, delivered.data());
  trace["resources_end"] = resource_positions(world.resources());
  trace["ticks_per_second"] = scenario.ticks_per_second;
  trace["arena_size"] = scenario.arena_size;
  trace["nest_radius"] = scenario.nest_radius;
  trace["result"] = result_as_dict(sim::final_result(world));
  return trace;
}

}  // namespace

void bind_runs(py::module_& module) {
  module.def("evaluate", &evaluate, py::arg("strategies"), py::arg("distribution"), py::arg("trials") = 10,
             py::arg("seed") = 1, py::arg("threads") = 0, py::arg("scenario") = py::none(),
             "Run every strategy (an N x 7 array of CPFA genomes, a Strategy or a list of them) on the trials of "
             "`forage evaluate --trials T --seed S` (trial t uses trial_seeds(seed, trials)[t]), in parallel with the "
             "GIL released. Returns a dict of N x trials arrays, one per --csv column (delivered, collisions, ...), "
             "bit-identical to the command line's at any thread count.");
  module.def("trace", &trace, py::arg("strategy"), py::arg("distribution"), py::arg("seed") = 1,
             py::arg("trial") = 0, py::arg("interval") = 1.0, py::arg("scenario") = py::none(),
             "Trial `trial` (0-based) of evaluate(strategy, distribution, seed=seed), the same run, sampled every "
             "`interval` simulated seconds, or every tick with interval=None (and at the end): "
             "time (T), x, y, heading, state (T x robots; as a replay's: 0 searching, 1 travelling, 2 returning, 3 carrying), "
             "delivered (T), "
             "resources_start and resources_end (K x 2), ticks_per_second (the run's clock: DDSA brings its own), "
             "arena_size, nest_radius, and the run's result (as "
             "evaluate()'s columns).");
}

}  // namespace forage::python
