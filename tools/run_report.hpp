#pragma once
// What `forage evolve` and `forage resume` print when a run stops (shared by
// the two commands; header-only because tools/ builds only *_command.cpp).
#include <cstdio>

#include <fmt/format.h>

#include "evaluators/evolution_run.hpp"
#include "sim/strategy.hpp"

namespace forage::tools {

// Prints the outcome; returns the exit status (130 when interrupted).
inline int report_run(const evaluators::RunOutcome& outcome) {
  for (const auto& note : outcome.notes) fmt::print(stderr, "forage: note: {}\n", note);
  const ga::GaState& state = outcome.state;
  if (outcome.interrupted) {
    fmt::print(stderr,
               "forage: interrupted after generation {} of {}; the checkpoint is saved in {}.\n"
               "Continue with: forage resume {}\n",
               state.generation, state.settings.generations, outcome.paths.checkpoint, outcome.paths.directory);
  } else {
    fmt::print("Stopped after {} generations: {}\n", state.generation, ga::describe(outcome.stop_reason));
  }
  if (state.best_generation >= 0) {
    fmt::print("Best genome (generation {}, fitness {:.2f} resources delivered):\n", state.best_generation,
               state.best_fitness);
    const auto& info = sim::cpfa_parameter_info();
    for (std::size_t g = 0; g < info.size() && static_cast<Eigen::Index>(g) < state.best_genome.size(); ++g)
      fmt::print("  {:<10} {:<36} {}\n", info[g].symbol, info[g].key,
                 state.best_genome(static_cast<Eigen::Index>(g)));
    fmt::print("Strategy file: {}  (try: forage evaluate {} --distribution ...)\n", outcome.paths.best,
               outcome.paths.best);
    fmt::print("History:       {}\n", outcome.paths.history);
    fmt::print("Fitness plot:  {}\n", outcome.paths.fitness_png);
  }
  return outcome.interrupted ? 130 : 0;
}

}  // namespace forage::tools
