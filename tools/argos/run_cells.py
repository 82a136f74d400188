#!/usr/bin/env python3
"""Runs ARGoS (CPFA-ARGoS / DDSA-ARGoS, built by tools/argos/build.sh) over
N seeds per cell and appends each run's score to a CSV that
`forage fidelity --argos CSV` reads:

    cell,algorithm,distribution,scenario,layout,seed,resources_delivered,argos_seconds

A cell is STRATEGY/DISTRIBUTION (e.g. CPFA_u/uniform, ddsa/powerlaw). The
experiment file of every run is written by `forage argos-xml`, so ARGoS runs
the same scenario as forage. The scenario column says which: "default", or
the --set overrides as KEY=VALUE separated by spaces, in the order given
(with --scenario FILE first as scenario=FILE); `forage fidelity` runs forage
on each row's scenario and never pools runs of different scenarios.

Seeds are run in batches across all cells (every cell gets seeds 1-5, then
6-10, ...) so a partial CSV is already usable. Each run has its own directory
WORK/runs/SCENARIO/CELL/seed-S (experiment.argos, stdout.txt, stderr.txt,
result.txt, scenario.txt); runs of this scenario already in the CSV are
skipped, so an interrupted sweep resumes where it stopped, and a run
directory whose scenario.txt is not this scenario is never read. A run directory
is locked for as long as its argos3 runs: a sweep stopped mid-run leaves that
run going, and the same command started again reports the seed as failed
("still holds it") instead of running it twice; run it again once that run
has ended. argos_seconds is the CPU time (user + system) of the argos3 process.

Python standard library only.
"""
import argparse
import concurrent.futures
import fcntl
import os
import re
import subprocess
import sys
import threading
import time

HEADER = "cell,algorithm,distribution,scenario,layout,seed,resources_delivered,argos_seconds"
# A CSV from before the layout column (every run on the plugin's own layout) is
# still read, and appended to in its own columns.
HEADER_WITHOUT_LAYOUT = "cell,algorithm,distribution,scenario,seed,resources_delivered,argos_seconds"


def header_of(csv_path):
    """The CSV's header line, or None for a file that is missing or has none yet."""
    if not os.path.exists(csv_path):
        return None
    with open(csv_path) as stream:
        for line in stream:
            line = line.strip()
            if line and not line.startswith("#"):
                return line
    return None
DEFAULT_CELLS = [f"{s}/{d}" for s in ("CPFA_u", "CPFA_c", "ddsa") for d in ("uniform", "clustered", "powerlaw")]
# Both plugins print "<simulated seconds>, <resources collected>" when the
# experiment ends (PrintFinalScore="1"); the last such line is the score.
SCORE_LINE = re.compile(r"^\s*(\d+(?:\.\d*)?),\s*(\d+(?:\.\d*)?)\s*$")


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        if "-" in part:
            low, high = part.split("-", 1)
            seeds.extend(range(int(low), int(high) + 1))
        else:
            seeds.append(int(part))
    if not seeds or min(seeds) < 1:
        raise ValueError("seeds must be whole numbers from 1 (ARGoS takes 0 as 'seed from the clock')")
    return seeds


def read_score(stdout_text):
    score = None
    for line in stdout_text.splitlines():
        match = SCORE_LINE.match(line)
        if match:
            score = float(match.group(2))
    return score


def read_done(csv_path):
    """(cell, scenario, seed) of the CSV's runs on the plugin's own layouts."""
    return set(read_own_runs(csv_path))


def read_own_runs(csv_path):
    """{(cell, scenario, seed): resources delivered} of the CSV's runs on the plugin's own layouts."""
    runs = {}
    header = header_of(csv_path)
    if header is None:
        return runs
    if header not in (HEADER, HEADER_WITHOUT_LAYOUT):
        sys.exit(f"run_cells: {csv_path}: expected the header {HEADER}")
    columns = header.count(",") + 1
    with open(csv_path) as stream:
        for number, line in enumerate(stream, 1):
            line = line.strip()
            if not line or line.startswith("#") or line == header:
                continue
            fields = line.split(",")
            if len(fields) != columns:
                sys.exit(f"run_cells: {csv_path}:{number}: expected {columns} columns ({header})")
            if columns == 7:
                fields.insert(4, "own")
            if fields[4] == "own":
                runs[(fields[0], fields[3], int(fields[5]))] = int(fields[6])
    return runs


class Csv:
    """Appends rows under a lock, each flushed to disk before the next run starts."""

    def __init__(self, path):
        self.path = path
        self.lock = threading.Lock()
        self.with_layout = header_of(path) != HEADER_WITHOUT_LAYOUT
        if not os.path.exists(path) or os.path.getsize(path) == 0:
            with open(path, "w") as stream:
                stream.write(HEADER + "\n")

    def append(self, cell, strategy, distribution, scenario, seed, score, seconds, layout="own"):
        """seconds None: not recorded (an empty column); layout other than "own" needs the layout column."""
        if not self.with_layout and layout != "own":
            sys.exit(f"run_cells: {self.path}: a run on {layout}'s layout needs the layout column ({HEADER})")
        columns = [layout] if self.with_layout else []
        cpu = "" if seconds is None else f"{seconds:.2f}"
        row = ",".join([cell, strategy, distribution, scenario, *columns, str(seed), f"{score:g}", cpu])
        with self.lock:
            with open(self.path, "a") as stream:
                stream.write(row + "\n")
                stream.flush()
                os.fsync(stream.fileno())


def environment(work):
    prefix = os.path.join(work, "prefix")
    env = dict(os.environ)
    libraries = [os.path.join(prefix, "lib", "argos3")]
    for plugin in ("CPFA-ARGoS/source/CPFA", "CPFA-ARGoS/source/Base", "DDSA-ARGoS/source/DSA", "DDSA-ARGoS/source/Base"):
        libraries.append(os.path.join(work, "build", plugin))
    env["LD_LIBRARY_PATH"] = ":".join(libraries + ([env["LD_LIBRARY_PATH"]] if env.get("LD_LIBRARY_PATH") else []))
    env["ARGOS_PLUGIN_PATH"] = os.path.join(prefix, "lib", "argos3")
    return env, os.path.join(prefix, "bin", "argos3")


def library_directory(work, strategy):
    if strategy.lower() == "ddsa":
        return os.path.join(work, "build", "DDSA-ARGoS", "source", "DSA")
    return os.path.join(work, "build", "CPFA-ARGoS", "source", "CPFA")


def scenario_key(args):
    """The scenario column: what forage needs to run the same scenario."""
    parts = ([f"scenario={args.scenario}"] if args.scenario else []) + list(args.set or [])
    for part in parts:
        if "," in part or "\n" in part:
            sys.exit(f"run_cells: '{part}': a scenario setting may not hold a comma or a line break")
    return " ".join(parts) if parts else "default"


def scenario_directory(scenario):
    """A file-system name for a scenario column."""
    return "default" if scenario == "default" else re.sub(r"[^A-Za-z0-9_.=-]+", "_", scenario)


def run_one(args, env, argos3, cell, seed):
    strategy, distribution = cell.split("/", 1)
    scenario = scenario_key(args)
    directory = os.path.join(args.work, "runs", scenario_directory(scenario), cell.replace("/", "_"), f"seed-{seed}")
    os.makedirs(os.path.join(directory, "results"), exist_ok=True)
    # The lock goes to argos3 with its file descriptor, so it is held for as
    # long as the run lives, even past a sweep that was stopped mid-run: the
    # next sweep then never starts a second run in the same directory.
    with open(os.path.join(directory, "run.lock"), "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return (cell, strategy, distribution, seed, None, None,
                    f"{directory}: an argos3 run still holds it (of a sweep stopped mid-run?): wait for it or kill it")
        return run_locked(args, env, argos3, cell, seed, directory, lock)


def run_locked(args, env, argos3, cell, seed, directory, lock):
    strategy, distribution = cell.split("/", 1)
    scenario = scenario_key(args)
    scenario_path = os.path.join(directory, "scenario.txt")
    if os.path.exists(scenario_path):
        with open(scenario_path) as stream:
            recorded = stream.read().strip()
        if recorded != scenario:
            return (cell, strategy, distribution, seed, None, None,
                    f"{directory} holds a run of scenario '{recorded}', not '{scenario}'")
    else:
        for stale in ("result.txt", "stdout.txt"):  # of a run that did not record its scenario
            if os.path.exists(os.path.join(directory, stale)):
                os.remove(os.path.join(directory, stale))
        with open(scenario_path, "w") as stream:
            stream.write(scenario + "\n")
    result_path = os.path.join(directory, "result.txt")
    if os.path.exists(result_path):  # finished before the CSV row was written
        with open(result_path) as stream:
            score, seconds = stream.read().split()
        return cell, strategy, distribution, seed, float(score), float(seconds), None
    experiment = os.path.join(directory, "experiment.argos")
    xml = [args.forage, "argos-xml", strategy, "-d", distribution, "--seed", str(seed),
           "--library-dir", library_directory(args.work, strategy), "--out", experiment]
    if args.scenario:
        xml += ["--scenario", args.scenario]
    for setting in args.set or []:
        xml += ["--set", setting]
    made = subprocess.run(xml, capture_output=True, text=True)
    if made.returncode != 0:
        return cell, strategy, distribution, seed, None, None, "forage argos-xml: " + made.stderr.strip()
    with open(os.path.join(directory, "stdout.txt"), "w") as out, open(os.path.join(directory, "stderr.txt"), "w") as err:
        process = subprocess.Popen(["nice", "-n", str(args.nice), argos3, "-n", "-z", "-c", experiment],
                                   cwd=directory, env=env, stdout=out, stderr=err, pass_fds=(lock.fileno(),))
        _, status, usage = os.wait4(process.pid, 0)
        process.returncode = os.waitstatus_to_exitcode(status)
    seconds = usage.ru_utime + usage.ru_stime
    with open(os.path.join(directory, "stdout.txt")) as stream:
        score = read_score(stream.read())
    if process.returncode != 0 or score is None:
        with open(os.path.join(directory, "stderr.txt")) as stream:
            tail = stream.read().strip().splitlines()[-3:]
        return cell, strategy, distribution, seed, None, None, f"argos3 exit {process.returncode}, no score; " + " | ".join(tail)
    with open(result_path + ".tmp", "w") as stream:
        stream.write(f"{score:g} {seconds:.2f}\n")
    os.replace(result_path + ".tmp", result_path)
    return cell, strategy, distribution, seed, score, seconds, None


def write_status(path, csv_path, cells, seeds, failures, finished):
    counts = {cell: 0 for cell in cells}
    for cell, _, _ in read_done(csv_path):
        counts[cell] = counts.get(cell, 0) + 1
    lines = [f"# ARGoS runs: {csv_path}", "",
             f"{'finished' if finished else 'running'}, updated {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}; "
             f"{sum(counts.values())} rows of {len(cells) * len(seeds)} (seeds {seeds[0]}-{seeds[-1]} per cell)", "",
             "| cell | runs done |", "| --- | --- |"]
    lines += [f"| {cell} | {counts.get(cell, 0)} |" for cell in cells]
    if failures:
        lines += ["", "Failed runs (see their stderr.txt):"] + [f"- {failure}" for failure in failures]
    with open(path + ".tmp", "w") as stream:
        stream.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--work", default=os.path.expanduser("~/argos-work"), help="build.sh's work directory (default: %(default)s)")
    parser.add_argument("--forage", required=True, help="the forage program (build/tools/forage)")
    parser.add_argument("--out", required=True, help="CSV to append to (created with its header)")
    parser.add_argument("--cells", default=",".join(DEFAULT_CELLS), help="comma-separated STRATEGY/DISTRIBUTION (default: the nine)")
    parser.add_argument("--seeds", default="1-20", help="e.g. 1-20 or 1,4,7 (default: %(default)s)")
    parser.add_argument("--batch", type=int, default=5, help="seeds per cell before the next cell (default: %(default)s)")
    parser.add_argument("--jobs", "-P", type=int, default=2, help="ARGoS runs at once (default: %(default)s)")
    parser.add_argument("--nice", type=int, default=10, help="niceness of each argos3 run (default: %(default)s)")
    parser.add_argument("--scenario", help="forage scenario file (as forage --scenario)")
    parser.add_argument("--set", action="append", help="forage scenario override KEY=VALUE (repeatable)")
    parser.add_argument("--status", help="also keep a markdown summary of progress in this file")
    args = parser.parse_args()
    try:
        seeds = parse_seeds(args.seeds)
    except ValueError as error:
        parser.error(f"--seeds {args.seeds}: {error}")
    cells = [cell for cell in args.cells.split(",") if cell]
    for cell in cells:
        if "/" not in cell:
            parser.error(f"--cells: '{cell}' is not STRATEGY/DISTRIBUTION")
    env, argos3 = environment(args.work)
    if not os.access(argos3, os.X_OK):
        sys.exit(f"run_cells: {argos3} not found: run tools/argos/build.sh --work {args.work} first")

    csv = Csv(args.out)
    done = read_done(args.out)
    scenario = scenario_key(args)
    order = []  # every cell's first batch of seeds (seed by seed across the cells), then the next batch, ...
    for start in range(0, len(seeds), args.batch):
        for seed in seeds[start:start + args.batch]:
            order += [(cell, seed) for cell in cells if (cell, scenario, seed) not in done]
    print(f"run_cells: {len(order)} runs to do ({len(done)} already in {args.out}), {args.jobs} at a time", flush=True)
    failures = []
    if args.status:
        write_status(args.status, args.out, cells, seeds, failures, False)
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, args, env, argos3, cell, seed) for cell, seed in order]
        for future in concurrent.futures.as_completed(futures):
            cell, strategy, distribution, seed, score, seconds, error = future.result()
            if error:
                failures.append(f"{cell} seed {seed}: {error}")
                print(f"run_cells: FAILED {cell} seed {seed}: {error}", file=sys.stderr, flush=True)
            else:
                csv.append(cell, strategy, distribution, scenario, seed, score, seconds)
                print(f"run_cells: {cell} seed {seed}: {score:g} resources ({seconds:.1f} s CPU)", flush=True)
            if args.status:
                write_status(args.status, args.out, cells, seeds, failures, False)
    if args.status:
        write_status(args.status, args.out, cells, seeds, failures, True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
