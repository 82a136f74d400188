#!/usr/bin/env python3
"""forage against ARGoS on the same resource layouts (docs/fidelity.md, "CPFA_c
on clustered, layout by layout").

On piles, most of a cell's spread is the layout: where the piles fall decides
more than the robots do (CPFA_c on clustered: SD 70-90 in both simulators).
Compared run against run, the two simulators then need hundreds of runs to
agree within 10%. Here both run on one layout at a time: for each seed S,
forage's trial S (tools/argos/forage_trace.py, which writes its starting
resources) and an ARGoS run of seed S on those resources (tools/argos/trace.sh
--resources). The layout cancels in the difference of each pair.

Prints each layout's deliveries in both and their trips (seconds from a pickup
to its delivery, from a delivery to the robot's next pickup), then the means,
the ratio of the means with a bootstrap 95% CI over layouts, and the mean
paired difference with its standard error. Traces are kept in --out; a layout
whose two traces are there is not run again, so a cut run continues, and a
trace's counts are kept beside it (TRACE.trips.json), so it is not counted again.

  paired_layouts.py --forage build/tools/forage --work ~/argos-work --out pairs \\
      --strategy CPFA_c --distribution clustered --seeds 1-20 [--seconds 3600] [--set robots=48 ...]

With --rows-out CSV it also appends each pair's ARGoS run to CSV as a row of
docs/fidelity-argos-reference.csv's columns with layout "forage", once per
seed, so that `forage fidelity` compares that cell pair by pair (it runs
forage's trial of --seed S again for ARGoS's seed S). The scenario column is
the --set settings and, unless 3600, duration=SECONDS, in the order of
run_cells.py; argos_seconds is the traced run's CPU time (empty where a kept
trace has none recorded).

With --on-argos-layouts, the other way round: forage on ARGoS's own layouts.
For each seed S, ARGoS's run of seed S (the reference run, on the plugin's own
placement: tools/argos/trace.sh --layout-out) writes the layout it started
from, and forage runs --forage-trials trials (default 5) on that layout with
the scenario setting resources_file (forage evaluate --seed S). Each layout's
ARGoS run is then set against the mean of forage's trials on it, in the same
summary. Kept in --out: seed-S-argos-layout.csv, seed-S-argos.txt (the run's
deliveries; its trace is counted and dropped) and seed-S-forage.json (forage
evaluate's output), so a cut run continues. With --argos-reference CSV, ARGoS
is not run again: each seed's deliveries are its row of CSV (this cell and
scenario, layout "own"; run_cells.py's reference runs) and its layout comes
from a one-second run of the seed (the plugin places the resources before the
first tick), so the comparison costs seconds of ARGoS, not hours.

  paired_layouts.py --forage build/tools/forage --work ~/argos-work --out on-argos-48 --on-argos-layouts \\
      --strategy CPFA_c --distribution clustered --seeds 1-20 --seconds 1800 --set robots=48
  paired_layouts.py --forage build/tools/forage --work ~/argos-work --out on-argos-ddsa --on-argos-layouts \\
      --argos-reference docs/fidelity-argos-reference.csv --strategy ddsa --distribution clustered --seeds 1-60

With --placements, it compares the two placements instead, running nothing
but the first second: forage's layouts of trials --seeds against CPFA-ARGoS's own
of ARGoS seeds --seeds, by the mean distance of a layout's resources from the
nest and of its 64 nearest (the pile a swarm empties first).

Needs tools/argos/build.sh ... --trace and the forage Python module (PYTHONPATH=build/python;
--on-argos-layouts needs only the forage program).
"""
import argparse
import csv
import json
import math
import os
import random
import resource
import statistics
import subprocess
import sys

import crowd_metrics  # the harness's scripts, beside this one
import run_cells

HERE = os.path.dirname(os.path.abspath(__file__))


def seed_list(text):
    seeds = []
    for part in text.split(","):
        first, _, last = part.partition("-")
        seeds += range(int(first), int(last or first) + 1)
    return seeds


def trips(path):
    """Deliveries and trip times of a trace (carrying 0 -> 1 a pickup, 1 -> 0 a delivery).

    Counting a whole trace takes tens of seconds, so the counts are kept beside
    it (TRACE.trips.json) and read back while the trace's size and time stamp
    are those they were counted from."""
    path = os.fspath(path)
    kept = path + ".trips.json"
    stamp = os.stat(path)
    stamp = [stamp.st_size, stamp.st_mtime_ns]
    try:
        with open(kept) as handle:
            counts = json.load(handle)
        if counts["trace"] == stamp:
            return counts["deliveries"], counts["to_delivery"], counts["to_pickup"]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    deliveries, to_delivery, to_pickup = count_trips(path)
    with open(kept + ".tmp", "w") as handle:
        json.dump({"trace": stamp, "deliveries": deliveries, "to_delivery": to_delivery, "to_pickup": to_pickup},
                  handle)
    os.replace(kept + ".tmp", kept)
    return deliveries, to_delivery, to_pickup


def count_trips(path):
    carrying, picked, delivered = {}, {}, {}
    deliveries, to_delivery, to_pickup = 0, [], []
    ticks_per_second = crowd_metrics.read_clock(path, 16)  # traces from before the clock line are CPFA's
    with open(path) as handle:
        for row in csv.DictReader(line for line in handle if not line.startswith("#")):
            robot, tick, now = row["robot"], int(row["tick"]), row["carrying"] == "1"
            before = carrying.get(robot, False)
            if now and not before:
                picked[robot] = tick
                if robot in delivered:
                    to_pickup.append((tick - delivered[robot]) / ticks_per_second)
            if before and not now:
                deliveries += 1
                delivered[robot] = tick
                to_delivery.append((tick - picked[robot]) / ticks_per_second)
            carrying[robot] = now
    return deliveries, to_delivery, to_pickup


def settings(options):
    return [argument for item in options.set for argument in ("--set", item)]


def run_forage_trace(options, seed, out, layout, seconds):
    """forage's trial `seed`: its trace to `out`, its starting resources to `layout`."""
    subprocess.run([sys.executable, os.path.join(HERE, "forage_trace.py"), options.strategy, options.distribution,
                    str(seed), out, "--resources-out", layout, "--seconds", str(seconds), *settings(options)],
                   check=True)


def run_argos_trace(options, seed, out, seconds, *extra):
    """ARGoS's run of `seed` with the tracer (extra: trace.sh's --resources or --layout-out)."""
    subprocess.run([os.path.join(HERE, "trace.sh"), "--forage", options.forage, "--work", options.work, "--out", out,
                    "--strategy", options.strategy, "--distribution", options.distribution, "--seed", str(seed),
                    "--seconds", str(seconds), *extra, *settings(options)], check=True, stdout=subprocess.DEVNULL)


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_pair(options, seed):
    stem = os.path.join(options.out, f"seed-{seed}")
    forage_trace, argos_trace, layout = stem + "-forage.csv", stem + "-argos.csv", stem + "-layout.csv"
    if not os.path.exists(forage_trace):
        run_forage_trace(options, seed, forage_trace + ".tmp", layout, options.seconds)
        os.replace(forage_trace + ".tmp", forage_trace)
    if not os.path.exists(argos_trace):
        before = children_cpu_seconds()
        run_argos_trace(options, seed, argos_trace + ".tmp", options.seconds, "--resources", layout)
        with open(stem + "-argos-seconds.txt", "w") as handle:
            handle.write(f"{children_cpu_seconds() - before:.2f}\n")
        os.replace(argos_trace + ".tmp", argos_trace)
    return trips(argos_trace), trips(forage_trace)


def scenario_column(options):
    """The reference CSV's scenario column of these runs, as run_cells.py writes it."""
    parts = list(options.set) + ([] if options.seconds == 3600 else [f"duration={options.seconds:g}"])
    return " ".join(parts) if parts else "default"


def append_row(options, seed, delivered):
    """The pair's ARGoS run as a reference row (layout "forage"), unless the CSV has it."""
    cell, scenario = f"{options.strategy}/{options.distribution}", scenario_column(options)
    header = run_cells.header_of(options.rows_out)
    if header not in (None, run_cells.HEADER):
        sys.exit(f"paired_layouts: {options.rows_out}: expected the header {run_cells.HEADER}")
    if os.path.exists(options.rows_out):
        with open(options.rows_out) as handle:
            rows = [line.rstrip("\n").split(",") for line in handle if line.strip() and not line.startswith("#")]
        if any(row[0] == cell and row[3] == scenario and row[4] == "forage" and row[5] == str(seed) for row in rows[1:]):
            return
    seconds_file = os.path.join(options.out, f"seed-{seed}-argos-seconds.txt")
    seconds = float(open(seconds_file).read()) if os.path.exists(seconds_file) else None
    run_cells.Csv(options.rows_out).append(cell, options.strategy, options.distribution, scenario, seed, delivered,
                                           seconds, layout="forage")


def write_atomically(path, text):
    with open(path + ".tmp", "w") as handle:
        handle.write(text)
    os.replace(path + ".tmp", path)


def reference_deliveries(options):
    """{seed: deliveries} of this cell and scenario's runs on the plugin's own layouts in --argos-reference."""
    cell, scenario = f"{options.strategy}/{options.distribution}", scenario_column(options)
    path = options.argos_reference
    if run_cells.header_of(path) is None:
        sys.exit(f"paired_layouts: {path}: expected a reference CSV with the header {run_cells.HEADER}")
    runs = run_cells.read_own_runs(path)
    deliveries = {seed: delivered for (row_cell, row_scenario, seed), delivered in runs.items()
                  if (row_cell, row_scenario) == (cell, scenario)}
    missing = [seed for seed in options.seeds if seed not in deliveries]
    if missing:
        sys.exit(f"paired_layouts: {path}: no run of {cell} in scenario '{scenario}' on the plugin's own layout "
                 f"for seed(s) {', '.join(map(str, missing))}")
    return deliveries


def argos_on_its_layout(options, seed, reference):
    """ARGoS's run of `seed` on its own placement: its deliveries, and its layout written beside them.

    With `reference` ({seed: deliveries} of --argos-reference) the deliveries are the reference run's."""
    stem = os.path.join(options.out, f"seed-{seed}-argos")
    layout, result = stem + "-layout.csv", stem + ".txt"
    if reference is not None:
        # The plugin places the resources from the seed before the first tick, so a one-second run lays
        # the reference run's layout; its deliveries are the reference's.
        if not os.path.exists(layout):
            run_argos_trace(options, seed, os.devnull, 1, "--layout-out", layout + ".tmp")
            os.replace(layout + ".tmp", layout)
        return reference[seed], layout
    if not (os.path.exists(result) and os.path.exists(layout)):
        trace = stem + "-trace.csv.tmp"
        run_argos_trace(options, seed, trace, options.seconds, "--layout-out", layout + ".tmp")
        deliveries, _, _ = trips(trace)
        os.remove(trace)
        os.replace(layout + ".tmp", layout)
        write_atomically(result, f"{deliveries}\n")
    with open(result) as handle:
        return int(handle.read()), layout


def forage_on_layout(options, seed, layout):
    """forage's --forage-trials trials (seed `seed`) on `layout`: their deliveries."""
    result = os.path.join(options.out, f"seed-{seed}-forage.json")
    if not os.path.exists(result):
        command = [options.forage, "evaluate", options.strategy, "-d", options.distribution,
                   "--trials", str(options.forage_trials), "--seed", str(seed), "--json", *settings(options),
                   "--set", f"duration={options.seconds:g}", "--set", f"resources_file={os.path.abspath(layout)}"]
        if options.threads is not None:
            command += ["--threads", str(options.threads)]
        run = subprocess.run(command, check=True, capture_output=True, text=True)
        write_atomically(result, run.stdout)
    with open(result) as handle:
        report = json.load(handle)
    return [run["delivered"] for run in report["evaluations"][0]["runs"]]


def compare_on_argos_layouts(options):
    reference = reference_deliveries(options) if options.argos_reference else None
    argos, forage = [], []
    for seed in options.seeds:
        a, layout = argos_on_its_layout(options, seed, reference)
        trials = forage_on_layout(options, seed, layout)
        argos.append(a)
        forage.append(mean(trials))
        spread = statistics.stdev(trials) if len(trials) > 1 else math.nan
        print(f"layout {seed:>4}: ARGoS {a:5d}  forage {mean(trials):7.1f} (SD {spread:.1f}, {len(trials)} trials)",
              flush=True)
    print_summary(argos, forage, f"{len(argos)} of ARGoS's layouts, forage {options.forage_trials} trials each")


def print_summary(argos, forage, what):
    differences = [f - a for a, f in zip(argos, forage)]
    low, high = ratio_interval(argos, forage)
    error = statistics.stdev(differences) / math.sqrt(len(differences)) if len(differences) > 1 else math.nan
    print(f"{what}: ARGoS mean {mean(argos):.1f}, forage mean {mean(forage):.1f}, "
          f"forage / ARGoS {sum(forage) / max(sum(argos), 1):.3f} (95% CI [{low:.3f}, {high:.3f}]), "
          f"paired difference {mean(differences):+.1f} (SE {error:.1f})")


def read_layout(path):
    with open(path) as handle:
        return [(float(row["x"]), float(row["y"])) for row in csv.DictReader(handle)]


def compare_placements(options):
    measures = {"ARGoS": ([], []), "forage": ([], [])}
    for seed in options.seeds:
        forage_layout = os.path.join(options.out, f"placement-{seed}-forage.csv")
        argos_layout = os.path.join(options.out, f"placement-{seed}-argos.csv")
        if not os.path.exists(forage_layout):
            run_forage_trace(options, seed, os.devnull, forage_layout, 1)
        if not os.path.exists(argos_layout):
            run_argos_trace(options, seed, os.devnull, 1, "--layout-out", argos_layout)
        for name, path in (("ARGoS", argos_layout), ("forage", forage_layout)):
            distances = sorted(math.hypot(x, y) for x, y in read_layout(path))
            measures[name][0].append(mean(distances))
            measures[name][1].append(mean(distances[:64]))
    for name, (all_resources, nearest) in measures.items():
        error = [statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else math.nan for v in (all_resources, nearest)]
        print(f"{name:>6} placement, {len(nearest)} layouts: resources {mean(all_resources):.2f} m from the nest "
              f"(SE {error[0]:.2f}), the 64 nearest {mean(nearest):.2f} m (SE {error[1]:.2f})")


def mean(values):
    return statistics.fmean(values) if values else math.nan


def ratio_interval(argos, forage, draws=10000):
    pick = random.Random(1)
    ratios = []
    for _ in range(draws):
        sample = [pick.randrange(len(argos)) for _ in argos]
        ratios.append(sum(forage[i] for i in sample) / max(sum(argos[i] for i in sample), 1))
    ratios.sort()
    return ratios[int(0.025 * draws)], ratios[int(0.975 * draws) - 1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--forage", required=True, help="the forage program (for forage argos-xml)")
    parser.add_argument("--work", required=True, help="build.sh's work directory")
    parser.add_argument("--out", required=True, help="directory for the layouts and traces")
    parser.add_argument("--strategy", default="CPFA_c", help="a CPFA strategy or ddsa (the tracer wraps the plugin's loop functions)")
    parser.add_argument("--distribution", default="clustered")
    parser.add_argument("--seeds", default="1-20", type=seed_list, help="e.g. 1-20 or 1,4,7")
    parser.add_argument("--seconds", type=float, default=3600)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="scenario override")
    parser.add_argument("--placements", action="store_true", help="compare the two placements (see above)")
    parser.add_argument("--rows-out", metavar="CSV", help="append the ARGoS runs as reference rows (see above)")
    parser.add_argument("--on-argos-layouts", action="store_true", help="forage on ARGoS's own layouts (see above)")
    parser.add_argument("--forage-trials", type=int, default=5, help="forage's trials a layout (--on-argos-layouts)")
    parser.add_argument("--threads", type=int, help="forage evaluate's --threads (--on-argos-layouts)")
    parser.add_argument("--argos-reference", metavar="CSV",
                        help="--on-argos-layouts: ARGoS's deliveries from these reference runs, each layout from a "
                             "one-second run of its seed (see above)")
    options = parser.parse_args()
    if options.placements and options.on_argos_layouts:
        parser.error("--placements and --on-argos-layouts are two different comparisons: give one")
    if options.on_argos_layouts and options.rows_out:
        parser.error("--rows-out writes ARGoS's runs on forage's layouts; --on-argos-layouts runs ARGoS on its own "
                     "(its reference runs, which run_cells.py writes)")
    if any(item.startswith("duration=") for item in options.set):
        parser.error("give the runs' length with --seconds (the placements run one second), not --set duration=")
    if options.argos_reference and not options.on_argos_layouts:
        parser.error("--argos-reference goes with --on-argos-layouts")
    if options.forage_trials < 1:
        parser.error("--forage-trials must be at least 1")
    os.makedirs(options.out, exist_ok=True)
    if options.placements:
        compare_placements(options)
        return
    if options.on_argos_layouts:
        compare_on_argos_layouts(options)
        return
    argos, forage, argos_trips, forage_trips = [], [], ([], []), ([], [])
    for seed in options.seeds:
        (a, a_delivery, a_pickup), (f, f_delivery, f_pickup) = run_pair(options, seed)
        if options.rows_out:
            append_row(options, seed, a)
        argos.append(a)
        forage.append(f)
        for kept, new in zip(argos_trips + forage_trips, (a_delivery, a_pickup, f_delivery, f_pickup)):
            kept.extend(new)
        print(f"layout {seed:>4}: ARGoS {a:5d}  forage {f:5d}  pickup->delivery {mean(a_delivery):6.1f} / "
              f"{mean(f_delivery):6.1f} s  delivery->pickup {mean(a_pickup):6.1f} / {mean(f_pickup):6.1f} s", flush=True)
    print_summary(argos, forage, f"{len(argos)} layouts")
    print(f"trips (ARGoS / forage): pickup->delivery {mean(argos_trips[0]):.1f} / {mean(forage_trips[0]):.1f} s, "
          f"delivery->pickup {mean(argos_trips[1]):.1f} / {mean(forage_trips[1]):.1f} s")


if __name__ == "__main__":
    main()
