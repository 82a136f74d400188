// PLACEHOLDER until the compare work lands: the subcommand exists but refuses to run.
#include <fmt/format.h>

#include "tools/commands.hpp"

namespace forage::tools {

void add_compare_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand("compare", "(not built yet)");
  command->callback([&action] {
    action = [] {
      fmt::print(stderr, "forage: 'compare' is not built yet\n");
      return 1;
    };
  });
}

}  // namespace forage::tools
