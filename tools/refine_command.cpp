// forage refine STRATEGY --distribution D: NLopt local refinement of a CPFA set
// on fixed seeds, then before/after measured on fresh seeds.
#include <fmt/format.h>

#include "analysis/statistics.hpp"
#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/names.hpp"
#include "core/progress_bar.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/output_schema.hpp"
#include "optimisers/evolution_run.hpp"
#include "optimisers/local_refinement.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct RefineOptions {
  std::string strategy;
  std::string distribution;
  ScenarioOptions scenario;
  evaluators::RefinementSettings settings;
  int threads = 0;
  std::string out;
  std::string name;
  bool force = false;
};

std::string refined_name(const RefineOptions& options, const std::string& original) {
  return options.name.empty() ? original + "_refined" : options.name;
}

int run_refine(const RefineOptions& options) {
  // Everything is read and checked before any trial runs or any file is written.
  const auto found = find_strategy_option(options.strategy);
  const std::string& path = found.path;
  const auto& file = found.file;
  if (!std::holds_alternative<sim::CpfaParameters>(file.strategy))
    throw InputError(fmt::format("{}: refine needs a CPFA strategy file, this one is {}", path,
                                 sim::algorithm_name(file.strategy)));
  const auto distribution = sim::parse_distribution(options.distribution);
  Overrides overrides(options.scenario.settings);
  const auto scenario = load_scenario_options(options.scenario, overrides);
  overrides.reject_unused(sim::scenario_keys());
  if (!options.out.empty()) {
    if (const std::string problem = name_problem(refined_name(options, file.name)); !problem.empty())
      throw InputError(fmt::format("--name {}: {}", shell_quoted(refined_name(options, file.name)), problem));
    check_output_path(options.out, "--out");
    if (std::filesystem::exists(options.out) && !options.force)
      throw InputError(fmt::format("--out {}: the file exists; nothing was done (pass --force to overwrite it)",
                                   options.out));
  }
  if (options.settings.algorithm != "bobyqa" && options.settings.algorithm != "sbplx")
    throw InputError(fmt::format("--optimizer {}: expected nlopt:LN_BOBYQA or nlopt:LN_SBPLX", options.settings.algorithm));
  check_before_trials(scenario, {distribution}, options.threads);

  const auto runner = evaluators::make_trial_runner(options.threads);
  const auto& settings = options.settings;
  ProgressBar progress(fmt::format("refine {} ({})", file.name, settings.algorithm), settings.budget);
  const auto result = evaluators::refine_cpfa(scenario, distribution, std::get<sim::CpfaParameters>(file.strategy),
                                              settings, *runner, [&](int, double best) {
                                                progress.set_status(fmt::format("best {:.2f}", best));
                                                progress.advance();
                                              });
  progress.finish();

  const auto& info = sim::cpfa_parameter_info();
  const auto before = sim::to_vector(result.original), after = sim::to_vector(result.refined);
  fmt::print("{} refined with {} on {} ({} evaluations x {} fixed seeds, seed {})\n", file.name, settings.algorithm,
             options.distribution, result.evaluations, settings.trials, settings.seed);
  fmt::print("  {:<10} {:>12} {:>12}\n", "parameter", "original", "refined");
  for (std::size_t g = 0; g < info.size(); ++g)
    fmt::print("  {:<10} {:>12.6g} {:>12.6g}\n", info[g].symbol, before[g], after[g]);
  fmt::print("On the {} optimisation seeds (optimistic: the refined set was chosen on them):\n", settings.trials);
  fmt::print("  original {:.2f}  refined {:.2f}\n", result.original_fixed_fitness, result.refined_fixed_fitness);
  fmt::print("On {} fresh seeds (the fair comparison):\n", settings.report_trials);
  const auto line = [](const char* label, const analysis::Summary& s) {
    fmt::print("  {:<9} mean {:.2f}  SD {:.2f}  95% CI [{:.2f}, {:.2f}]\n", label, s.mean, s.sd, s.ci95_low,
               s.ci95_high);
  };
  line("original", result.original_summary);
  line("refined", result.refined_summary);
  fmt::print("  difference {:+.2f}, Welch t = {:.3f}, df = {:.1f}, two-tailed p = {}{}\n",
             result.welch.mean_difference, result.welch.t, result.welch.degrees_of_freedom,
             analysis::format_p_value(result.welch.p_two_tailed),
             result.welch.p_two_tailed < 0.05 ? " (significant at 0.05)" : " (not significant at 0.05)");

  if (!options.out.empty()) {
    sim::Provenance provenance;
    provenance.distribution = options.distribution;
    provenance.scenario = evaluators::describe_scenario(scenario);
    provenance.seed = fmt::format("{}", settings.seed);
    provenance.generation = "";
    provenance.fitness = fmt::format("{}", result.refined_summary.mean);
    provenance.source = fmt::format("forage refine {} --optimizer {} --budget {} --trials {} (fitness: mean on {} "
                                    "fresh seeds; original {})",
                                    path, settings.algorithm == "sbplx" ? "nlopt:LN_SBPLX" : "nlopt:LN_BOBYQA",
                                    settings.budget, settings.trials,
                                    settings.report_trials, result.original_summary.mean);
    const std::string name = refined_name(options, file.name);
    write_file_atomically(options.out, evaluators::strategy_file_head(command_line()) +
                                           sim::cpfa_strategy_to_yaml(name, options.distribution, result.refined,
                                                                      provenance));
    fmt::print("Refined set written to {}\n", options.out);
  }
  return 0;
}

}  // namespace

void add_refine_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<RefineOptions>();
  auto* command = app.add_subcommand(
      "refine", "NLopt local refinement (BOBYQA or Sbplx) of a CPFA set, reported on fresh seeds");
  command->add_option("strategy", options->strategy, "CPFA strategy file or shipped name (e.g. CPFA_u)")->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  auto& settings = options->settings;
  command->add_option("--budget", settings.budget, "Objective evaluations (each = --trials simulations)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  // Spelled as evolve's --optimizer (nlopt:NAME), one way in every command.
  command
      ->add_option_function<std::string>(
          "--optimizer",
          [&settings](const std::string& optimizer) { settings.algorithm = optimizer == "nlopt:LN_SBPLX" ? "sbplx" : "bobyqa"; },
          "NLopt local optimizer: nlopt:LN_BOBYQA (default) or nlopt:LN_SBPLX")
      ->check(CLI::IsMember({"nlopt:LN_BOBYQA", "nlopt:LN_SBPLX"}));
  command->add_option("--trials,-n", settings.trials, "Fixed trial seeds the objective averages over")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--report-trials", settings.report_trials, "Fresh seeds for the before/after report")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  command->add_option("--initial-step", settings.initial_step, "First step as a fraction of each parameter's range")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 0.5));
  add_seed_option(*command, settings.seed);
  add_threads_option(*command, options->threads);
  command->add_option("--out", options->out, "Write the refined set to this strategy file");
  command->add_option("--name", options->name, "Name in the written file (default: the original's name + _refined)");
  command->add_flag("--force", options->force, "Overwrite an existing --out file");
  command->callback([options, &action] { action = [options] { return run_refine(*options); }; });
}

}  // namespace forage::tools
