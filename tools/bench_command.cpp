// forage bench: the simulator benchmark (one core, medians).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/progress_bar.hpp"
#include "benchmarks/ga_benchmark.hpp"
#include "benchmarks/optimizer_benchmark.hpp"
#include "benchmarks/simulation_benchmark.hpp"
#include "ga/settings.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

// The optimisers `forage bench --optimizers` compares when no --optimizer is given.
const std::vector<std::string>& default_benchmark_entries() {
  // ga: params/ga.yaml as shipped; ga-classic: the GA first shipped (docs/model.md section 7);
  // ga-adaptive1/2: the GA with adaptive trials starting at 1 or 2 trials (more generations for the same simulated hours);
  // uh-cmaes: forage's CMA-ES with uncertainty handling;
  // random: random search with the GA's initial draw (scaled), random-natural with the natural one of docs/model.md section 4;
  // pagmo's CMA-ES in both encodings, SADE and PSO in the GA's (scaled); NLopt in the genes' own values.
  static const std::vector<std::string> entries{
      "ga",
      "ga-classic=ga:encoding=natural,mutation=fixed,mutation_rate=0.1,mutation_sigma=0.05,elites=1,"
      "elite_scores=replace,immigrants=0",
      "ga-adaptive1=ga:adaptive_trials=1",
      "ga-adaptive2=ga:adaptive_trials=2",
      "uh-cmaes",
      "random",
      "random-natural=random:encoding=natural",
      "pagmo:cmaes",
      "cmaes-natural=pagmo:cmaes:encoding=natural",
      "pagmo:sade",
      "pagmo:pso_gen",
      "nlopt:GN_ESCH",
      "nlopt:GN_CRS2_LM",
      "nlopt:GN_ISRES"};
  return entries;
}

struct BenchOptions {
  bool json = false;
  bool quick = false;
  std::string strategy = "CPFA_u";
  bool ga = false;
  int ga_generations = 2;
  bool optimizers = false;
  std::string budget = "small";
  std::vector<std::string> entries;
  std::vector<std::string> distributions{"clustered", "uniform"};
  int seeds = 10;
  int rescore_trials = 40;
  ScenarioOptions scenario;
  int threads = 0;
  std::string out;
};

// The optimiser benchmark: every optimiser at the same budget, bests re-scored on fresh seeds.
int run_optimizer_bench(const BenchOptions& options, const std::string& command_line) {
  evaluators::OptimizerBenchmarkSettings settings;
  settings.budget = evaluators::budget_named(options.budget);
  // The budget first, so that --set population=... (or duration=...) overrides it.
  std::vector<std::string> assignments{fmt::format("population={}", settings.budget.population),
                                       fmt::format("generations={}", settings.budget.generations),
                                       fmt::format("trials={}", settings.budget.trials),
                                       fmt::format("duration={}", settings.budget.duration)};
  Overrides user(options.scenario.settings);
  for (auto it = assignments.begin(); it != assignments.end();) {
    const std::string key = it->substr(0, it->find('='));
    const bool given = std::any_of(user.entries().begin(), user.entries().end(),
                                   [&](const auto& entry) { return entry.first == key; });
    it = given ? assignments.erase(it) : it + 1;
  }
  assignments.insert(assignments.end(), options.scenario.settings.begin(), options.scenario.settings.end());
  Overrides overrides(assignments);
  settings.ga = ga::load_default_ga_settings(&overrides);
  ScenarioOptions scenario_options = options.scenario;
  settings.scenario = load_scenario_options(scenario_options, overrides);
  std::vector<std::string> known = ga::ga_setting_keys();
  for (const auto& key : sim::scenario_keys()) known.push_back(key);
  overrides.reject_unused(known);
  settings.distributions.clear();
  for (const auto& name : options.distributions) settings.distributions.push_back(sim::parse_distribution(name));
  for (const auto& text : options.entries.empty() ? default_benchmark_entries() : options.entries) {
    evaluators::OptimizerEntry entry = evaluators::parse_optimizer_entry(text, "--optimizer");
    // A default entry with adaptive trials needs a budget of more trials than it starts on.
    const std::string adaptive = "adaptive_trials=";
    if (options.entries.empty())
      for (const auto& setting : entry.settings)
        if (setting.rfind(adaptive, 0) == 0 && std::stoi(setting.substr(adaptive.size())) >= settings.ga.trials) {
          fmt::print(stderr, "forage: {} left out: it starts on {} trials and the budget has {}\n", entry.label,
                     setting.substr(adaptive.size()), settings.ga.trials);
          entry.label.clear();
        }
    if (!entry.label.empty()) settings.entries.push_back(std::move(entry));
  }
  for (const std::string name : {"CPFA_c", "CPFA_u"}) {
    const sim::FoundStrategy found = find_strategy_option(name, "the reference strategy");
    settings.references.push_back({name, found.file.strategy, evaluators::record_of(found)});
  }
  settings.scenario_source = options.scenario.scenario_file.empty() ? "built-in default" : options.scenario.scenario_file;
  settings.overrides = user.entries();
  settings.seeds = options.seeds;
  settings.rescore_trials = options.rescore_trials;
  settings.threads = options.threads;
  // With --out the benchmark keeps every finished run in DIR/completed_runs.json:
  // the same command continues it (other settings are refused by name).
  const std::string journal = options.out.empty() ? "" : (std::filesystem::path(options.out) / "completed_runs.json").string();
  const std::string config_text = evaluators::optimizer_benchmark_config_text(settings);
  std::vector<evaluators::OptimizerRun> completed;
  if (!options.out.empty()) {
    check_output_directory(options.out, "--out");
    std::error_code error;
    if (std::filesystem::exists(journal, error))
      completed = evaluators::read_completed_runs(journal, config_text);
    else if (std::filesystem::exists(options.out, error) && !std::filesystem::is_empty(options.out, error))
      throw InputError(fmt::format("--out {}: exists, is not empty and holds no benchmark journal "
                                   "(completed_runs.json); nothing was run (choose another directory)",
                                   options.out));
  }
  evaluators::check_optimizer_benchmark(settings);

  const int runs = evaluators::optimizer_benchmark_runs(settings);
  const std::int64_t trials = evaluators::optimizer_benchmark_trials(settings, completed);
  int kept = 0;
  for (const auto& run : completed)
    for (const auto& entry : settings.entries)
      if (run.label == entry.label && run.seed <= static_cast<std::uint64_t>(settings.seeds) &&
          std::find(settings.distributions.begin(), settings.distributions.end(), run.distribution) !=
              settings.distributions.end())
        ++kept;
  const auto say = [&](const std::string& text) { fmt::print(options.json ? stderr : stdout, "{}", text); };
  // The budget is named only while --set has left it as named.
  const auto& named = settings.budget;
  const bool as_named = named.population == settings.ga.population && named.generations == settings.ga.generations &&
                        named.trials == settings.ga.trials && named.duration == settings.scenario.duration;
  const std::string budget = as_named ? named.name : fmt::format("custom (--set over {})", named.name);
  say(fmt::format("Optimiser benchmark, budget {}: population {} x {} generations x {} trials, {} s scenario, {} "
                  "seed(s), bests re-scored on {} fresh trials\n",
                  budget, settings.ga.population, settings.ga.generations, settings.ga.trials,
                  settings.scenario.duration, settings.seeds, settings.rescore_trials));
  say(fmt::format("Cost: {} runs ({} already done in {}), at most {} trials of {} s left = {:.0f} simulated hours\n",
                  runs, kept, options.out.empty() ? "no directory" : options.out, trials, settings.scenario.duration,
                  static_cast<double>(trials) * settings.scenario.duration / 3600.0));
  std::fflush(stdout);
  if (!options.out.empty()) std::filesystem::create_directories(options.out);
  // The shipped strategies first: their trials time this machine for the estimate.
  const auto timing_start = std::chrono::steady_clock::now();
  std::vector<evaluators::ReferenceScore> references = evaluators::score_references(settings);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - timing_start).count();
  const std::int64_t reference_trials =
      static_cast<std::int64_t>(settings.references.size() * settings.distributions.size()) * settings.rescore_trials;
  if (reference_trials > 0 && seconds > 0.0)
    say(fmt::format("Estimated wall time: {:.1f} h ({} trials of the shipped strategies took {:.1f} s here; evolved "
                    "genomes can cost more or less)\n",
                    static_cast<double>(trials - reference_trials) * seconds / static_cast<double>(reference_trials) / 3600.0,
                    reference_trials, seconds));
  std::fflush(stdout);
  if (!options.out.empty())
    set_interrupt_hint(fmt::format("forage: the finished runs are kept in {}; the same command continues the "
                                   "benchmark\n",
                                   journal));

  std::vector<evaluators::OptimizerRun> journal_runs = completed;
  const auto result = evaluators::run_optimizer_benchmark(
      settings,
      [&](const evaluators::OptimizerRun& run) {
        if (!journal.empty()) {
          journal_runs.push_back(run);
          evaluators::write_completed_runs(journal, config_text, journal_runs);
        }
        if (!options.json)
          fmt::print(stderr, "  {} on {}, seed {}: believed {:.1f}, re-scored {:.1f} ({} generations, {:.1f} simulated h)\n",
                     run.label, sim::distribution_name(run.distribution), run.seed, run.believed, run.rescored,
                     run.generations, static_cast<double>(run.evaluations) * settings.scenario.duration / 3600.0);
      },
      completed, std::move(references));
  if (!options.out.empty()) evaluators::write_optimizer_benchmark(options.out, command_line, settings, result);
  if (options.json) {
    const nlohmann::json json = evaluators::optimizer_results_json(result);
    fmt::print("{}\n", json.dump(2));
    return 0;
  }
  fmt::print("\n{}", evaluators::optimizer_table_markdown(settings, result));
  if (!options.out.empty())
    fmt::print("\nWritten: {0}/report.md, {0}/runs.csv, {0}/summary.json, {0}/best_so_far_*.png, "
               "{0}/completed_runs.json\n",
               options.out);
  return 0;
}

// The GA benchmark: generations at 1 and 2 threads, GA overhead, and the
// projected wall time of a paper-scale evolution.
int run_ga_bench(const BenchOptions& options) {
  evaluators::GaBenchmarkSettings settings;
  settings.generations = options.ga_generations;
  if (options.quick) settings.population = 10, settings.trials = 2, settings.scenario.duration = 300;
  if (!options.json)
    fmt::print("GA generation, population {} x {} trials, default scenario ({} s simulated), {} generation(s) each:\n",
               settings.population, settings.trials, settings.scenario.duration, settings.generations);
  // Progress on stderr (the figures go to stdout, perhaps a file).
  ProgressBar progress("bench --ga (trials)", evaluators::ga_benchmark_trials(settings));
  const auto result = evaluators::run_ga_benchmark(
      settings,
      [&](const evaluators::GaBenchmarkFigure& figure) {
        if (!options.json)
          fmt::print("  {} thread(s): {:.2f} s per generation, {:.1f} trials/s, GA overhead {:.4f}%\n", figure.threads,
                     figure.seconds_per_generation, figure.trials_per_second, 100 * figure.overhead_share);
        std::fflush(stdout);
      },
      [&progress] { progress.advance(); });
  progress.finish();
  if (options.json) {
    nlohmann::json json = {{"speedup", result.speedup},
                           {"projected_threads", result.projected_threads},
                           {"projected_paper_seconds", result.projected_paper_seconds}};
    for (const auto& figure : result.figures)
      json["figures"].push_back({{"threads", figure.threads},
                                 {"seconds_per_generation", figure.seconds_per_generation},
                                 {"simulation_seconds_per_generation", figure.simulation_seconds_per_generation},
                                 {"overhead_share", figure.overhead_share},
                                 {"trials_per_second", figure.trials_per_second}});
    fmt::print("{}\n", json.dump(2));
    return 0;
  }
  fmt::print("speed-up {} vs 1 thread: {:.2f}x\n", result.projected_threads, result.speedup);
  if (options.quick)
    fmt::print("(--quick runs a reduced generation: no paper-scale projection; run without --quick)\n");
  else
    fmt::print("projected paper-scale evolution (population 100, 100 generations, 8 trials) on {} thread(s): {:.1f} minutes\n",
               result.projected_threads, result.projected_paper_seconds / 60);
  return 0;
}

int run_bench(const BenchOptions& options, const std::string& command_line) {
  if (options.optimizers) return run_optimizer_bench(options, command_line);
  if (options.ga) return run_ga_bench(options);
  const auto file = find_strategy_option(options.strategy, "--strategy").file;
  const auto cases = evaluators::standard_bench_cases(file.strategy, options.quick);
  nlohmann::json json = nlohmann::json::array();
  if (!options.json)
    fmt::print("{:<68} {:>10} {:>14} {:>16} {:>12}\n", "case (" + file.name + " on uniform, one core)", "median s",
               "s per sim hour", "robot-ticks/s", "ns/robot-tick");
  // Progress on stderr, per case (the table goes to stdout).
  // Progress in robot-ticks, so that the ETA knows a 960-robot hour from a 24-robot one.
  const auto work = [](const evaluators::BenchCase& bench_case) {
    return bench_case.scenario.total_ticks() * bench_case.scenario.robots * bench_case.repeats;
  };
  std::int64_t total_work = 0;
  for (const auto& bench_case : cases) total_work += work(bench_case);
  ProgressBar progress(fmt::format("bench ({} cases, robot-ticks)", cases.size()), total_work);
  std::vector<evaluators::BenchFigure> figures(cases.size());
  const auto report = [&](std::size_t n) {
    const auto& figure = figures[n];
    if (!options.json) {
      fmt::print("{:<68} {:>10.4f} {:>14.4f} {:>16.3e} {:>12.1f}\n", figure.name, figure.median_seconds,
                 figure.seconds_per_simulated_hour, figure.robot_ticks_per_second, figure.nanoseconds_per_robot_tick);
      return;
    }
    json.push_back({{"name", figure.name},
                    {"robots", figure.robots},
                    {"resources", figure.resources},
                    {"arena_size", figure.arena_size},
                    {"simulated_seconds", figure.simulated_seconds},
                    {"median_seconds", figure.median_seconds},
                    {"seconds_per_simulated_hour", figure.seconds_per_simulated_hour},
                    {"robot_ticks_per_second", figure.robot_ticks_per_second},
                    {"nanoseconds_per_robot_tick", figure.nanoseconds_per_robot_tick},
                    {"mean_delivered", figure.mean_delivered},
                    {"engine", cases[n].engine == sim::Engine::fast ? "fast" : "reference"}});
    if (cases[n].reference_for >= 0)
      json.back()["speedup_of_fast_engine"] =
          figure.median_seconds / figures[static_cast<std::size_t>(cases[n].reference_for)].median_seconds;
  };
  for (std::size_t n = 0; n < cases.size(); ++n) {
    if (cases[n].reference_for >= 0) continue;  // run with its fast case
    progress.set_status(cases[n].name);
    const auto twin = std::find_if(cases.begin(), cases.end(), [&](const evaluators::BenchCase& other) {
      return other.reference_for == static_cast<int>(n);
    });
    if (twin == cases.end()) {
      figures[n] = evaluators::run_bench_case(cases[n]);
      progress.advance(work(cases[n]));
      report(n);
      continue;
    }
    const auto m = static_cast<std::size_t>(twin - cases.begin());
    std::tie(figures[n], figures[m]) = evaluators::run_bench_pair(cases[n], cases[m]);
    progress.advance(work(cases[n]) + work(cases[m]));
    report(n);
    report(m);
  }
  progress.finish();
  // A reference run and its fast case ran the same seeds: the same runs, or the engines disagree.
  for (std::size_t n = 0; n < cases.size(); ++n) {
    if (cases[n].reference_for < 0) continue;
    const auto& fast = figures[static_cast<std::size_t>(cases[n].reference_for)];
    if (fast.first_delivery_hash != figures[n].first_delivery_hash || fast.mean_delivered != figures[n].mean_delivered) {
      fmt::print(stderr, "forage bench: the fast and the reference engine disagree on \"{}\" (delivery hash {:016x} "
                 "against {:016x}): a bug in the fast engine\n", fast.name, fast.first_delivery_hash,
                 figures[n].first_delivery_hash);
      return 1;
    }
  }
  const auto split = evaluators::profile_robot_time(cases.front().scenario, file.strategy, cases.front().distribution);
  if (options.json) {
    json.push_back({{"name", "robot time split, " + cases.front().name},
                    {"lone_share_of_robot_ticks", split.lone_share_of_robot_ticks},
                    {"lone_share_of_time", split.lone_share_of_time},
                    {"bound_if_alone_robots_were_free", split.bound_if_alone_robots_were_free}});
    fmt::print("{}\n", json.dump(2));
    return 0;
  }
  const double base = figures.front().nanoseconds_per_robot_tick;
  fmt::print("\nper-robot-tick cost relative to the default scenario:\n");
  for (std::size_t n = 0; n < figures.size(); ++n)
    if (cases[n].reference_for < 0)
      fmt::print("  {:<68} {:.2f}x\n", figures[n].name, figures[n].nanoseconds_per_robot_tick / base);
  fmt::print("speed-up of the fast engine over the reference engine (same runs, same delivery hashes):\n");
  for (std::size_t n = 0; n < figures.size(); ++n)
    if (cases[n].reference_for >= 0) {
      const auto& fast = figures[static_cast<std::size_t>(cases[n].reference_for)];
      fmt::print("  {:<68} {:.2f}x\n", fast.name, figures[n].median_seconds / fast.median_seconds);
    }
  fmt::print("real-time factor of the default scenario: {:.0f}x\n", 3600.0 / figures.front().seconds_per_simulated_hour);
  fmt::print("where the default scenario's robot time goes (one run timed robot by robot):\n"
             "  robot-ticks with the robot provably alone (no robot within sensing reach) {:>6.1f} %\n"
             "  share of the robots' physics and controller time spent on them          {:>6.1f} %\n"
             "  speed-up if alone robots cost nothing (the bound on skipping their ticks) {:>6.2f}x\n",
             100 * split.lone_share_of_robot_ticks, 100 * split.lone_share_of_time,
             split.bound_if_alone_robots_were_free);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<BenchOptions>();
  auto* command = app.add_subcommand("bench", "Benchmark the simulator on one core (medians of repeated runs)");
  command->add_flag("--json", options->json, "Print the figures as JSON");
  command->add_flag("--quick", options->quick, "Short runs, one repeat (a smoke test, not a measurement)");
  command->add_option("--strategy", options->strategy, "Strategy to run")->capture_default_str();
  command->add_flag("--ga", options->ga, "Benchmark GA generations instead: 1 vs 2 threads, overhead, paper-scale projection");
  command->add_option("--generations", options->ga_generations, "With --ga: generations measured per thread count")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command->add_flag("--optimizers", options->optimizers,
                    "Benchmark optimisers instead: the GA against its variants, random search, pagmo and NLopt "
                    "at one budget, each run's best re-scored on fresh seeds (see the README)");
  command->add_option("--budget", options->budget, "With --optimizers: small (20 x 15 x 4) or paper (100 x 30 x 8)")
      ->capture_default_str();
  command->add_option("--optimizer", options->entries,
                      "With --optimizers (repeatable): NAME (ga, random, nlopt:GN_ESCH, pagmo:cmaes, ...) or "
                      "LABEL=NAME:key=value,... for a variant (GA settings, encoding included); the first is the "
                      "reference of the rank tests (default: ga, ga-classic, ga-adaptive1, ga-adaptive2, uh-cmaes, random, "
                      "random-natural, pagmo:cmaes, "
                      "cmaes-natural, pagmo:sade, pagmo:pso_gen and the NLopt methods)");
  command->add_option("--distributions", options->distributions, "With --optimizers: distributions")
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--seeds", options->seeds, "With --optimizers: runs per optimiser and distribution")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  command->add_option("--rescore-trials", options->rescore_trials, "With --optimizers: fresh trials per re-scoring")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--out", options->out,
                      "With --optimizers: write report.md, runs.csv, summary.json and plots here, and keep every "
                      "finished run in completed_runs.json: the same command continues an interrupted benchmark");
  add_scenario_options(*command, options->scenario);
  add_threads_option(*command, options->threads);
  command->callback([options, &action] { action = [options] { return run_bench(*options, command_line()); }; });
}

}  // namespace forage::tools
