// PLACEHOLDER until the export work lands: the subcommand exists but refuses to run.
#include <fmt/format.h>

#include "tools/commands.hpp"

namespace forage::tools {

void add_export_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand("export", "(not built yet)");
  command->callback([&action] {
    action = [] {
      fmt::print(stderr, "forage: 'export' is not built yet\n");
      return 1;
    };
  });
}

}  // namespace forage::tools
