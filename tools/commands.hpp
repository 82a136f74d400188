#pragma once
// Each subcommand registers itself on the application; `main` parses once and
// runs the chosen one. A subcommand's callback returns the process exit code.
#include <functional>
#include <memory>

#include <CLI/CLI.hpp>

namespace forage::tools {

// The chosen subcommand's action, set by its callback during parsing.
using Action = std::function<int()>;

void add_evaluate_command(CLI::App& app, Action& action);
void add_render_command(CLI::App& app, Action& action);
void add_bench_command(CLI::App& app, Action& action);
void add_evolve_command(CLI::App& app, Action& action);
void add_resume_command(CLI::App& app, Action& action);
void add_export_command(CLI::App& app, Action& action);
void add_refine_command(CLI::App& app, Action& action);
void add_compare_command(CLI::App& app, Action& action);
void add_argos_xml_command(CLI::App& app, Action& action);
void add_fidelity_command(CLI::App& app, Action& action);
void add_record_command(CLI::App& app, Action& action);
void add_view_command(CLI::App& app, Action& action);
void add_calibrate_command(CLI::App& app, Action& action);
void add_reproduce_command(CLI::App& app, Action& action);
void add_adma_study_command(CLI::App& app, Action& action);

}  // namespace forage::tools
