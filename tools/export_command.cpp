// forage export DIR --name NAME --to params/NAME.yaml: a run's best genome into
// the strategy library, with where it came from.
#include <fmt/format.h>

#include "evaluators/evolution_run.hpp"
#include "tools/commands.hpp"

namespace forage::tools {

namespace {

struct ExportOptions {
  std::string directory;
  std::string name;
  std::string to;
  bool force = false;
};

int run_export(const ExportOptions& options) {
  const std::string to = options.to.empty() ? "params/" + options.name + ".yaml" : options.to;
  const auto result = evaluators::export_best(options.directory, options.name, to, options.force);
  fmt::print("Exported {} (generation {}, fitness {:.2f}) to {}\n", options.name, result.generation, result.fitness,
             result.path);
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ExportOptions>();
  auto* command = app.add_subcommand("export", "Write a run's best genome as a CPFA strategy file with provenance");
  command->add_option("directory", options->directory, "Run directory of forage evolve")->required();
  command->add_option("--name", options->name, "Strategy name, e.g. CPFA_u_mine")->required();
  command->add_option("--to", options->to, "Strategy file to write (default: params/NAME.yaml)");
  command->add_flag("--force", options->force, "Overwrite an existing file");
  command->callback([options, &action] { action = [options] { return run_export(*options); }; });
}

}  // namespace forage::tools
