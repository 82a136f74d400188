// forage resume DIR: continue an evolve run from its checkpoint, exactly as if
// it had never stopped.
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "core/run_lock.hpp"
#include "optimisers/evolution_run.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"
#include "tools/run_report.hpp"

namespace forage::tools {

namespace {

struct ResumeOptions {
  std::string directory;
  std::optional<int> generations;
  int threads = 0;
  bool force = false;
};

int run_resume(const ResumeOptions& options) {
  evaluators::ResumeRequest request;
  request.directory = options.directory;
  request.generations = options.generations;
  request.threads = options.threads;
  request.force = options.force;
  if (!std::filesystem::is_directory(options.directory))
    throw InputError(fmt::format("forage resume {}: no such run directory", options.directory));
  const RunLock lock(options.directory, "forage resume " + options.directory, false);
  auto run = evaluators::EvolutionRun::prepare_resume(request);
  check_before_trials(run.config().scenario, {run.config().distribution}, options.threads);
  fmt::print("Resuming {} after generation {} of {}\n", options.directory, run.state().generation,
             run.state().settings.generations);
  return report_run(run.execute());
}

}  // namespace

void add_resume_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ResumeOptions>();
  auto* command = app.add_subcommand("resume", "Continue a forage evolve run from its checkpoint");
  command->add_option("directory", options->directory, "Run directory of forage evolve")->required();
  command->add_option("--generations,-g", options->generations, "Run until this many generations (extends the run)")
      ->check(CLI::Range(1, 100000000));
  add_threads_option(*command, options->threads);
  command->add_flag("--force", options->force, "Continue even though config.yaml was edited (uses the edited values)");
  command->callback([options, &action] { action = [options] { return run_resume(*options); }; });
}

}  // namespace forage::tools
