#pragma once
// What `forage evolve` and `forage resume` print when a run stops (shared by
// the two commands; header-only because tools/ builds only *_command.cpp).
#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

#include "core/build_info.hpp"
#include "optimisers/evolution_run.hpp"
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
               state.generation, state.settings.generations, outcome.paths.checkpoint,
               shell_quoted(outcome.paths.directory));
  } else {
    fmt::print("Stopped after {} generations: {}\n", state.generation, ga::describe(outcome.stop_reason));
  }
  if (state.best_generation >= 0) {
    // Generations are numbered from 1 in every message and file.
    Eigen::VectorXd genome = state.best_genome;
    if (outcome.rescoring && !outcome.rescoring->candidates.empty()) {
      const auto& rescoring = *outcome.rescoring;
      const auto& chosen = rescoring.candidates[rescoring.chosen];
      const auto& top = *std::max_element(
          rescoring.candidates.begin(), rescoring.candidates.end(),
          [](const auto& a, const auto& b) { return a.evolution_fitness < b.evolution_fitness; });
      fmt::print("Best score during evolution: {:.2f} (generation {}), {}\n", top.evolution_fitness, top.generation,
                 evaluators::describe_rescored(top.rescored));
      fmt::print("Chosen on fresh seeds ({} candidates x {} trials): {}, {:.2f} during evolution, {}:\n",
                 rescoring.candidates.size(), rescoring.trials, chosen.source, chosen.evolution_fitness,
                 evaluators::describe_rescored(chosen.rescored));
      genome = chosen.genome;
    } else {
      fmt::print("Best genome so far (generation {}, fitness {:.2f} resources delivered; not yet re-scored):\n",
                 state.best_generation + 1, state.best_fitness);
    }
    const auto& info = sim::cpfa_parameter_info();
    for (std::size_t g = 0; g < info.size() && static_cast<Eigen::Index>(g) < genome.size(); ++g)
      fmt::print("  {:<10} {:<36} {}\n", info[g].symbol, info[g].key, genome(static_cast<Eigen::Index>(g)));
    fmt::print("Strategy file: {}  (try: forage evaluate {} --distribution ...)\n", outcome.paths.best,
               outcome.paths.best);
    fmt::print("History:       {}\n", outcome.paths.history);
    if (outcome.rescoring) fmt::print("Re-scored:     {}\n", outcome.paths.rescored);
    fmt::print("Fitness plot:  {}\n", outcome.paths.fitness_png);
  }
  return outcome.interrupted ? 130 : 0;
}

}  // namespace forage::tools
