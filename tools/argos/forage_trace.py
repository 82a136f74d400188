#!/usr/bin/env python3
"""forage's side of a crowd trace: one trial sampled every tick, written in the
columns of the ARGoS tracing loop functions (tools/argos/trace/), so
tools/argos/crowd_metrics.py reads both. The move column is -1 (forage's trace
does not expose the wheel command).

  PYTHONPATH=build/python forage_trace.py STRATEGY DISTRIBUTION SEED OUT.csv [--set key=value ...] [--seconds 600]
      [--resources-out LAYOUT.csv]

--resources-out writes the trial's starting resources as x,y; trace.sh --resources
LAYOUT.csv runs ARGoS on that layout, so the two runs differ only in the robots.
"""
import argparse
import csv

import forage

# The trace's state column is a replay's shown state: 0 searching, 1 travelling,
# 2 returning empty-handed, 3 carrying.
CARRYING = 3


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("strategy")
    parser.add_argument("distribution")
    parser.add_argument("seed", type=int, help="the trial's own seed (forage.trace's)")
    parser.add_argument("out")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--seconds", type=float, default=600)
    parser.add_argument("--resources-out", metavar="LAYOUT.csv", help="write the starting resources (x,y) here")
    options = parser.parse_args()
    scenario = {}
    for item in options.set:
        key, value = item.split("=", 1)
        scenario[key] = value  # forage.Scenario reads a keyword's text as --set does (resources_file=PATH too)
    scenario["duration"] = options.seconds
    # Every tick of the run's own clock (DDSA brings its own, 32 ticks a second), as ARGoS's tracer.
    trace = forage.trace(forage.load_strategy(options.strategy), options.distribution, seed=options.seed,
                         interval=None, scenario=forage.Scenario(**scenario))
    ticks_per_second = trace["ticks_per_second"]
    with open(options.out, "w", newline="") as handle:
        handle.write(f"# ticks_per_second {ticks_per_second}\n")
        writer = csv.writer(handle)
        writer.writerow(["tick", "robot", "x", "y", "heading", "carrying", "move"])
        for sample, time in enumerate(trace["time"]):
            tick = round(time * ticks_per_second)
            for robot in range(trace["x"].shape[1]):
                writer.writerow([tick, robot, f"{trace['x'][sample, robot]:.6f}", f"{trace['y'][sample, robot]:.6f}",
                                 f"{trace['heading'][sample, robot]:.6f}",
                                 1 if trace["state"][sample, robot] == CARRYING else 0, -1])
    if options.resources_out:
        with open(options.resources_out, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["x", "y"])
            for x, y in trace["resources_start"]:
                writer.writerow([f"{x:.9g}", f"{y:.9g}"])


if __name__ == "__main__":
    main()
