// The run directory of forage evolve / resume: start, resume, one generation after another, and the files written after each.
#include "optimisers/evolution_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "analysis/plots.hpp"
#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/progress_bar.hpp"
#include "core/random.hpp"
#include "core/names.hpp"
#include "core/run_directory.hpp"
#include "core/run_lock.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "optimisers/nlopt_baseline.hpp"
#include "evaluators/output_schema.hpp"
#include "optimisers/pagmo_optimizer.hpp"
#include "ga/checkpoint.hpp"
#include "ga/history.hpp"
#include "ga/uh_cmaes.hpp"

namespace forage::evaluators {

namespace fs = std::filesystem;

namespace {

bool is_nlopt(const std::string& optimizer) { return optimizer.rfind("nlopt:", 0) == 0; }
bool is_pagmo(const std::string& optimizer) { return optimizer.rfind("pagmo:", 0) == 0; }

}  // namespace

// ---------------------------------------------------------------------------
// Configuration text

const std::vector<std::string>& optimizer_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all{"ga", "uh-cmaes", "random", "nlopt:GN_ESCH", "nlopt:GN_CRS2_LM", "nlopt:GN_ISRES"};
    for (const auto& algorithm : pagmo_algorithm_names()) all.push_back("pagmo:" + algorithm);
    return all;
  }();
  return names;
}

void check_optimizer(const std::string& optimizer, const std::string& where) {
  const auto& names = optimizer_names();
  if (std::find(names.begin(), names.end(), optimizer) != names.end()) return;
  throw InputError(fmt::format("{}: unknown optimizer '{}'; expected one of {}", where, optimizer,
                               fmt::join(names, ", ")));
}

void check_optimizer_population(const std::string& optimizer, int population, const std::string& where) {
  check_optimizer(optimizer, where);
  if (is_pagmo(optimizer))
    check_pagmo_algorithm(optimizer.substr(6), population, static_cast<int>(cpfa_genome_spec().size()), where);
}

void take_rescore_settings(Overrides& overrides, RunConfig& config) {
  overrides.take_whole_number("rescore_trials", 2, 100000, config.rescore_trials);
  overrides.take_whole_number("rescore_finalists", 1, 100000, config.rescore_finalists);
}

std::int64_t optimizer_evaluations_per_generation(const std::string& optimizer, const ga::GaSettings& settings) {
  if (optimizer == "ga") return ga::evaluations_per_generation(settings);
  // uh-cmaes: its first generation's (lambda + lambda_r) x trials; later ones vary with the noise.
  if (optimizer == "uh-cmaes")
    return static_cast<std::int64_t>(settings.population + ga::uh_cmaes_reevaluated(settings.population)) *
           settings.trials;
  return static_cast<std::int64_t>(settings.population) * settings.trials;
}

ga::StopReason run_optimizer(const std::string& optimizer, ga::Problem& problem, ga::GaState& state,
                             const std::function<bool(const ga::GaState&)>& after_generation) {
  if (optimizer != "ga" && state.settings.adaptive_trials > 0)
    throw InputError(fmt::format("adaptive_trials={}: only the GA (--optimizer ga) races its genomes; {} runs every "
                                 "genome on every trial (set adaptive_trials=0)",
                                 state.settings.adaptive_trials, optimizer));
  if (optimizer == "ga") {
    ga::GeneticAlgorithm algorithm(std::move(state));
    const ga::StopReason reason = algorithm.run(problem, after_generation);
    state = algorithm.state();
    return reason;
  }
  if (optimizer == "uh-cmaes") return ga::run_uh_cmaes(problem, state, after_generation);
  if (optimizer == "random") {
    ga::RandomSearch search(std::move(state));
    const ga::StopReason reason = search.run(problem, after_generation);
    state = search.state();
    return reason;
  }
  if (is_pagmo(optimizer)) return run_pagmo_optimizer(optimizer.substr(6), problem, state, after_generation);
  if (is_nlopt(optimizer)) return run_nlopt_baseline(optimizer.substr(6), problem, state, after_generation);
  throw std::invalid_argument("unknown optimizer " + optimizer);
}

std::string run_context(const RunConfig& config) {
  std::string text = fmt::format("distribution: {}\noptimizer: {}\nrescore_trials: {}\nrescore_finalists: {}\n",
                                 sim::distribution_name(config.distribution), config.optimizer, config.rescore_trials,
                                 config.rescore_finalists);
  return text + sim::scenario_to_yaml(config.scenario);
}

std::string run_config_text(const RunConfig& config) {
  return ga::config_text(ga::GaState::start(config.ga, run_context(config)));
}

std::vector<std::string> run_config_keys() {
  std::vector<std::string> keys = ga::ga_setting_keys();
  keys.push_back("distribution");
  keys.push_back("optimizer");
  keys.push_back("rescore_trials");
  keys.push_back("rescore_finalists");
  for (const auto& key : sim::scenario_keys()) keys.push_back(key);
  return keys;
}

RunConfig parse_run_config(const std::string& text, const std::string& source) {
  // The flat key: value text becomes one Overrides set read by both the GA
  // and the scenario reader (exactly how --set reaches them), so the values
  // are checked by the same code as every other input.
  const YAML::Node root = parse_yaml_mapping(text, source);
  std::vector<std::string> assignments;
  for (const auto& entry : root) {
    if (!entry.second.IsScalar() || entry.second.Scalar().empty())
      throw_input_error(source, entry.first.Mark().line + 1,
                        fmt::format("'{}' must be a single value", entry.first.Scalar()));
    assignments.push_back(entry.first.Scalar() + "=" + entry.second.Scalar());
  }
  RunConfig config;
  try {
    Overrides overrides(assignments);
    config.ga = ga::load_default_ga_settings(&overrides);
    config.scenario = sim::default_scenario(&overrides);
    const std::string* distribution = overrides.take("distribution");
    if (!distribution) throw InputError("missing 'distribution'");
    config.distribution = sim::parse_distribution(*distribution, "distribution");
    if (const std::string* optimizer = overrides.take("optimizer")) config.optimizer = *optimizer;
    check_optimizer(config.optimizer, "optimizer");
    take_rescore_settings(overrides, config);
    overrides.reject_unused(run_config_keys());
  } catch (const InputError& error) {
    std::string message = error.what();
    for (std::size_t at = 0; (at = message.find("--set ", at)) != std::string::npos;) message.erase(at, 6);
    throw InputError(fmt::format("{}: {}", source, message));
  }
  return config;
}

OutputProvenance evolution_provenance(const RunConfig& config) {
  OutputProvenance provenance;
  provenance.command = command_line();
  provenance.scenario_source = describe_scenario(config.scenario);
  provenance.scenario = config.scenario;
  provenance.seeds = fmt::format(
      "GA seed {}: the GA's xoshiro256** stream draws every generation's trial seeds; re-scoring trial t uses "
      "derive_seed(derive_seed({}, {:#x}), t)",
      config.ga.seed, config.ga.seed, kRescoreStream);
  return provenance;
}

std::string run_config_yaml(const RunConfig& config) {
  return provenance_comment(evolution_provenance(config)) + "# forage evolve: the resolved configuration of this run (GA settings, distribution, optimizer,\n"
         "# scenario). `forage resume` compares it with checkpoint.bin and refuses a changed key unless\n"
         "# --force; to run more generations use `forage resume DIR --generations G` instead of editing.\n" +
         run_config_text(config);
}

std::string describe_scenario(const sim::Scenario& scenario) {
  const auto lines = [](const std::string& text) {
    std::vector<std::string> result;
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      result.push_back(text.substr(start, end - start));
      start = end == std::string::npos ? text.size() : end + 1;
    }
    return result;
  };
  const auto given = lines(sim::scenario_to_yaml(scenario));
  const auto defaults = lines(sim::scenario_to_yaml(sim::default_scenario()));
  std::string changed;
  for (std::size_t i = 0; i < given.size(); ++i) {  // past the defaults' lines: resources_file and its hash
    if (i < defaults.size() && given[i] == defaults[i]) continue;
    std::string entry = given[i];
    const std::size_t colon = entry.find(": ");
    if (colon != std::string::npos) entry.replace(colon, 2, "=");
    changed += (changed.empty() ? "" : ", ") + entry;
  }
  return changed.empty() ? "default scenario" : "default scenario with " + changed;
}

constexpr const char* kConfigFile = "config.yaml";  // written before the first checkpoint

RunPaths::RunPaths(const std::string& directory_path)
    : directory(directory_path),
      config((fs::path(directory_path) / kConfigFile).string()),
      checkpoint((fs::path(directory_path) / "checkpoint.bin").string()),
      history((fs::path(directory_path) / "history.csv").string()),
      best((fs::path(directory_path) / "best.yaml").string()),
      fitness_png((fs::path(directory_path) / "fitness.png").string()),
      rescored((fs::path(directory_path) / "rescored.csv").string()) {}

// ---------------------------------------------------------------------------
// Re-scoring

std::vector<std::uint64_t> rescore_seeds(const RunConfig& config) {
  const std::uint64_t base = derive_seed(config.ga.seed, kRescoreStream);
  std::vector<std::uint64_t> seeds;
  for (int t = 0; t < config.rescore_trials; ++t) seeds.push_back(derive_seed(base, static_cast<std::uint64_t>(t)));
  return seeds;
}

namespace {

bool same_genome(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.array() == b.array()).all();
}

std::vector<RescoredCandidate> candidates_of(const RunConfig& config, const ga::GaState& state) {
  std::vector<RescoredCandidate> candidates;
  const auto add = [&](std::string source, int generation, const Eigen::VectorXd& genome, double fitness) {
    for (const auto& known : candidates)
      if (same_genome(known.genome, genome)) return;
    candidates.push_back({std::move(source), generation, genome, fitness, {}});
  };
  for (const auto& row : state.history)
    add(fmt::format("best of generation {}", row.generation + 1), row.generation + 1, row.best_genome, row.best);
  const auto& population = state.population;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(population.fitness.size()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return population.fitness(a) > population.fitness(b); });
  const std::size_t finalists = std::min(order.size(), static_cast<std::size_t>(config.rescore_finalists));
  for (std::size_t rank = 0; rank < finalists; ++rank)
    add(fmt::format("final generation rank {}", rank + 1), state.generation,
        population.genomes.row(order[rank]).transpose(), population.fitness(order[rank]));
  return candidates;
}

double simulated_hours(std::int64_t evaluations, double trial_seconds) {
  return static_cast<double>(evaluations) * trial_seconds / 3600.0;
}

// history.csv's cost columns: the simulated hours of the generation's trials
// and of the run so far, so that runs (with or without adaptive trials, or
// other optimisers) can be compared at equal simulated time.
std::vector<ga::ExtraColumn> history_cost_columns(const ga::GaState& state, double trial_seconds) {
  std::vector<ga::ExtraColumn> columns = {{"generation_simulated_hours", {}}, {"simulated_hours", {}}};
  std::int64_t before = 0;
  for (const auto& row : state.history) {
    columns[0].cells.push_back(fmt::format("{}", simulated_hours(row.evaluations - before, trial_seconds)));
    columns[1].cells.push_back(fmt::format("{}", simulated_hours(row.evaluations, trial_seconds)));
    before = row.evaluations;
  }
  return columns;
}

// history.csv's re-scored columns: each generation's best genome's re-scored
// mean and 95% CI (empty before the run stops).
std::vector<ga::ExtraColumn> history_rescored_columns(const ga::GaState& state, const Rescoring* rescoring) {
  std::vector<ga::ExtraColumn> columns = {{"rescored_mean", {}}, {"rescored_ci95_low", {}}, {"rescored_ci95_high", {}}};
  for (const auto& row : state.history) {
    const RescoredCandidate* match = nullptr;
    if (rescoring)
      for (const auto& candidate : rescoring->candidates)
        if (same_genome(candidate.genome, row.best_genome)) match = &candidate;
    columns[0].cells.push_back(match ? fmt::format("{}", match->rescored.mean) : "");
    columns[1].cells.push_back(match ? fmt::format("{}", match->rescored.ci95_low) : "");
    columns[2].cells.push_back(match ? fmt::format("{}", match->rescored.ci95_high) : "");
  }
  return columns;
}

}  // namespace

Rescoring rescore_candidates(const RunConfig& config, const ga::GaState& state, TrialRunner& runner,
                             const std::function<void()>& on_trial_done) {
  Rescoring rescoring;
  rescoring.generation = state.generation;
  rescoring.seed = derive_seed(config.ga.seed, kRescoreStream);
  rescoring.trials = config.rescore_trials;
  rescoring.candidates = candidates_of(config, state);
  if (rescoring.candidates.empty()) return rescoring;
  const auto seeds = rescore_seeds(config);
  Eigen::MatrixXd genomes(static_cast<Eigen::Index>(rescoring.candidates.size()), cpfa_genome_spec().size());
  for (std::size_t i = 0; i < rescoring.candidates.size(); ++i)
    genomes.row(static_cast<Eigen::Index>(i)) = rescoring.candidates[i].genome.transpose();
  CpfaProblem problem(config.scenario, config.distribution, runner);
  if (on_trial_done) problem.set_on_trial_done(on_trial_done);
  Eigen::MatrixXd scores;
  ga::evaluate_checked(problem, genomes, seeds, scores);
  for (std::size_t i = 0; i < rescoring.candidates.size(); ++i) {
    const Eigen::VectorXd row = scores.row(static_cast<Eigen::Index>(i)).transpose();
    rescoring.candidates[i].rescored = analysis::summarise_with_bootstrap_ci(
        std::span<const double>(row.data(), row.size()), derive_seed(config.ga.seed, kRescoreBootstrapStream));
    if (rescoring.candidates[i].rescored.mean > rescoring.candidates[rescoring.chosen].rescored.mean)
      rescoring.chosen = i;
  }
  return rescoring;
}

std::string rescoring_csv(const Rescoring& rescoring, const std::vector<std::string>& gene_names) {
  std::string csv = "candidate,source,generation,evolution_fitness,rescored_mean,rescored_sd,rescored_ci95_low,"
                    "rescored_ci95_high,rescored_trials,rescore_seed,chosen";
  for (const auto& name : gene_names) {
    csv += ',';
    csv += name;
  }
  csv += "\n";
  for (std::size_t i = 0; i < rescoring.candidates.size(); ++i) {
    const auto& c = rescoring.candidates[i];
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}", i + 1, c.source, c.generation, c.evolution_fitness,
                       c.rescored.mean, c.rescored.sd, c.rescored.ci95_low, c.rescored.ci95_high, rescoring.trials,
                       rescoring.seed, i == rescoring.chosen ? 1 : 0);
    for (Eigen::Index g = 0; g < c.genome.size(); ++g) csv += fmt::format(",{}", c.genome(g));
    csv += "\n";
  }
  return csv;
}

namespace {

// Every character of `text` is the number (a recorded value read back exactly).
std::optional<double> whole_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (*end != '\0') return std::nullopt;
  return value;
}

// A recorded row is the candidate it stands for, its genome to the bit.
bool row_is_candidate(const std::vector<std::string>& fields, const RescoredCandidate& candidate) {
  if (fields[1] != candidate.source || fields[2] != fmt::format("{}", candidate.generation) ||
      fields[3] != fmt::format("{}", candidate.evolution_fitness))
    return false;
  for (Eigen::Index g = 0; g < candidate.genome.size(); ++g)
    if (fields[11 + static_cast<std::size_t>(g)] != fmt::format("{}", candidate.genome(g))) return false;
  return true;
}

}  // namespace

std::optional<Rescoring> recorded_rescoring(const RunConfig& config, const ga::GaState& state, const std::string& csv) {
  Rescoring rescoring;
  rescoring.generation = state.generation;
  rescoring.seed = derive_seed(config.ga.seed, kRescoreStream);
  rescoring.trials = config.rescore_trials;
  rescoring.candidates = candidates_of(config, state);
  const std::string header = rescoring_csv(Rescoring{}, state.gene_names);
  // Only forage writes it: an edited or damaged file is not believed (the
  // re-scoring, deterministic, is then done again).
  if (check_rows_hash(csv) != RowsHash::matches) return std::nullopt;
  const std::vector<std::string> rows = csv_lines(csv);
  if (rows.empty() || rows.front() + "\n" != header || rows.size() != rescoring.candidates.size() + 1) return std::nullopt;
  const std::size_t columns = csv_fields(rows.front()).size();
  std::optional<std::size_t> chosen;
  for (std::size_t i = 0; i < rescoring.candidates.size(); ++i) {
    const auto fields = csv_fields(rows[i + 1]);
    auto& candidate = rescoring.candidates[i];
    if (fields.size() != columns || fields[0] != fmt::format("{}", i + 1) || !row_is_candidate(fields, candidate) ||
        fields[8] != fmt::format("{}", rescoring.trials) || fields[9] != fmt::format("{}", rescoring.seed))
      return std::nullopt;
    const auto mean = whole_number(fields[4]), sd = whole_number(fields[5]), low = whole_number(fields[6]),
               high = whole_number(fields[7]);
    if (!mean || !sd || !low || !high) return std::nullopt;
    constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
    auto& summary = candidate.rescored;
    summary.count = static_cast<std::size_t>(rescoring.trials);
    summary.mean = *mean;
    summary.sd = *sd;
    summary.ci95_low = *low;
    summary.ci95_high = *high;
    summary.min = summary.max = summary.median = summary.q1 = summary.q3 = unknown;
    summary.whisker_low = summary.whisker_high = unknown;
    if (fields[10] == "1") chosen = i;
    // The choice rescore_candidates makes: the first of the highest means.
    if (candidate.rescored.mean > rescoring.candidates[rescoring.chosen].rescored.mean) rescoring.chosen = i;
  }
  if (chosen != rescoring.chosen) return std::nullopt;
  return rescoring;
}

std::int64_t evolution_trials_left(const RunConfig& config, int generations_done) {
  const std::int64_t generations_left = std::max(0, config.ga.generations - generations_done);
  const std::int64_t rescoring =
      static_cast<std::int64_t>(config.ga.generations + config.rescore_finalists) * config.rescore_trials;
  return generations_left * optimizer_evaluations_per_generation(config.optimizer, config.ga) + rescoring;
}

std::string describe_rescored(const analysis::Summary& rescored) {
  return fmt::format("re-scored {:.2f} [{:.2f}, {:.2f}] (95% CI) over {} fresh trials", rescored.mean,
                     rescored.ci95_low, rescored.ci95_high, rescored.count);
}

namespace {

std::string describe_changes(const std::vector<ga::ConfigChange>& changes) {
  std::string text;
  for (const auto& change : changes) text += fmt::format("\n  {}: {} -> {}", change.key, change.before, change.after);
  return text;
}

std::string changed_key_list(const std::vector<ga::ConfigChange>& changes) {
  std::string text;
  for (const auto& change : changes) text += (text.empty() ? "" : ", ") + change.key;
  return text;
}

}  // namespace

// ---------------------------------------------------------------------------
// Preparing a run (all checks, no writes)

EvolutionRun::EvolutionRun(RunPaths paths, RunConfig config, ga::GaState state, int threads, bool fresh,
                           bool start_over)
    : paths_(std::move(paths)),
      config_(std::move(config)),
      state_(std::move(state)),
      threads_(threads),
      fresh_(fresh),
      start_over_(start_over) {}

// A checkpoint whose checksum is right can still hold genomes this problem
// cannot run (written by another build, or crafted): refuse it at load, not
// generations later.
static void check_genomes(const ga::GaState& state, const std::string& source) {
  if (state.generation == 0) return;
  const ga::GenomeSpec& spec = cpfa_genome_spec();
  if (state.gene_names != spec.names())
    throw_input_error(source, 0, "the checkpoint's genes are not the 7 CPFA parameters (not a forage evolve run?)");
  const auto refuse = [&](const std::string& which) {
    throw_input_error(source, 0, fmt::format("{} has a gene outside its bounds (a damaged or foreign checkpoint)", which));
  };
  for (Eigen::Index row = 0; row < state.population.genomes.rows(); ++row)
    if (!spec.contains(state.population.genomes.row(row).transpose()))
      refuse(fmt::format("genome {} of the population", row));
  if (!spec.contains(state.best_genome)) refuse("the best genome");
  for (const auto& history_row : state.history)
    if (!spec.contains(history_row.best_genome)) refuse(fmt::format("generation {}'s best genome", history_row.generation));
}

// The configuration a checkpoint was written with; NLopt runs cannot go on.
static RunConfig resumable_config(const ga::GaState& state, const RunPaths& paths, const std::string& directory) {
  check_genomes(state, paths.checkpoint);
  RunConfig saved = parse_run_config(ga::config_text(state), paths.checkpoint);
  if (is_nlopt(saved.optimizer))
    throw InputError(fmt::format("{}: the run used --optimizer {}, whose state NLopt cannot save: it cannot be "
                                 "resumed (start it again with forage evolve --force)",
                                 directory, saved.optimizer));
  return saved;
}

EvolutionRun EvolutionRun::prepare_evolve(const EvolveRequest& request) {
  RunPaths paths(request.directory);
  const RunConfig& config = request.config;
  check_optimizer_population(config.optimizer, config.ga.population, "--optimizer");
  ga::GaState fresh_state = ga::GaState::start(config.ga, run_context(config));
  // Not started, or killed (or out of disk space) before its first checkpoint:
  // the same command starts it afresh; nothing of a generation is lost.
  if (holds_only_startup_files(request.directory, {kConfigFile}))
    return EvolutionRun(paths, config, std::move(fresh_state), request.threads, true, false);

  if (!request.resume) {
    if (request.force) return EvolutionRun(paths, config, std::move(fresh_state), request.threads, true, true);
    std::string what = "holds files";
    if (fs::exists(paths.checkpoint)) {
      try {
        const ga::GaState saved = ga::load_checkpoint(paths.checkpoint);
        // The same command again (after a kill, a full disk, a signal) continues the run it started.
        if (ga::changed_config_keys(ga::config_text(saved), run_config_text(config)).empty())
          return prepare_evolve({request.directory, config, request.threads, true, false});
        what = fmt::format("holds a run of another configuration with {} generations done", saved.generation);
      } catch (const InputError&) {
        what = "holds a run (its checkpoint is unreadable)";
      }
    }
    throw InputError(fmt::format(
        "--out {}: the directory is not empty (it {}); nothing was changed. Use --resume to continue it, --force to "
        "start over in it, or another --out",
        request.directory, what));
  }

  if (!fs::exists(paths.checkpoint))
    throw InputError(fmt::format("--resume: {} is not empty but has no checkpoint.bin to resume from; nothing was "
                                 "changed (use --force without --resume to start over in it)",
                                 request.directory));
  ga::GaState state = ga::load_checkpoint(paths.checkpoint);
  const RunConfig saved = resumable_config(state, paths, request.directory);
  const auto changes = ga::changed_config_keys(ga::config_text(state), run_config_text(config));
  EvolutionRun run(paths, saved, std::move(state), request.threads, false, false);
  if (!changes.empty()) {
    if (!request.force)
      throw InputError(fmt::format(
          "--resume {}: the configuration differs from the run's checkpoint in {} (checkpoint -> now):{}\nnothing was "
          "changed; pass --force to continue with the new configuration (the result will then differ from an "
          "uninterrupted run), or use `forage resume {} --generations G` to run more generations",
          request.directory, changed_key_list(changes), describe_changes(changes), shell_quoted(request.directory)));
    if (config.optimizer != saved.optimizer)
      throw InputError(fmt::format("--optimizer {}: the run used --optimizer {}; the optimizer of a run cannot be changed",
                                   config.optimizer, saved.optimizer));
    run.state_.settings = config.ga;
    run.state_.context = run_context(config);
    run.config_ = config;
    run.notes_.push_back(fmt::format("--force: continuing with changed {}", changed_key_list(changes)));
  }
  return run;
}

EvolutionRun EvolutionRun::prepare_resume(const ResumeRequest& request) {
  RunPaths paths(request.directory);
  if (!fs::is_directory(request.directory))
    throw InputError(fmt::format("forage resume {}: no such run directory", request.directory));
  if (!fs::exists(paths.checkpoint) && fs::exists(paths.config) && holds_only_startup_files(request.directory, {kConfigFile})) {
    // Stopped before its first checkpoint: config.yaml says what to start.
    const RunConfig config = parse_run_config(read_whole_file(paths.config, kMaxYamlFileBytes), paths.config);
    check_optimizer_population(config.optimizer, config.ga.population, paths.config);
    EvolutionRun run(paths, config, ga::GaState::start(config.ga, run_context(config)), request.threads, true, false);
    if (request.generations) {
      run.state_.settings.generations = *request.generations;
      run.config_.ga.generations = *request.generations;
    }
    return run;
  }
  if (!fs::exists(paths.checkpoint))
    throw InputError(fmt::format("forage resume {}: no checkpoint.bin in it (not a forage evolve run directory?)",
                                 request.directory));
  ga::GaState state = ga::load_checkpoint(paths.checkpoint);
  const RunConfig saved = resumable_config(state, paths, request.directory);
  EvolutionRun run(paths, saved, std::move(state), request.threads, false, false);

  // config.yaml is for people; if someone edited it, say what changed.
  if (fs::exists(paths.config)) {
    const RunConfig edited = parse_run_config(read_whole_file(paths.config, kMaxYamlFileBytes), paths.config);
    const auto changes = ga::changed_config_keys(ga::config_text(run.state_), run_config_text(edited));
    if (!changes.empty()) {
      if (!request.force)
        throw InputError(fmt::format(
            "{}: differs from the run's checkpoint in {} (checkpoint -> config.yaml):{}\nnothing was changed; undo the "
            "edit, pass --force to continue with the edited configuration (the result will then differ from an "
            "uninterrupted run), or use --generations G to run more generations",
            paths.config, changed_key_list(changes), describe_changes(changes)));
      if (edited.optimizer != saved.optimizer)
        throw InputError(fmt::format("{}: the optimizer of a run cannot be changed ({} -> {})", paths.config,
                                     saved.optimizer, edited.optimizer));
      run.state_.settings = edited.ga;
      run.state_.context = run_context(edited);
      run.config_ = edited;
      run.notes_.push_back(fmt::format("--force: continuing with the edited {}", changed_key_list(changes)));
    }
  }
  if (request.generations) {
    if (*request.generations < run.state_.generation)
      throw InputError(fmt::format("--generations {}: the run has already completed {} generations",
                                   *request.generations, run.state_.generation));
    run.state_.settings.generations = *request.generations;
    run.config_.ga.generations = *request.generations;
  }
  return run;
}

// ---------------------------------------------------------------------------
// Outputs

std::string best_strategy_yaml(const std::string& name, const RunConfig& config, const ga::GaState& state,
                               const std::string& source, const Rescoring* rescoring) {
  sim::Provenance provenance;
  provenance.distribution = sim::distribution_name(config.distribution);
  provenance.scenario = describe_scenario(config.scenario);
  provenance.seed = fmt::format("{}", config.ga.seed);
  Eigen::VectorXd genome = state.best_genome;
  std::string chosen_by = "the best score of any generation";
  if (rescoring && !rescoring->candidates.empty()) {
    const auto& chosen = rescoring->candidates[rescoring->chosen];
    genome = chosen.genome;
    provenance.generation = fmt::format("{}", chosen.generation);
    provenance.fitness = fmt::format("{}", chosen.evolution_fitness);
    provenance.rescored_mean = fmt::format("{}", chosen.rescored.mean);
    provenance.rescored_ci95_low = fmt::format("{}", chosen.rescored.ci95_low);
    provenance.rescored_ci95_high = fmt::format("{}", chosen.rescored.ci95_high);
    provenance.rescored_trials = fmt::format("{}", rescoring->trials);
    provenance.rescored_seed = fmt::format("{}", rescoring->seed);
    chosen_by = fmt::format("the best re-scored mean of {} candidates ({})", rescoring->candidates.size(),
                            chosen.source);
  } else {
    provenance.generation = fmt::format("{}", state.best_generation + 1);
    provenance.fitness = fmt::format("{}", state.best_fitness);
  }
  provenance.source = fmt::format("{} (optimizer {}, {} generations of population {} completed, fitness = mean "
                                  "resources delivered over {} trials of its generation; chosen by {})",
                                  source, config.optimizer, state.generation, config.ga.population, config.ga.trials,
                                  chosen_by);
  return sim::cpfa_strategy_to_yaml(name, sim::distribution_name(config.distribution), cpfa_from_genome(genome),
                                    provenance);
}

void EvolutionRun::write_outputs(const ga::GaState& state, const Rescoring* rescoring) const {
  save_checkpoint(paths_.checkpoint, state);  // first: the one file a resume needs
  if (state.generation == 0) return;
  const std::string head = provenance_comment(evolution_provenance(config_));
  std::vector<ga::ExtraColumn> columns = history_cost_columns(state, config_.scenario.duration);
  for (auto& column : history_rescored_columns(state, rescoring)) columns.push_back(std::move(column));
  write_file_atomically(paths_.history, head + ga::history_csv(state.history, state.gene_names, columns));
  // Without the command: a run, its resume and its MPI twin write the same
  // best.yaml (config.yaml beside it records the command).
  write_file_atomically(paths_.best, strategy_file_head() +
                        best_strategy_yaml(fmt::format("CPFA_evolved_{}", sim::distribution_name(config_.distribution)),
                                           config_, state, fmt::format("forage evolve --out {}", shell_quoted(paths_.directory)),
                                           rescoring));
  std::vector<double> x, best, mean, best_so_far;
  double running = 0.0;
  for (const auto& row : state.history) {
    x.push_back(row.generation + 1);
    best.push_back(row.best);
    mean.push_back(row.mean);
    running = best_so_far.empty() ? row.best : std::max(running, row.best);
    best_so_far.push_back(running);
  }
  analysis::line_plot(fmt::format("CPFA evolved on {} ({})", sim::distribution_name(config_.distribution),
                                  config_.optimizer == "ga" ? "GA" : config_.optimizer),
                      is_nlopt(config_.optimizer) ? "block of population evaluations" : "generation",
                      fmt::format("resources delivered (mean of {} trials)", config_.ga.trials), x,
                      {{"best", best}, {"mean", mean}, {"best so far", best_so_far}}, paths_.fitness_png);
  // Last: rescored.csv marks the run finished (docs/outputs.md, "Run directory
  // states"), so a kill before it leaves a run the same command finishes.
  if (rescoring)
    write_file_atomically(paths_.rescored, with_rows_hash(head + rescoring_csv(*rescoring, state.gene_names)));
}

RunOutcome EvolutionRun::execute() {
  RunOutcome outcome;
  outcome.paths = paths_;
  outcome.notes = notes_;
  fs::create_directories(paths_.directory);
  if (start_over_)
    for (const auto& path : {paths_.checkpoint, paths_.history, paths_.best, paths_.fitness_png, paths_.config})
      fs::remove(path);
  write_file_atomically(paths_.config, run_config_yaml(config_));
  save_checkpoint(paths_.checkpoint, state_);

  const auto runner = make_trial_runner(threads_);
  CpfaProblem problem(config_.scenario, config_.distribution, *runner);
  const ga::GaSettings& settings = state_.settings;
  const std::int64_t remaining = static_cast<std::int64_t>(std::max(0, settings.generations - state_.generation)) *
                                 optimizer_evaluations_per_generation(config_.optimizer, settings);
  set_interrupt_hint(fmt::format("forage: the last completed generation is saved. Continue with: forage resume {}\n",
                                 shell_quoted(paths_.directory)));
  ProgressBar progress(fmt::format("evolve {} on {}", config_.optimizer, sim::distribution_name(config_.distribution)),
                       remaining);
  problem.set_on_trial_done([&progress] { progress.advance(); });
  const auto after_generation = [&](const ga::GaState& state) {
    write_outputs(state);
    ++outcome.generations_run;
    const ga::HistoryRow& row = state.history.back();
    progress.set_status(fmt::format("generation {}/{} best {:.1f} mean {:.1f} ({:.0f} eval/s)", state.generation,
                                    state.settings.generations, row.best, row.mean, row.evaluations_per_second));
    return !stop_requested();  // a warning signal (SIGUSR1/2) stops here, with this generation saved
  };

  try {
    outcome.state = state_;
    outcome.stop_reason = run_optimizer(config_.optimizer, problem, outcome.state, after_generation);
  } catch (...) {
    // A signal abandoned the generation in progress (NLopt rethrows it as its
    // own forced_stop): the checkpoint on disk is the last complete one.
    if (!interrupt_requested()) throw;
    progress.finish();
    outcome.state = ga::load_checkpoint(paths_.checkpoint);
    outcome.stop_reason = ga::StopReason::requested;
    outcome.interrupted = true;
    return outcome;
  }
  progress.finish();
  outcome.interrupted = outcome.stop_reason == ga::StopReason::requested &&
                        outcome.state.generation < outcome.state.settings.generations;
  if (!outcome.interrupted && outcome.state.generation > 0) {
    // The run stopped: re-score its candidates on fresh seeds and choose best.yaml by that.
    ProgressBar rescore_progress("re-scoring candidates on fresh seeds",
                                 static_cast<std::int64_t>(config_.rescore_trials) *
                                     static_cast<std::int64_t>(candidates_of(config_, outcome.state).size()));
    outcome.rescoring = rescore_candidates(config_, outcome.state, *runner, [&] { rescore_progress.advance(); });
    rescore_progress.finish();
    write_outputs(outcome.state, &*outcome.rescoring);
  } else if (outcome.generations_run == 0) {
    write_outputs(outcome.state);  // refresh derived files
  }
  if (outcome.stop_reason == ga::StopReason::requested && !outcome.interrupted)
    outcome.stop_reason = ga::StopReason::generations;
  return outcome;
}

// ---------------------------------------------------------------------------
// Export

std::string exported_distribution(const std::string& directory) {
  const RunPaths paths(directory);
  if (!fs::is_directory(directory)) throw InputError(fmt::format("forage export {}: no such run directory", directory));
  if (!fs::exists(paths.checkpoint))
    throw InputError(fmt::format("forage export {}: no checkpoint.bin in it (not a forage evolve run directory?)",
                                 directory));
  const ga::GaState state = ga::load_checkpoint(paths.checkpoint);
  return sim::distribution_name(parse_run_config(ga::config_text(state), paths.checkpoint).distribution);
}

ExportResult export_best(const std::string& directory, const std::string& name, const std::string& to, bool force,
                         int threads) {
  if (const std::string problem = file_name_problem(name); !problem.empty())
    throw InputError(fmt::format("--name {}: {}", shell_quoted(name), problem));
  const RunPaths paths(directory);
  exported_distribution(directory);  // the directory checks
  const ga::GaState state = ga::load_checkpoint(paths.checkpoint);
  if (state.generation == 0 || state.best_generation < 0)
    throw InputError(fmt::format("forage export {}: the run has not completed a generation yet", directory));
  check_genomes(state, paths.checkpoint);
  const RunConfig config = parse_run_config(ga::config_text(state), paths.checkpoint);
  const auto parent = fs::path(to).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw InputError(fmt::format("--to {}: the directory {} does not exist", to, parent.string()));
  if (fs::exists(to) && !force)
    throw InputError(fmt::format("--to {}: the file exists; nothing was written (pass --force to overwrite it)", to));
  // A stopped run recorded its re-scoring; an interrupted one (or one resumed
  // since) has not, and re-scoring is deterministic, so doing it here gives
  // what the run would record.
  const Rescoring rescoring = [&] {
    if (fs::exists(paths.rescored))
      if (auto recorded = recorded_rescoring(config, state, read_whole_file(paths.rescored))) return *recorded;
    const auto runner = make_trial_runner(threads);
    ProgressBar progress("re-scoring candidates on fresh seeds",
                         static_cast<std::int64_t>(config.rescore_trials) *
                             static_cast<std::int64_t>(candidates_of(config, state).size()));
    Rescoring done = rescore_candidates(config, state, *runner, [&] { progress.advance(); });
    progress.finish();
    return done;
  }();
  write_file_atomically(to, strategy_file_head(command_line()) +
                                best_strategy_yaml(name, config, state, fmt::format("forage export {}", directory),
                                                   &rescoring));
  const auto& chosen = rescoring.candidates[rescoring.chosen];
  return {to, cpfa_from_genome(chosen.genome), chosen.evolution_fitness, chosen.generation,
          describe_rescored(chosen.rescored)};
}

}  // namespace forage::evaluators
