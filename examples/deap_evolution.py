#!/usr/bin/env python3
"""Evolve CPFA parameters with DEAP, the simulator as the fitness function.

Each generation's whole population is scored in one forage.evaluate() call
(in parallel, the GIL released), every genome on the same trial seeds, fresh
seeds every generation, as forage's own GA does. The best genome is written as
a strategy file that `forage evaluate` reads.

    PYTHONPATH=build/python python3 examples/deap_evolution.py --out runs/deap
    forage evaluate runs/deap/best.yaml -d clustered
"""
import argparse
import random
from pathlib import Path

import numpy as np
from deap import base, creator, tools

import forage


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--distribution", "-d", default="clustered")
    parser.add_argument("--population", type=int, default=40)
    parser.add_argument("--generations", type=int, default=15)
    parser.add_argument("--trials", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--out", default="runs/deap", help="directory for best.yaml")
    parser.add_argument("--quick", action="store_true", help="a small world and a short run (for the test suite)")
    options = parser.parse_args()
    scenario = forage.Scenario(duration=900)
    if options.quick:
        scenario = forage.Scenario(duration=120, robots=6, resources=200, arena_size=10)
        options.population, options.generations, options.trials = 12, 3, 2

    spec = forage.genome_spec()
    low, high = list(spec["low"]), list(spec["high"])
    creator.create("MostDelivered", base.Fitness, weights=(1.0,))
    creator.create("Individual", list, fitness=creator.MostDelivered)
    toolbox = base.Toolbox()
    toolbox.register("mate", tools.cxSimulatedBinaryBounded, eta=15.0, low=low, up=high)
    toolbox.register("mutate", tools.mutPolynomialBounded, eta=20.0, low=low, up=high, indpb=1.0 / len(low))
    toolbox.register("select", tools.selTournament, tournsize=3)
    random.seed(options.seed)

    def score(individuals, generation):
        # One batch per generation; common random numbers: seed = run seed + generation.
        genomes = np.clip(np.array(individuals, dtype=float), spec["low"], spec["high"])
        delivered = forage.evaluate(genomes, options.distribution, trials=options.trials,
                                    seed=options.seed * 1000 + generation, threads=options.threads,
                                    scenario=scenario)["delivered"]
        for individual, row in zip(individuals, delivered):
            individual.fitness.values = (float(row.mean()),)

    population = [creator.Individual(genome) for genome in
                  forage.initial_genomes(options.population, seed=options.seed)]
    score(population, 0)
    best = tools.selBest(population, 1)[0]
    print(f"generation 0: best {best.fitness.values[0]:.2f}")
    for generation in range(1, options.generations):
        offspring = [toolbox.clone(individual) for individual in toolbox.select(population, len(population))]
        for first, second in zip(offspring[::2], offspring[1::2]):
            if random.random() < 0.9:
                toolbox.mate(first, second)
        for individual in offspring:
            toolbox.mutate(individual)
        elite = toolbox.clone(best)
        population = [elite] + offspring[1:]
        score(population, generation)  # the elite is re-scored on this generation's seeds
        best = tools.selBest(population, 1)[0]
        print(f"generation {generation}: best {best.fitness.values[0]:.2f}")

    out = Path(options.out)
    out.mkdir(parents=True, exist_ok=True)
    genome = np.clip(np.array(best, dtype=float), spec["low"], spec["high"])
    strategy = forage.cpfa_strategy(genome, name="CPFA_deap", evolved_for=options.distribution)
    strategy.save(str(out / "best.yaml"), overwrite=True)
    print(f"Best genome (fitness {best.fitness.values[0]:.2f}): {out / 'best.yaml'}")


if __name__ == "__main__":
    main()
