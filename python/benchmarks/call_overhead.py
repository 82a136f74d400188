#!/usr/bin/env python3
"""What a forage.evaluate() call costs beyond the simulation, against the
command line's cost per evaluation (a process per genome, as a Python
optimiser without the module would run it). Medians of repeated runs.

    PYTHONPATH=build/python python3 python/benchmarks/call_overhead.py
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time

import forage


def median_seconds(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--quick", action="store_true", help="few repeats (for the test suite)")
    options = parser.parse_args()
    repeats = 5 if options.quick else options.repeats
    binary = os.environ.get("FORAGE", "build/tools/forage")

    # A one-tick trial (the shortest there is): the world is built, stepped once and scored.
    empty = forage.Scenario(duration=0.0625)
    genome = forage.load_strategy("CPFA_u").genome
    call = median_seconds(lambda: forage.evaluate(genome, "uniform", trials=1, threads=1, scenario=empty), repeats)
    batch = forage.initial_genomes(100, seed=1)
    per_genome = median_seconds(
        lambda: forage.evaluate(batch, "uniform", trials=1, threads=1, scenario=empty), max(1, repeats // 10)) / 100

    # One default-scenario trial (one simulated hour), through the module.
    default_trial = median_seconds(lambda: forage.evaluate(genome, "uniform", trials=1, threads=1),
                                   max(1, repeats // 20))

    # The command line: a process per evaluation, a strategy file written first.
    with tempfile.TemporaryDirectory() as directory:
        path = os.path.join(directory, "genome.yaml")
        arguments = [binary, "evaluate", path, "-d", "uniform", "--trials", "2", "--threads", "1",
                     "--set", "duration=0.0625"]

        def cli():
            forage.cpfa_strategy(genome).save(path, overwrite=True)
            subprocess.run(arguments, check=True, capture_output=True)

        cli_call = median_seconds(cli, max(1, repeats // 4))

    print(f"forage.evaluate per-call overhead (1 genome x 1 one-tick trial): {call * 1e6:.1f} us")
    print(f"forage.evaluate per genome in a batch of 100:                       {per_genome * 1e6:.1f} us")
    print(f"forage CLI per evaluation (process + strategy file, one tick):      {cli_call * 1e3:.2f} ms")
    print(f"ratio CLI / module call:                                            {cli_call / call:.0f}x")
    print(f"one default-scenario trial (1 simulated hour) through the module:   {default_trial * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
