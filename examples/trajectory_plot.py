#!/usr/bin/env python3
"""Plot one trial's robot trajectories with matplotlib.

    PYTHONPATH=build/python python3 examples/trajectory_plot.py CPFA_c -d clustered --out trajectories.png
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import forage  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("strategy", nargs="?", default="CPFA_c", help="a strategy file or shipped name")
    parser.add_argument("--distribution", "-d", default="clustered")
    parser.add_argument("--seed", type=int, default=1, help="base seed, as forage evaluate --seed")
    parser.add_argument("--trial", type=int, default=0, help="which trial of that seed (0 is the first)")
    parser.add_argument("--minutes", type=float, default=10.0, help="simulated time to plot")
    parser.add_argument("--out", default="trajectories.png")
    parser.add_argument("--quick", action="store_true", help="a small world (for the test suite)")
    options = parser.parse_args()
    settings = {"duration": options.minutes * 60}
    if options.quick:
        settings.update(duration=120, robots=6, resources=200, arena_size=10)
    scenario = forage.Scenario(**settings)

    trace = forage.trace(forage.load_strategy(options.strategy), options.distribution, seed=options.seed,
                         trial=options.trial, interval=1.0, scenario=scenario)
    figure, axes = plt.subplots(figsize=(7, 7))
    start, end = trace["resources_start"], trace["resources_end"]
    axes.scatter(start[:, 0], start[:, 1], s=2, color="0.8", label="resources at the start")
    axes.scatter(end[:, 0], end[:, 1], s=2, color="tab:green", label="resources left")
    for robot in range(trace["x"].shape[1]):
        axes.plot(trace["x"][:, robot], trace["y"][:, robot], linewidth=0.6)
    carrying = trace["state"] == 3  # the replay's states: 3 is carrying
    axes.scatter(trace["x"][carrying], trace["y"][carrying], s=1, color="tab:orange", label="carrying")
    axes.add_patch(plt.Circle((0, 0), trace["nest_radius"], color="black", fill=False))
    half = trace["arena_size"] / 2
    axes.set_xlim(-half, half)
    axes.set_ylim(-half, half)
    axes.set_aspect("equal")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_title(f"{options.strategy} on {options.distribution}: {trace['delivered'][-1]} delivered "
                   f"in {trace['time'][-1]:.0f} s (seed {options.seed})")
    axes.legend(loc="upper right", markerscale=4, fontsize="small")
    figure.savefig(options.out, dpi=100)
    print(f"Trajectory plot: {options.out}")


if __name__ == "__main__":
    main()
