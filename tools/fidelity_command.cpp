// forage fidelity --argos ARGOS.csv --out DIR: forage against ARGoS, cell by
// cell (docs/fidelity.md).
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/progress_bar.hpp"
#include "evaluators/backend.hpp"
#include "experiments/fidelity.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

namespace fs = std::filesystem;

struct FidelityOptions {
  std::string argos_csv;
  std::string out;
  int trials = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  bool force = false;
};

const char* kOutputs[] = {"fidelity.csv", "fidelity.md", "fidelity.png", "fidelity-by-swarm-size.png"};
const char* kKeptTrials = "fidelity-trials.csv";

// Each cell's strategy and distribution, checked before any trial runs.
std::vector<evaluators::FidelityInput> fidelity_inputs(const std::string& csv,
                                                       const std::vector<evaluators::ArgosCell>& cells) {
  std::vector<evaluators::FidelityInput> inputs;
  for (const auto& cell : cells) {
    const auto where = fmt::format("{}: cell '{}'", csv, cell.cell);
    auto found = find_strategy_option(cell.algorithm, where);
    const auto distribution = sim::parse_distribution(cell.distribution, where);
    inputs.push_back({cell, std::move(found.file), distribution, std::move(found.hashes)});
  }
  return inputs;
}

void check_output_directory(const FidelityOptions& options) {
  const fs::path directory(options.out);
  if (fs::exists(directory) && !fs::is_directory(directory))
    throw InputError(fmt::format("--out {}: exists and is not a directory", options.out));
  if (options.force) return;
  for (const char* name : kOutputs)
    if (fs::exists(directory / name))
      throw InputError(fmt::format("--out {}: {} exists; choose another directory or give --force to replace it",
                                   options.out, name));
}

// Two builds of a tree with uncommitted changes (or outside git) share a commit string: their
// executables tell them apart.
std::string this_build() {
  const std::string commit = forage_commit();
  if (commit != "unknown" && !commit.ends_with("-dirty")) return commit;
  return commit + " " + content_hash(read_whole_file("/proc/self/exe"));
}

int run_fidelity(const FidelityOptions& options) {
  // Everything is read and checked before any trial runs or any file is written.
  const auto cells = evaluators::group_cells(evaluators::read_argos_runs(options.argos_csv), options.argos_csv);
  const auto inputs = fidelity_inputs(options.argos_csv, cells);
  check_output_directory(options);

  const evaluators::FidelityProvenance provenance{forage_version(), forage_commit(), options.argos_csv,
                                                  sim::scenario_to_yaml(sim::default_scenario()), options.trials,
                                                  options.seed};
  const auto runner = evaluators::make_trial_runner(options.threads);
  const fs::path directory(options.out);
  fs::create_directories(directory);
  // Each cell's trials are kept as it ends: the same command again resumes a comparison that was cut.
  evaluators::FidelityTrials kept((directory / kKeptTrials).string(), forage_version(), this_build());
  ProgressBar progress(fmt::format("forage on {} cells", inputs.size()),
                       static_cast<std::int64_t>(inputs.size()) * options.trials);
  const auto compared = evaluators::compare_with_argos(inputs, options.trials, options.seed, *runner,
                                                       [&] { progress.advance(); }, &kept);
  progress.finish();
  if (kept.reused() > 0)
    fmt::print(stderr, "forage fidelity: {} of {} cells' trials reused from {}/{}\n", kept.reused(), inputs.size(),
               options.out, kKeptTrials);

  write_file_atomically((directory / "fidelity.csv").string(), evaluators::fidelity_csv(compared, provenance));
  const auto markdown = evaluators::fidelity_markdown(compared, provenance);
  write_file_atomically((directory / "fidelity.md").string(), markdown);
  evaluators::fidelity_plot(compared, provenance, (directory / "fidelity.png").string());
  const fs::path by_size = directory / "fidelity-by-swarm-size.png";
  const bool sizes = evaluators::fidelity_swarm_size_plot(compared, provenance, by_size.string());
  if (!sizes) fs::remove(by_size);  // an earlier comparison's, replaced by --force
  fmt::print("{}", markdown);
  fmt::print("Written: {0}/fidelity.csv, {0}/fidelity.md, {0}/fidelity.png{1}\n", options.out,
             sizes ? fmt::format(", {}/fidelity-by-swarm-size.png", options.out) : std::string());
  return 0;
}

}  // namespace

void add_fidelity_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<FidelityOptions>();
  auto* command = app.add_subcommand(
      "fidelity", "Compare forage with ARGoS cell by cell (ARGoS scores from tools/argos/run_cells.py)");
  command->add_option("--argos", options->argos_csv,
                      "ARGoS scores: CSV cell,algorithm,distribution,scenario,layout,seed,resources_delivered,"
                      "argos_seconds (each run's scenario: 'default' or settings such as 'robots=48 duration=1800'; "
                      "layout: 'own', or 'forage' for a run on the resources of forage evaluate --seed SEED --trials 1)")
      ->required();
  command->add_option("--out", options->out,
                      "Directory for fidelity.csv, fidelity.md, fidelity.png (and fidelity-by-swarm-size.png when "
                      "the CSV has several swarm sizes)")
      ->required();
  command->add_option("--forage-trials", options->trials, "forage trials per cell")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000));
  add_seed_option(*command, options->seed);
  add_threads_option(*command, options->threads);
  command->add_flag("--force", options->force, "Replace the files of an earlier comparison in --out");
  command->footer(
      "forage runs each cell on the scenario its ARGoS runs record (there is no --scenario or --set: runs of "
      "different scenarios are never pooled). A cell of runs on forage's layouts is compared pair by pair: per "
      "ARGoS seed S, the run of forage evaluate --seed S --trials 1 (--seed and --forage-trials do not apply).\n"
      "Each cell's trials are kept in --out/fidelity-trials.csv as the cell ends: the same command again resumes a "
      "comparison that was cut (the same build only).\n"
      "Example: forage fidelity --argos reference.csv --out fidelity --forage-trials 10");
  command->callback([options, &action] { action = [options] { return run_fidelity(*options); }; });
}

}  // namespace forage::tools
