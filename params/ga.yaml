# Genetic algorithm settings (docs/model.md section 7). Every key is optional: a missing
# key takes the default shown here, and `--set key=value` overrides any of them
# (for example --set population=20 --set generations=10 --set trials=4).
# This file is also built into forage as its defaults; a test keeps the two
# equal to the defaults in ga/settings.cpp. The search options (encoding,
# mutation, elite_scores, immigrants) and the values of mutation_rate,
# mutation_sigma and elites were chosen with `forage bench --optimizers` (README,
# "Choosing an optimiser": together, not one by one, at small budgets); the GA
# first shipped (docs/model.md section 7) is natural / fixed 0.1 and 0.05 / 1 elite /
# replace / no immigrants.

population: 100          # individuals per generation, >= 2
generations: 100         # generations to run
trials: 8                # trial seeds per generation (the same for every genome); fitness = mean
adaptive_trials: 0       # 0: off; else every genome starts on this many of the seeds, the fitter half goes on to twice as many until `trials` (successive halving); only those that finish can be parents or elites
tournament: 2            # tournament selection size k, in [1, population]
crossover: uniform       # uniform | blx_alpha | sbx
crossover_rate: 1        # probability a child is made by crossover (else a copy of one parent)
mutation_rate: 0.3       # per-gene probability of a Gaussian mutation
mutation_sigma: 0.1      # mutation SD as a fraction of the gene's search range (the start, when self-adaptive); reflected into bounds
elites: 4                # fittest carried over unchanged (and re-evaluated), in [0, population - 1]
blx_alpha: 0.5           # BLX-alpha extension, used when crossover is blx_alpha
sbx_eta: 15              # SBX distribution index, used when crossover is sbx
target_fitness: none     # stop once the best fitness reaches this number; none: off
stall_generations: 0     # stop after this many generations without a new best; 0: off
wall_time_limit: 0       # seconds of wall time per session (a resume gets a fresh allowance); 0: off
seed: 1                  # the GA's random seed (forage evolve --seed overrides it)
encoding: scaled         # natural (genes' own values, the initial draw of docs/model.md section 4) | scaled (logarithmic near a gene's low bound where its knee says, uniform initial draw there)
mutation: self_adaptive  # fixed (mutation_sigma) | self_adaptive (each individual carries its step size, starting at mutation_sigma)
elite_scores: accumulate # replace (an elite's fitness is its latest generation's mean) | accumulate (the mean of all its trials; the run's best is the champion)
immigrants: 0.1          # share of every generation drawn afresh, in [0, 0.99)
