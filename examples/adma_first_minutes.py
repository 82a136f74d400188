#!/usr/bin/env python3
"""Why an ADMA beats its CPFA_c: the first minutes of each, trial by trial, from replays.

    PYTHONPATH=build/python python3 examples/adma_first_minutes.py --out DIR

Runs four strategies on the same trials:
- the ADMA file (default examples/adma_first_pickup.yaml, both thresholds 0);
- its clustered strategy (CPFA_c);
- that strategy with the uniform strategy's uninformed search turn omega
  (CPFA_c with CPFA_u's search, the cause check), written as
  DIR/CPFA_c_uniform_search.yaml (named after the ADMA's clustered set);
- the ADMA with that set as its clustered strategy (what CPFA_c's own turn
  does after a first pickup), written as DIR/<ADMA>_on_CPFA_c_uniform_search.yaml.

The trials are `forage record --seed S --trial t`, t = 0..T-1, the trials of
`forage evaluate --seed S --trials T`. The script reads each replay
(docs/replay-format.md) and writes to DIR:

- first_minutes.md and first_minutes.json: per strategy, means over the trials
  of what the swarm does in its first minutes and over the run (the table also
  goes to standard output);
- first_minutes.png: deliveries so far and robots that have made a first
  pickup, minute by minute (for the ADMA also the robots on CPFA_c);
- arena_<strategy>.png: trial 0 at --at seconds (`forage render`), its trails.

The share of the search spent turning on the spot comes from every tick of
the first 10 minutes (`forage.trace`, the same runs).

Every file says which forage build, scenario, seeds and strategies made it.
The forage binary is $FORAGE, else build/tools/forage of this repository.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import forage  # noqa: E402

REPOSITORY = Path(__file__).resolve().parents[1]
FAR_FROM_RESOURCES = 2.0  # metres: a robot this far from every resource of the start is not at a pile
CARRYING, SEARCHING = 3, 0  # the replay's shown states
CLUSTERED_STRATEGY = 1  # the replay's ADMA strategy byte: 0 CPFA_u, 1 CPFA_c


def read_replay(path):
    """A replay's first placement, pickups and frames, from forage's own reader (forage.read_replay)."""
    replay = forage.read_replay(str(path))
    per_second = replay["ticks_per_second"]
    events = replay["events"]
    pickups = events["resource"] >= 0
    return {
        "header": replay["header"], "resources": replay["placements"][0]["resources"],
        "time": replay["tick"] / per_second, "delivered": replay["delivered"], "pheromones": replay["pheromones"],
        "x": replay["x"], "y": replay["y"], "state": replay["state"], "strategy": replay["strategy"],
        "pickup_robot": events["robot"][pickups], "pickup_time": events["tick"][pickups] / per_second,
    }


def frame_at(run, seconds):
    return int(np.searchsorted(run["time"], seconds))


def trial_figures(run, marks):
    """What one trial's swarm did: per minute mark and over the run."""
    robots = run["x"].shape[1]
    pickups = [run["pickup_time"][run["pickup_robot"] == robot] for robot in range(robots)]
    first = np.array([times[0] if len(times) else np.inf for times in pickups])
    gaps = np.array([times[1] - times[0] for times in pickups if len(times) > 1])
    distance = np.hypot(run["x"], run["y"])
    duration = run["time"][-1]
    figures = {"first_pickup": first, "gaps": gaps, "by_mark": {}}
    for minute in marks:
        k = frame_at(run, 60 * minute)
        without = first > run["time"][k]
        to_resources = np.hypot(run["x"][k][:, None] - run["resources"][None, :, 0],
                                run["y"][k][:, None] - run["resources"][None, :, 1]).min(axis=1)
        figures["by_mark"][minute] = {
            "delivered": int(run["delivered"][k]),
            "with_a_pickup": int((~without).sum()),
            "on_cpfa_c": int((run["strategy"][k] == CLUSTERED_STRATEGY).sum()),
            "searching_far": int((without & (to_resources > FAR_FROM_RESOURCES)).sum()),
            "nest_distance_without": float(distance[k][without].mean()) if without.any() else float("nan"),
        }
    # Metres a second while searching (the replay's state 0) before the first pickup, after the start's crowd.
    step = np.hypot(np.diff(run["x"], axis=0), np.diff(run["y"], axis=0)) / np.diff(run["time"])[:, None]
    searching = ((run["state"][1:] == SEARCHING) & (run["state"][:-1] == SEARCHING)
                 & (run["time"][1:, None] < first[None, :]) & (run["time"][1:, None] > 5))
    figures["search_speed"] = float(step[searching].mean()) if searching.any() else float("nan")
    at_first = [distance[frame_at(run, t), robot] for robot, t in enumerate(first) if np.isfinite(t)]
    figures["first_pickup_nest_distance"] = at_first
    figures["nearest_resource_nest_distance"] = float(np.hypot(*run["resources"].T).min())
    figures["working_robot_hours"] = float(np.clip(duration - first, 0, None).sum() / 3600)
    figures["delivered"] = int(run["delivered"][-1])
    figures["trail_time_share"] = float((run["pheromones"] > 0).mean())
    first_quarter = run["time"] <= min(900, duration)
    figures["trail_time_share_15"] = float((run["pheromones"][first_quarter] > 0).mean())
    result = run["header"]["run"]
    figures["pheromones_laid"] = result["pheromones_laid"]
    figures["site_fidelity_returns"] = result["site_fidelity_returns"]
    figures["delivered_by_minute"] = result["delivered_by_minute"]
    whole_minutes = range(int(duration // 60) + 1)
    figures["on_cpfa_c_by_minute"] = [int((run["strategy"][frame_at(run, 60 * m)] == CLUSTERED_STRATEGY).sum())
                                      for m in whole_minutes]
    return figures


def turning_share(strategy, options, settings, minutes):
    """Of the ticks a robot searches before its first pickup (after the start's first 5 s), the share it turns
    on the spot (heading changes, position does not): every tick of the first `minutes` of each trial."""
    scenario = forage.Scenario(**{**settings, "duration": 60 * minutes})
    turning = searching = 0
    for trial in range(options.trials):
        trace = forage.trace(strategy, options.distribution, seed=options.seed, trial=trial,
                             interval=1 / scenario.settings["ticks_per_second"], scenario=scenario)
        picked = np.maximum.accumulate(trace["state"] == CARRYING, axis=0)
        search = ((trace["state"][1:] == SEARCHING) & (trace["state"][:-1] == SEARCHING) & ~picked[1:]
                  & (trace["time"][1:, None] > 5))
        still = np.hypot(np.diff(trace["x"], axis=0), np.diff(trace["y"], axis=0)) == 0
        turned = np.diff(trace["heading"], axis=0) != 0
        searching += int(search.sum())
        turning += int((search & still & turned).sum())
    return turning / searching if searching else float("nan")


def same_run_until(first, second, options, settings):
    """The simulated seconds for which trial 0 of two strategies has every robot at the same place, to the bit
    (sampled every half second, the decision period)."""
    scenario = forage.Scenario(**settings)
    one, other = (forage.trace(forage.load_strategy(path), options.distribution, seed=options.seed, trial=0,
                               interval=0.5, scenario=scenario) for path in (first, second))
    same = ((one["x"] == other["x"]) & (one["y"] == other["y"])).all(axis=1)
    return float(one["time"][-1] if same.all() else one["time"][np.argmin(same)])


def summary(trials, marks):
    """Means over the trials (and pooled medians where a robot is the unit)."""
    mean = lambda key: float(np.mean([t[key] for t in trials]))  # noqa: E731
    by_mark = {m: {key: float(np.nanmean([t["by_mark"][m][key] for t in trials])) for key in trials[0]["by_mark"][m]}
               for m in marks}
    first = np.concatenate([t["first_pickup"] for t in trials])
    gaps = np.concatenate([t["gaps"] for t in trials])
    at_first = sum((t["first_pickup_nest_distance"] for t in trials), [])
    hours = sum(t["working_robot_hours"] for t in trials)
    delivered = np.array([t["delivered"] for t in trials], dtype=float)
    minutes = min(len(t["delivered_by_minute"]) for t in trials)
    return {
        "delivered": forage.summarise(delivered),
        "delivered_per_trial": delivered.tolist(),
        "by_mark": by_mark,
        "mean_delivered_by_minute": np.mean([t["delivered_by_minute"][:minutes] for t in trials], axis=0).tolist(),
        "mean_with_a_pickup_by_minute": [float(np.mean(first <= 60 * m) * trials[0]["first_pickup"].size)
                                         for m in range(minutes + 1)],
        "mean_on_cpfa_c_by_minute": np.mean([t["on_cpfa_c_by_minute"][:minutes + 1] for t in trials], axis=0).tolist(),
        "robots_never_picking_up": float(np.mean([np.isinf(t["first_pickup"]).sum() for t in trials])),
        "median_first_pickup_seconds": float(np.median(first)),
        "median_first_to_second_pickup_seconds": float(np.median(gaps)) if gaps.size else float("nan"),
        "median_first_pickup_nest_distance": float(np.median(at_first)) if at_first else float("nan"),
        "search_speed": float(np.nanmean([t["search_speed"] for t in trials])),
        "working_robot_hours": hours / len(trials),
        "delivered_per_working_robot_hour": float(delivered.sum() / hours) if hours else float("nan"),
        "pheromones_laid": mean("pheromones_laid"),
        "site_fidelity_returns": mean("site_fidelity_returns"),
        "trail_time_share": mean("trail_time_share"),
        "trail_time_share_15": mean("trail_time_share_15"),
        "nearest_resource_nest_distance": mean("nearest_resource_nest_distance"),
    }


def refuse(message):
    """Bad input: the message on standard error, exit status 2, nothing written."""
    print(f"adma_first_minutes: {message}", file=sys.stderr)
    sys.exit(2)


def forage_binary():
    return os.environ.get("FORAGE", str(REPOSITORY / "build" / "tools" / "forage"))


def run_forage(*arguments):
    result = subprocess.run([forage_binary(), *map(str, arguments)], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"forage {' '.join(map(str, arguments))} exited {result.returncode}:\n{result.stderr}")


def search_variant(adma, out):
    """The ADMA's CPFA_c with its CPFA_u's uninformed search turn omega (the turn its informed search decays to,
    too); its other six parameters are CPFA_c's."""
    parameters = adma.parameters
    names = forage.genome_spec()["names"]
    genome = np.array(parameters["clustered_strategy"], dtype=float)
    genome[names.index("omega")] = parameters["uniform_strategy"][names.index("omega")]
    clustered = forage.load_strategy(parameters["clustered_strategy_file"])
    path = out / f"{clustered.name}_uniform_search.yaml"
    forage.cpfa_strategy(genome, name=f"{clustered.name}_uniform_search",
                         evolved_for=clustered.evolved_for).save(str(path), overwrite=True)
    return path


def adma_on_variant(adma_path, adma, variant):
    """The ADMA file with the variant as its clustered strategy: after a first pickup its robots search with
    CPFA_u's turn too, so against the ADMA it measures what CPFA_c's turn does after the first pickup."""
    name = f"{adma.name}_on_{variant.stem}"
    uniform = Path(adma.parameters["uniform_strategy_file"]).resolve()
    lines = [f"# written by examples/adma_first_minutes.py: {Path(adma_path).resolve()} with {variant.name} as its "
             "clustered strategy"]
    for line in Path(adma_path).read_text().splitlines():
        key = line.split(":", 1)[0].strip()
        replacement = {"name": name, "uniform_strategy": f'"{uniform}"', "clustered_strategy": f'"{variant.name}"'}
        lines.append(f"{key}: {replacement[key]}" if key in replacement and not line.startswith((" ", "#")) else line)
    path = variant.parent / f"{name}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def table(results, marks):
    """The summary as a Markdown table, one column per strategy."""
    names = list(results)
    delivered = lambda r: (f"{r['delivered']['mean']:.1f} "  # noqa: E731
                           f"[{r['delivered']['ci95_low']:.1f}, {r['delivered']['ci95_high']:.1f}]")
    rows = [("resources delivered, mean [95% CI]", delivered)]
    far = f"robots without a pickup > {FAR_FROM_RESOURCES:g} m from every resource, minute {{m}}"
    per_mark = [("delivered by minute {m}", "delivered"),
                ("robots that have made a pickup, minute {m}", "with_a_pickup"),
                ("robots on CPFA_c, minute {m}", "on_cpfa_c"), (far, "searching_far"),
                ("their mean distance from the nest (m), minute {m}", "nest_distance_without")]
    for label, key in per_mark:
        rows += [(label.format(m=m), lambda r, m=m, key=key: f"{r['by_mark'][m][key]:.1f}") for m in marks]
    turning = f"share of that search spent turning on the spot (first {results[names[0]]['turning_minutes']:g} min)"
    whole_run = [("robots that never make a pickup", "robots_never_picking_up", "{:.1f}"),
                 ("search speed before the first pickup (m/s, frame to frame)", "search_speed", "{:.3f}"),
                 (turning, "turning_share", "{:.0%}"),
                 ("distance from the nest to the nearest resource (m)", "nearest_resource_nest_distance", "{:.1f}"),
                 ("median distance from the nest of a first pickup (m)", "median_first_pickup_nest_distance", "{:.1f}"),
                 ("median time from a first pickup to the next (s)", "median_first_to_second_pickup_seconds", "{:.0f}"),
                 ("robot-hours after a first pickup", "working_robot_hours", "{:.2f}"),
                 ("deliveries per robot-hour after a first pickup", "delivered_per_working_robot_hour", "{:.1f}"),
                 ("pheromones laid", "pheromones_laid", "{:.1f}"),
                 ("site-fidelity returns", "site_fidelity_returns", "{:.1f}"),
                 ("share of time with a trail on the nest's list, first 15 min", "trail_time_share_15", "{:.0%}"),
                 ("share of time with a trail on the nest's list, whole run", "trail_time_share", "{:.0%}")]
    rows += [(label, lambda r, key=key, form=form: form.format(r[key])) for label, key, form in whole_run]
    lines = ["| | " + " | ".join(names) + " |", "| --- |" + " --- |" * len(names)]
    for label, cell in rows:
        lines.append(f"| {label} | " + " | ".join(cell(results[name]) for name in names) + " |")
    return "\n".join(lines)


def plot(results, adma_name, path, footer):
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.4))
    for name, result in results.items():
        delivered = result["mean_delivered_by_minute"]
        line, = left.plot(range(len(delivered) + 1), [0, *delivered], label=name)
        picked = result["mean_with_a_pickup_by_minute"]
        right.plot(range(len(picked)), picked, color=line.get_color(), label=f"{name}: made a pickup")
        if name == adma_name:
            on_clustered = result["mean_on_cpfa_c_by_minute"]
            right.plot(range(len(on_clustered)), on_clustered, color=line.get_color(), linestyle="--",
                       label=f"{name}: on CPFA_c")
    left.set(xlabel="minute", ylabel="resources delivered so far (mean)", title="Deliveries")
    right.set(xlabel="minute", ylabel="robots (mean)", title="Robots that have made a first pickup")
    for axes in (left, right):
        axes.grid(alpha=0.3)
        axes.legend(fontsize="small")
    figure.text(0.01, 0.01, footer, fontsize=6, color="0.35", wrap=True)
    figure.tight_layout(rect=(0, 0.06, 1, 1))
    figure.savefig(path, dpi=90)
    plt.close(figure)


def provenance_lines(runs, options):
    header = runs[0]["header"]["provenance"]
    strategies = "; ".join(
        f"{s['name']} ({s['algorithm']}): " + " ".join(f"{Path(f['path']).name} {f['hash']}" for f in s["files"])
        for run in runs for s in run["header"]["provenance"]["strategies"])
    overrides = " ".join(f"{k}={v}" for k, v in header["overrides"].items())
    return (f"forage {header['forage_version']} commit {header['forage_commit']}; {options.distribution}, "
            f"scenario {header['scenario_source']}{' with ' + overrides if overrides else ''}; "
            f"seed {options.seed}, trials 0-{options.trials - 1} of forage evaluate --seed {options.seed} "
            f"--trials {options.trials}; strategies: {strategies}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("adma", nargs="?", default=str(REPOSITORY / "examples" / "adma_first_pickup.yaml"),
                        help="an ADMA file (default: examples/adma_first_pickup.yaml)")
    parser.add_argument("--distribution", "-d", default="clustered")
    parser.add_argument("--seed", type=int, default=1, help="base seed, as forage evaluate --seed")
    parser.add_argument("--trials", type=int, default=40, help="trials 0..T-1 of forage evaluate --seed S --trials T")
    parser.add_argument("--at", type=float, default=300, help="simulated seconds of the arena pictures (trial 0)")
    parser.add_argument("--out", required=True, help="directory to write the table, the plot and the pictures to")
    parser.add_argument("--quick", action="store_true", help="a small world and 2 trials (for the test suite)")
    options = parser.parse_args()
    settings = {}
    if options.quick:
        options.trials, options.at = 2, 60
        settings = {"duration": 300, "robots": 6, "resources": 200, "arena_size": 10}
    overrides = [argument for key, value in settings.items() for argument in ("--set", f"{key}={value}")]
    try:
        adma = forage.load_strategy(options.adma)
    except ValueError as error:
        refuse(str(error))
    if adma.algorithm != "adma":
        refuse(f"{options.adma}: not an ADMA file (algorithm {adma.algorithm})")
    out = Path(options.out)
    out.mkdir(parents=True, exist_ok=True)
    clustered = adma.parameters["clustered_strategy_file"]
    strategies = {adma.name: options.adma, forage.load_strategy(clustered).name: clustered}
    variant = search_variant(adma, out)
    strategies[variant.stem] = str(variant)
    both = adma_on_variant(options.adma, adma, variant)
    strategies[both.stem] = str(both)
    duration = forage.Scenario(**settings).settings["duration"]
    marks = [m for m in (1, 2, 5, 10, 15, 30, 60) if 60 * m <= duration]

    results, first_runs = {}, []
    with tempfile.TemporaryDirectory() as replays:
        for name, path in strategies.items():
            print(f"{name}: recording {options.trials} trials", file=sys.stderr)
            trials = []
            for trial in range(options.trials):
                replay = Path(replays) / f"{name}_{trial}.replay"
                run_forage("record", path, "-d", options.distribution, "--seed", options.seed, "--trial", trial,
                           "-o", replay, *overrides)
                run = read_replay(replay)
                if trial == 0:
                    first_runs.append(run)
                trials.append(trial_figures(run, marks))
                replay.unlink()
            results[name] = summary(trials, marks)
            results[name]["turning_minutes"] = min(10, duration / 60)
            results[name]["turning_share"] = turning_share(forage.load_strategy(path), options, settings,
                                                           results[name]["turning_minutes"])
    names = list(results)
    provenance = provenance_lines(first_runs, options)
    text = table(results, marks) + "\n\nPaired differences on the same trials (mean [95% CI], trials higher):\n\n"
    paired = {}
    pairs = ((names[0], names[1]), (names[2], names[1]), (names[0], names[2]), (names[0], names[3]),
             (names[3], names[2]))
    for one, other in pairs:
        difference = np.array(results[one]["delivered_per_trial"]) - np.array(results[other]["delivered_per_trial"])
        figures = {**forage.summarise(difference), "higher": int((difference > 0).sum())}
        paired[f"{one} - {other}"] = figures
        text += (f"- {one} - {other}: {figures['mean']:.1f} [{figures['ci95_low']:.1f}, {figures['ci95_high']:.1f}], "
                 f"{figures['higher']} of {difference.size} trials higher\n")
    same_until = same_run_until(strategies[names[0]], strategies[names[2]], options, settings)
    first_pickup = float(first_runs[0]["pickup_time"].min()) if first_runs[0]["pickup_time"].size else float("nan")
    text += (f"\nTrial 0: {names[0]} and {names[2]} have every robot at the same place (to the bit, every 0.5 s) "
             f"until {same_until:g} s; {names[0]}'s first pickup is at {first_pickup:g} s.\n")
    text += f"\n{provenance}\n"
    (out / "first_minutes.md").write_text(text)
    (out / "first_minutes.json").write_text(json.dumps(
        {"provenance": provenance, "command": " ".join(sys.argv), "marks": marks,
         "paired_differences": paired, "trial_0_same_run_until": same_until,
         "trial_0_first_pickup": first_pickup, "strategies": results}, indent=1, default=float))
    plot(results, adma.name, out / "first_minutes.png", provenance)
    for name, path in strategies.items():
        run_forage("render", path, "-d", options.distribution, "--seed", options.seed, "--trial", 0,
                   "--at", options.at, "--trail", options.at, "--pixels", 480, "-o", out / f"arena_{name}.png",
                   *overrides)
    print(text)
    print(f"Wrote {out}/first_minutes.md, first_minutes.json, first_minutes.png and arena_*.png")


if __name__ == "__main__":
    main()
