// forage argos-xml STRATEGY -d D: the ARGoS experiment file for the same
// scenario, strategy and distribution (the cross-check, docs/fidelity.md).
#include <cstdio>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "interop/argos_experiment.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct ArgosXmlOptions {
  std::string strategy;
  std::string distribution;
  ScenarioOptions scenario;
  interop::ArgosExperimentOptions experiment;
  std::string out;
};

int run_argos_xml(ArgosXmlOptions options) {
  const auto [found, distribution, scenario, overrides] =
      load_strategy_run_inputs(options.strategy, options.distribution, options.scenario);
  const auto& file = found.file;
  if (!options.out.empty()) check_output_path(options.out, "--out");
  options.experiment.generated_by =
      fmt::format("Made by forage 0.1.0 (forage argos-xml {} -d {}); see docs/fidelity.md", options.strategy,
                  options.distribution);
  const auto xml = interop::argos_experiment_xml(scenario, file, distribution, options.experiment);
  if (options.out.empty())
    fmt::print("{}", xml);
  else
    write_file_atomically(options.out, xml);
  return 0;
}

}  // namespace

void add_argos_xml_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ArgosXmlOptions>();
  auto* command = app.add_subcommand(
      "argos-xml", "Write the ARGoS 3 experiment file (CPFA-ARGoS or DDSA-ARGoS) for a strategy and distribution");
  command->add_option("strategy", options->strategy, "A CPFA set (file or shipped name like CPFA_u) or ddsa")
      ->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  command->add_option("--seed", options->experiment.seed, "ARGoS's random_seed")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{4294967295}));
  command->add_option("--library-dir", options->experiment.library_directory,
                      "Directory of the plugin's libraries (default: the lab's build/source/CPFA or build/source/DSA)");
  command->add_option("--ddsa-ticks-per-second", options->experiment.ddsa_ticks_per_second,
                      "DDSA-ARGoS's ticks per second (it needs 32 to meet its 1 cm tolerance)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command->add_option("--ddsa-searcher-gap", options->experiment.ddsa_searcher_gap,
                      "DDSA-ARGoS's SearcherGap in metres (the lab's files: 0.18)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->add_option("--out,-o", options->out, "Write the XML to this file (default: standard output)");
  command->footer("Example: forage argos-xml CPFA_u -d clustered --seed 3 --out cpfa_u_clustered_3.argos");
  command->callback([options, &action] { action = [options] { return run_argos_xml(*options); }; });
}

}  // namespace forage::tools
