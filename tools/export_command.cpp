// forage export DIR --name NAME [--to FILE] [--adma FILE]: a run's best genome
// into the strategy library, with where it came from; optionally an ADMA file
// that runs it (in the slot of the distribution it was evolved for) with
// another CPFA set.
#include <filesystem>
#include <variant>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "evaluators/output_schema.hpp"
#include "optimisers/evolution_run.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string directory;
  std::string name;
  std::string to;
  std::string adma;
  std::string adma_partner;
  double pickup_threshold = 1.0;
  double nest_threshold = 1.0;
  int threads = 0;
  bool force = false;
};

// `target` as the ADMA file at `adma` will read it: relative to its directory.
std::string relative_to_file(const std::string& target, const std::string& adma) {
  return path_relative_to(target, fs::absolute(fs::path(adma)).parent_path().string());
}

// What --adma will write, checked before anything is written.
struct AdmaPlan {
  std::string path;
  std::string partner_path;
  bool exported_is_uniform = true;
};

AdmaPlan plan_adma(const ExportOptions& options, const std::string& evolved_for) {
  AdmaPlan plan;
  plan.path = options.adma;
  check_output_path(plan.path, "--adma");
  if (fs::exists(plan.path) && !options.force)
    throw InputError(fmt::format("--adma {}: the file exists; nothing was written (pass --force to overwrite it)",
                                 plan.path));
  // The evolved set takes the slot of its distribution: uniform evolves the
  // uniform strategy, any other distribution the clustered one.
  plan.exported_is_uniform = evolved_for == "uniform";
  const std::string partner = !options.adma_partner.empty() ? options.adma_partner
                              : plan.exported_is_uniform    ? "CPFA_c"
                                                            : "CPFA_u";
  const auto found = find_strategy_option(partner, "--adma-with");
  if (!std::holds_alternative<sim::CpfaParameters>(found.file.strategy))
    throw InputError(fmt::format("--adma-with {}: {} is an {} strategy; ADMA combines two CPFA sets", partner,
                                 found.path, sim::algorithm_name(found.file.strategy)));
  plan.partner_path = found.path;
  return plan;
}

int run_export(const ExportOptions& options) {
  // The default goes where names are looked up: the strategy library.
  const std::string to =
      options.to.empty() ? (fs::path(params_directory()) / (options.name + ".yaml")).string() : options.to;
  const auto evolved_for = evaluators::exported_distribution(options.directory);
  std::optional<AdmaPlan> adma;
  if (!options.adma.empty()) adma = plan_adma(options, evolved_for);
  const auto result = evaluators::export_best(options.directory, options.name, to, options.force, options.threads);
  fmt::print("Exported {} (generation {}, fitness {:.2f} during evolution; {}) to {}\n", options.name,
             result.generation, result.fitness, result.rescored, result.path);
  if (adma) {
    const std::string exported = relative_to_file(result.path, adma->path);
    const std::string partner = relative_to_file(adma->partner_path, adma->path);
    const std::string adma_name = "ADMA_" + options.name;
    sim::AdmaSettings thresholds;
    thresholds.pickup_threshold = options.pickup_threshold;
    thresholds.nest_threshold = options.nest_threshold;
    write_file_atomically(adma->path, evaluators::strategy_file_head(command_line()) +
                                          sim::adma_strategy_to_yaml(adma_name,
                                                                 adma->exported_is_uniform ? exported : partner,
                                                                 adma->exported_is_uniform ? partner : exported,
                                                                 thresholds));
    fmt::print("Wrote {} ({}: {} as the {} strategy, {} as the {} one)\n", adma->path, adma_name, options.name,
               adma->exported_is_uniform ? "uniform" : "clustered", adma->partner_path,
               adma->exported_is_uniform ? "clustered" : "uniform");
  }
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ExportOptions>();
  auto* command = app.add_subcommand(
      "export", "Write a run's best genome (chosen on fresh seeds) as a CPFA strategy file with provenance");
  command->add_option("directory", options->directory, "Run directory of forage evolve")->required();
  command->add_option("--name", options->name, "Strategy name, e.g. CPFA_u_mine")->required();
  command->add_option("--to", options->to,
                      "Strategy file to write (default: NAME.yaml in the strategy library, params/ or FORAGE_PARAMS, "
                      "where names are looked up)");
  command->add_option("--adma", options->adma,
                      "Also write an ADMA strategy file running the exported set (as the uniform strategy when it was "
                      "evolved on uniform, else as the clustered one) with --adma-with");
  command->add_option("--adma-with", options->adma_partner,
                      "The other CPFA set of --adma: a name, a file (default: CPFA_c, or CPFA_u when the exported "
                      "set is the clustered one)");
  command->add_option("--pickup-threshold", options->pickup_threshold, "theta_1 of --adma")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0e6));
  command->add_option("--nest-threshold", options->nest_threshold, "theta_2 of --adma")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0e6));
  add_threads_option(*command, options->threads);
  command->add_flag("--force", options->force, "Overwrite existing files");
  command->callback([options, &action] { action = [options] { return run_export(*options); }; });
}

}  // namespace forage::tools
