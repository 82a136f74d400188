// forage: evolve and compare robot-swarm foraging strategies.
//
// Exit status: 0 success, 1 failure while running, 2 bad input (nothing was
// written), 130 interrupted (state saved where the command keeps state).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/progress_bar.hpp"
#include "core/text.hpp"
#include "evaluators/mpi_backend.hpp"
#include "tools/commands.hpp"

// Writes `text` to standard error and never throws: the error path must not
// fail again when standard error is itself unwritable (2>/dev/full).
static void tell(const std::string& text) noexcept {
  std::fflush(stderr);
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t count = ::write(STDERR_FILENO, text.data() + written, text.size() - written);
    if (count < 0 && errno == EINTR) continue;
    if (count <= 0) return;
    written += static_cast<std::size_t>(count);
  }
}

// Standard output written in full, or exit 1 (>/dev/full, a full disk): the
// output is the result of some commands (--csv -, argos-xml, --status).
static int check_standard_output(int code) noexcept {
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return code;
  const int reason = errno;
  tell(fmt::format("forage: error: cannot write the standard output ({})\n", std::strerror(reason)));
  return code == 0 ? 1 : code;
}

static int run_command(int argc, char** argv) {
  forage::set_command_line(argc, argv);
  CLI::App app{"forage: evolve and compare robot-swarm foraging strategies (CPFA, ADMA, DDSA)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("forage {} (commit {})", forage::forage_version(), forage::forage_commit()));
  forage::tools::Action action;
  forage::tools::add_evaluate_command(app, action);
  forage::tools::add_render_command(app, action);
  forage::tools::add_bench_command(app, action);
  forage::tools::add_evolve_command(app, action);
  forage::tools::add_resume_command(app, action);
  forage::tools::add_export_command(app, action);
  forage::tools::add_refine_command(app, action);
  forage::tools::add_compare_command(app, action);
  forage::tools::add_argos_xml_command(app, action);
  forage::tools::add_fidelity_command(app, action);
  forage::tools::add_record_command(app, action);
  forage::tools::add_view_command(app, action);
  forage::tools::add_calibrate_command(app, action);
  forage::tools::add_reproduce_command(app, action);
  forage::tools::add_adma_study_command(app, action);
  // An unknown command gets the closest one by name, before CLI11's generic message.
  std::vector<std::string> names;
  bool known = false;
  for (const auto* command : app.get_subcommands({})) {
    names.push_back(command->get_name());
    known = known || (argc > 1 && command->check_name(argv[1]));
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    const std::string suggestion = forage::closest_match(argv[1], names.data(), names.size());
    fmt::print(stderr, "forage: error: '{}' is not a forage command{}; `forage --help` lists them\n", argv[1],
               suggestion.empty() ? "" : fmt::format(" (did you mean '{}'?)", suggestion));
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? check_standard_output(0) : 2;  // --help, --version
  }
  forage::install_interrupt_handlers();  // again: MPI's start-up may have set its own
  // A command that keeps its work registered a hint saying what it keeps.
  const auto report_interrupted = [] {
    const std::string hint = forage::interrupt_hint();
    tell("forage: interrupted. " + (hint.empty() ? std::string("Nothing of this command was saved.\n") : hint));
    return 130;
  };
  try {
    forage::ProgressBar::log_interval();  // FORAGE_PROGRESS_SECONDS checked before any work
    return check_standard_output(action ? action() : 2);
  } catch (const forage::Interrupted&) {
    return report_interrupted();
  } catch (const forage::InputError& error) {
    // A message may quote bytes of a damaged file: never raw to the terminal.
    tell("forage: error: " + forage::visible_controls(error.what(), true) + "\n");
    return 2;
  } catch (const std::exception& error) {
    if (forage::interrupt_requested()) return report_interrupted();  // a library rethrew it as its own error
    tell("forage: error: " + forage::visible_controls(error.what(), true) + "\n");
    return 1;
  }
}

int main(int argc, char** argv) {
  // First of all: a scheduler's warning (sbatch --signal) may come "up to 60
  // seconds earlier than specified", before MPI is up or the command parsed,
  // and a signal without a handler would kill the process.
  forage::install_interrupt_handlers();
  // Under mpirun with several ranks only rank 0 runs the command; the other
  // ranks serve its trials (evaluators/mpi_backend.hpp). Otherwise MPI stays
  // uninitialised and this is a plain OpenMP program.
  forage::evaluators::MpiSession mpi(argc, argv);
  if (mpi.is_worker()) return mpi.serve();
  return mpi.finish(run_command(argc, argv));
}
