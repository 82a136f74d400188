// forage evolve --distribution D --out DIR: evolve the 7 CPFA parameters with
// the GA (or an NLopt or pagmo optimiser) into a run directory.
#include <optional>

#include <fmt/format.h>

#include "core/run_lock.hpp"
#include "optimisers/evolution_run.hpp"
#include "ga/settings.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"
#include "tools/run_report.hpp"

namespace forage::tools {

namespace {

struct EvolveOptions {
  std::string distribution;
  std::string out;
  std::string ga_file;
  ScenarioOptions scenario;
  std::optional<std::uint64_t> seed;
  int threads = 0;
  bool resume = false;
  bool force = false;
  std::string optimizer = "ga";
};

int run_evolve(const EvolveOptions& options) {
  // Everything is read and checked before any simulation runs or any file is written.
  evaluators::EvolveRequest request;
  request.directory = options.out;
  request.threads = options.threads;
  request.resume = options.resume;
  request.force = options.force;
  evaluators::RunConfig& config = request.config;
  config.distribution = sim::parse_distribution(options.distribution);
  evaluators::check_optimizer(options.optimizer, "--optimizer");
  config.optimizer = options.optimizer;
  // One Overrides for both readers: each takes the keys it knows.
  Overrides overrides(options.scenario.settings);
  config.ga = options.ga_file.empty() ? ga::load_default_ga_settings(&overrides)
                                      : ga::load_ga_settings_file(options.ga_file, &overrides);
  config.scenario = load_scenario_options(options.scenario, overrides);
  evaluators::take_rescore_settings(overrides, config);
  std::vector<std::string> known = ga::ga_setting_keys();
  known.push_back("rescore_trials");
  known.push_back("rescore_finalists");
  for (const auto& key : sim::scenario_keys()) known.push_back(key);
  overrides.reject_unused(known);
  if (options.seed) config.ga.seed = *options.seed;
  evaluators::check_optimizer_population(options.optimizer, config.ga.population, "--optimizer");

  check_before_trials(config.scenario, {config.distribution}, options.threads);
  // Locked before the directory is looked at, so what prepare sees stays true.
  const RunLock lock(options.out, "forage evolve --out " + options.out, true);
  auto run = evaluators::EvolutionRun::prepare_evolve(request);
  if (!run.fresh())
    fmt::print("Resuming {} after generation {} of {}\n", options.out, run.state().generation,
               run.state().settings.generations);
  return report_run(run.execute());
}

}  // namespace

void add_evolve_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<EvolveOptions>();
  auto* command = app.add_subcommand(
      "evolve", "Evolve CPFA parameters for a distribution into a run directory (checkpointed every generation)");
  add_distribution_option(*command, options->distribution);
  command->add_option("--out,-o", options->out, "Run directory (created; the same command again continues the run in it; refused if it holds anything else)")->required();
  command->add_option("--ga", options->ga_file, "GA settings YAML file (default: the built-in params/ga.yaml)");
  add_scenario_options(*command, options->scenario);
  command->add_option("--seed", options->seed, "GA random seed (overrides the GA file's seed; same seed, same run)")
      ->check(seed_validator());
  add_threads_option(*command, options->threads);
  command->add_flag("--resume", options->resume, "Continue the run already in --out (if there is one)");
  command->add_flag("--force", options->force,
                    "Without --resume: start over in a non-empty --out. With --resume: accept a changed configuration");
  std::string optimizers;
  for (const auto& name : evaluators::optimizer_names()) optimizers += (optimizers.empty() ? "" : ", ") + name;
  command
      ->add_option("--optimizer", options->optimizer,
                   "forage's GA, its CMA-ES with uncertainty handling (uh-cmaes), random search, or another optimiser at the "
                   "same evaluation budget (NLopt baselines cannot be resumed; the others can): " + optimizers)
      ->capture_default_str();
  command->callback([options, &action] { action = [options] { return run_evolve(*options); }; });
}

}  // namespace forage::tools
