#pragma once
// pagmo2's algorithms as optimisers of any ga::Problem (`forage evolve
// --optimizer pagmo:cmaes|pagmo:sade|...`), resumable bit for bit.
//
// The problem is handed to pagmo as a user-defined problem: bounds from the
// genome spec, fitness = minus the mean trial score (pagmo minimises), batch
// fitness through the problem's one-batch evaluate (so forage's parallel
// runner gets every genome of a batch at once). The noise is handled as
// forage's GA handles it: every generation draws fresh trial seeds from the
// run's stream and every genome of the generation is scored on them; before
// an algorithm that compares new genomes with the current ones takes its step
// (all but CMA-ES and xNES, which replace the whole population), the current
// population is re-scored on the new seeds as one batch, so a lucky score
// does not outlive its generation. (pagmo's own handling of a stochastic
// problem is refused by SADE and DE 1220.)
//
// What is the same as a GA run of the same settings: the budget
// (population x generations genome evaluations, re-scoring included; the run
// stops after the generation that reaches it), the population size, the
// trials per genome, the search coordinates (the GA's `encoding`: with
// `scaled`, pagmo searches GenomeSpec::to_unit's [0, 1] coordinates, where
// p_r, omega and the lambdas are logarithmic near zero; with `natural`, the
// genes' own values), generation 0 (the GA's initial draw and trial seeds,
// scored as one batch), the history columns, best.yaml, and checkpoint and
// resume: after every generation the pagmo algorithm and population (random
// engines and adaptive memories included) are saved with Boost.Serialization
// into the checkpoint's optimizer state, so a resumed run continues exactly.
// What differs: pagmo 2.18 lets only pso_gen score its new genomes as one
// batch; the others score one genome at a time (its trials still run in
// parallel). Every algorithm runs one generation per evolve() call with its
// tolerance stops off (the budget decides when to stop) and its adaptive
// memory kept where pagmo 2.18 can save it: CMA-ES, xNES and SADE keep theirs;
// DE 1220 (adapted variants) and pso_gen (velocities) cannot save it, so they
// run without memory, each generation starting afresh from the population.
#include <functional>
#include <string>
#include <vector>

#include "ga/algorithm.hpp"
#include "ga/problem.hpp"

namespace forage::evaluators {

// The algorithm names accepted after "pagmo:".
const std::vector<std::string>& pagmo_algorithm_names();

// Throws InputError naming `where` when `algorithm` is unknown or cannot run a
// population of `population` genomes of `genes` genes (pagmo's own limits,
// for example CMA-ES needs at least 5 and SADE at least 7).
void check_pagmo_algorithm(const std::string& algorithm, int population, int genes, const std::string& where);

// Starts (state at generation 0) or continues (state from a checkpoint of the
// same algorithm) a run. `after_generation` is called after every generation
// with the state ready to save; returning false stops (StopReason::requested).
ga::StopReason run_pagmo_optimizer(const std::string& algorithm, ga::Problem& problem, ga::GaState& state,
                                   const std::function<bool(const ga::GaState&)>& after_generation);

}  // namespace forage::evaluators
