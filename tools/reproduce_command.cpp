// forage reproduce --out DIR: the whole study, stage by stage, resumable
// (experiments/reproduction.hpp has the stages and files).
#include <fmt/format.h>

#include "core/build_info.hpp"
#include "experiments/reproduction.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct ReproduceOptions {
  std::string out;
  std::string scale = "quick";
  std::uint64_t seed = 1;
  int threads = 0;
  std::string evolve_only;
  bool status = false;
};

int run_reproduce(const ReproduceOptions& options) {
  experiments::ReproduceRequest request;
  request.directory = options.out;
  request.scale = experiments::parse_scale(options.scale);
  request.seed = options.seed;
  request.threads = options.threads;
  request.published_library = params_directory();
  if (options.status) {
    fmt::print("{}", experiments::reproduction_status(request));
    return 0;
  }
  if (!options.evolve_only.empty()) request.evolve_only = sim::parse_distribution(options.evolve_only, "--evolve-only");
  // Placement and memory of the study's scenario, before anything is written.
  check_before_trials(experiments::reproduction_settings(request.scale, request.seed).scenario,
                      {sim::Distribution::uniform, sim::Distribution::clustered, sim::Distribution::powerlaw,
                       sim::Distribution::jumble, sim::Distribution::mystery},
                      options.threads);
  const auto outcome = experiments::run_reproduction(request);
  if (outcome.interrupted) {
    fmt::print(stderr, "forage: interrupted; every finished stage and the state of the one in progress are saved.\n"
               "Continue with: forage reproduce --out {} --scale {} --seed {}\n",
               shell_quoted(options.out), options.scale, options.seed);
    return 130;
  }
  if (request.evolve_only) {
    fmt::print("evolve/{} {}; the rest of the study: forage reproduce --out {} --scale {} --seed {}\n",
               options.evolve_only, outcome.stages_run > 0 ? "done" : "was finished before", shell_quoted(options.out),
               options.scale, options.seed);
    return 0;
  }
  fmt::print("{} stages run, {} finished before; report: {}\n", outcome.stages_run, outcome.stages_skipped,
             outcome.report);
  return 0;
}

}  // namespace

void add_reproduce_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ReproduceOptions>();
  auto* command = app.add_subcommand(
      "reproduce",
      "The whole study: evolve the five CPFA sets, export them as a library, calibrate ADMA on it and on the "
      "published sets, compare every algorithm with both, write report.md (resumable: run it again to continue)");
  command->add_option("--out,-o", options->out, "Study directory (created; the same command again continues it)")
      ->required();
  command
      ->add_option("--scale", options->scale,
                   "quick: a few minutes on 2 cores; paper: the original study (100 x 100 x 8, 100 runs); tiny: "
                   "seconds, for tests")
      ->capture_default_str()
      ->check(CLI::IsMember({"quick", "paper", "tiny"}));
  command->add_option("--seed", options->seed, "Seed of every stage (same seed, same study)")
      ->capture_default_str()
      ->check(seed_validator());
  command->add_option("--evolve-only", options->evolve_only,
                      "Run only the evolution on this distribution (uniform, clustered, powerlaw, jumble or mystery), "
                      "as one task of a cluster job array; the same command without it then does the rest "
                      "(tools/cluster/reproduce.sh)");
  command->add_flag("--status", options->status,
                    "Print each stage's state, the trials done and an ETA, then exit (reads only: safe while the "
                    "study runs; the scale and seed are the study's own). Before the study starts: its plan at "
                    "--scale and --seed, with an ETA from one trial timed now");
  add_threads_option(*command, options->threads);
  command->callback([options, &action] { action = [options] { return run_reproduce(*options); }; });
}

}  // namespace forage::tools
