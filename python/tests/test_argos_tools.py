"""The ARGoS harness's forage side (tools/argos/forage_trace.py, and the trips
paired_layouts.py reads from a trace): a trace must say what forage's robots
did, or every comparison against ARGoS's trace is wrong where it looks right."""
import csv
import json
import os
import subprocess
import sys
import time

import forage

from conftest import BINARY, SOURCE

sys.path.insert(0, str(SOURCE / "tools" / "argos"))
import crowd_metrics  # noqa: E402
import paired_layouts  # noqa: E402  (a script of the harness, not a package)

SCRIPT = SOURCE / "tools" / "argos" / "forage_trace.py"
SCENARIO = {"duration": 600, "robots": 6, "resources": 200, "arena_size": 10}


def run_trace(tmp_path, strategy, distribution, seed):
    out, layout = tmp_path / "trace.csv", tmp_path / "layout.csv"
    settings = [argument for key, value in SCENARIO.items() if key != "duration"
                for argument in ("--set", f"{key}={value}")]
    subprocess.run([sys.executable, str(SCRIPT), strategy, distribution, str(seed), str(out),
                    "--seconds", str(SCENARIO["duration"]), "--resources-out", str(layout), *settings],
                   check=True, capture_output=True, text=True)
    with open(layout) as handle:
        resources = [(float(row["x"]), float(row["y"])) for row in csv.DictReader(handle)]
    return out, resources


def test_the_carrying_column_counts_the_trials_deliveries(tmp_path):
    trace, _ = run_trace(tmp_path, "CPFA_u", "uniform", 3)
    deliveries, to_delivery, to_pickup = paired_layouts.trips(trace)
    trial = forage.trace(forage.load_strategy("CPFA_u"), "uniform", seed=3, interval=600.0,
                         scenario=forage.Scenario(**SCENARIO))
    assert trial["result"]["delivered"] > 5
    assert deliveries == trial["result"]["delivered"]
    assert len(to_delivery) == deliveries and min(to_delivery) > 0
    assert 0 < len(to_pickup) < deliveries and min(to_pickup) > 0


def test_the_layout_is_the_trials_starting_resources(tmp_path):
    _, resources = run_trace(tmp_path, "CPFA_c", "clustered", 5)
    trial = forage.trace(forage.load_strategy("CPFA_c"), "clustered", seed=5, interval=600.0,
                         scenario=forage.Scenario(**SCENARIO))
    assert len(resources) == SCENARIO["resources"]
    assert resources == [tuple(float(f"{v:.9g}") for v in xy) for xy in trial["resources_start"]]


def test_a_traces_trip_counts_are_kept_beside_it_while_it_is_the_same_file(tmp_path):
    trace, _ = run_trace(tmp_path, "CPFA_u", "uniform", 3)
    counted = paired_layouts.trips(str(trace))
    kept = tmp_path / "trace.csv.trips.json"
    assert kept.exists() and counted[0] > 5
    # Same size and time stamp: the kept counts are read, not the trace (here cut to its header and padded with empty lines).
    stamp = trace.stat()
    data = trace.read_bytes()
    header = b"".join(data.splitlines(keepends=True)[:2])
    trace.write_bytes(header + b"\n" * (len(data) - len(header)))
    os.utime(trace, ns=(stamp.st_atime_ns, stamp.st_mtime_ns))
    assert paired_layouts.trips(str(trace)) == counted
    # Another time stamp: counted again, from what the file now holds.
    os.utime(trace, ns=(stamp.st_atime_ns, stamp.st_mtime_ns + 1_000_000_000))
    assert paired_layouts.trips(str(trace)) == (0, [], [])


def test_a_ddsa_trace_has_every_tick_of_ddsas_own_clock(tmp_path):
    trace, _ = run_trace(tmp_path, "ddsa", "uniform", 2)
    with open(trace) as handle:
        assert handle.readline() == "# ticks_per_second 32\n"
        ticks = sorted({int(row["tick"]) for row in csv.DictReader(handle)})
    assert ticks == list(range(SCENARIO["duration"] * 32 + 1))
    assert crowd_metrics.read_clock(trace, 16) == 32


def test_a_layout_written_by_one_trace_is_the_start_of_a_trace_given_it_as_resources_file(tmp_path):
    _, resources = run_trace(tmp_path, "CPFA_c", "clustered", 5)
    layout = tmp_path / "layout.csv"
    again = tmp_path / "again"
    again.mkdir()
    out = again / "trace.csv"
    subprocess.run([sys.executable, str(SCRIPT), "CPFA_c", "clustered", "9", str(out), "--seconds", "60",
                    "--resources-out", str(again / "layout.csv"), "--set", f"resources_file={layout}",
                    *[argument for key, value in SCENARIO.items() if key != "duration"
                      for argument in ("--set", f"{key}={value}")]],
                   check=True, capture_output=True, text=True)
    with open(again / "layout.csv") as handle:
        assert [(float(row["x"]), float(row["y"])) for row in csv.DictReader(handle)] == resources


FAKE_ARGOS = """#!/bin/sh
# A stand-in for argos3: it says it started, waits to be let go, prints a score.
echo $$ >> "{work}/started"
while [ ! -f "{work}/release" ]; do sleep 0.05; done
echo "1800.000000, 42.000000"
"""


def fake_work(tmp_path):
    work = tmp_path / "work"
    argos3 = work / "prefix" / "bin" / "argos3"
    argos3.parent.mkdir(parents=True)
    argos3.write_text(FAKE_ARGOS.format(work=work))
    argos3.chmod(0o755)
    return work


def start_sweep(work, out):
    return subprocess.Popen([sys.executable, str(SOURCE / "tools" / "argos" / "run_cells.py"), "--work", str(work),
                             "--forage", BINARY, "--out", str(out), "--cells", "CPFA_u/uniform", "--seeds", "1",
                             "--jobs", "1", "--nice", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_a_sweep_stopped_mid_run_never_gets_a_second_run_in_its_directory(tmp_path):
    work, out = fake_work(tmp_path), tmp_path / "argos.csv"
    try:
        first = start_sweep(work, out)
        deadline = time.time() + 60
        while not (work / "started").exists() and time.time() < deadline:
            time.sleep(0.05)
        assert (work / "started").exists(), "the first sweep never started its run"
        first.terminate()  # the sweep stops; its argos3 goes on, as a real one would
        first.wait()
        second = start_sweep(work, out)
        _, errors = second.communicate(timeout=60)
        assert second.returncode == 1
        assert "still holds it" in errors
        assert len((work / "started").read_text().split()) == 1, "a second argos3 ran in the same directory"
    finally:
        (work / "release").touch()  # the first run ends (and no stand-in outlives the test)
    deadline = time.time() + 60
    while True:
        third = start_sweep(work, out)
        _, errors = third.communicate(timeout=60)
        if third.returncode == 0 or time.time() > deadline:
            break
        time.sleep(0.2)
    assert third.returncode == 0, errors
    assert out.read_text().splitlines()[-1].startswith("CPFA_u/uniform,CPFA_u,uniform,default,own,1,42,")


# A stand-in for argos3 under tools/argos/trace.sh: it lays a small layout of
# its own (its place set by the experiment's seed), writes it where
# --layout-out asked, and traces SEED + 2 deliveries by robot 0.
FAKE_TRACED_ARGOS = r"""#!/bin/sh
echo $$ >> "{work}/started"
seed=$(sed -n 's/.*random_seed="\([0-9]*\)".*/\1/p' experiment.argos)
{{
  echo "x,y"
  for i in 0 1 2 3 4 5 6 7; do for j in 0 1 2 3; do echo "$seed.$i,-2.$j"; done; done
}} > "$FORAGE_TRACE_LAYOUT_OUT"
{{
  echo "tick,robot,x,y,heading,carrying,move,proximity_x,proximity_y,sensors_hit"
  tick=0
  for delivery in $(seq $((seed + 2))); do
    echo "$((tick + 1)),0,0,0,0,0,0,0,0,0"
    echo "$((tick + 2)),0,0,0,0,1,0,0,0,0"
    echo "$((tick + 3)),0,0,0,0,0,0,0,0,0"
    tick=$((tick + 3))
  done
}} > "$FORAGE_TRACE_FILE"
"""


def fake_traced_work(tmp_path):
    work = tmp_path / "work"
    (work / "bin").mkdir(parents=True)
    (work / "trace").mkdir()
    (work / "trace" / "libforage_crowd_trace.so").touch()
    argos3 = work / "bin" / "argos3"
    argos3.write_text(FAKE_TRACED_ARGOS.format(work=work))
    argos3.chmod(0o755)
    (work / "env.sh").write_text(f'export PATH="{work}/bin:$PATH"\nexport FORAGE_ARGOS_TRACE_LIB="{work}/trace"\n'
                                 f'export FORAGE_ARGOS_CPFA_LIB="{work}/cpfa"\n')
    return work


def test_forage_on_argos_layouts_runs_forage_on_each_argos_runs_own_layout_and_resumes(tmp_path):
    work, out = fake_traced_work(tmp_path), tmp_path / "on-argos"
    command = [sys.executable, str(SOURCE / "tools" / "argos" / "paired_layouts.py"), "--forage", BINARY,
               "--work", str(work), "--out", str(out), "--on-argos-layouts", "--seeds", "1-2", "--seconds", "120",
               "--forage-trials", "3", "--set", "robots=6", "--set", "arena_size=10"]
    first = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    for seed in (1, 2):
        layout = out / f"seed-{seed}-argos-layout.csv"
        assert layout.read_text().splitlines()[1] == f"{seed}.0,-2.0"  # the layout the ARGoS run wrote
        assert (out / f"seed-{seed}-argos.txt").read_text() == f"{seed + 2}\n"  # its deliveries, from its trace
        report = json.loads((out / f"seed-{seed}-forage.json").read_text())
        runs = report["evaluations"][0]["runs"]
        assert len(runs) == 3 and all(run["initial_resources"] == 32 for run in runs)
        assert report["provenance"]["scenario"]["resources_file"] == str(layout)
        assert report["provenance"]["scenario"]["duration"] == 120
        mean = sum(run["delivered"] for run in runs) / 3
        assert f"layout    {seed}: ARGoS {seed + 2:5d}  forage {mean:7.1f}" in first
    assert "2 of ARGoS's layouts, forage 3 trials each: ARGoS mean 3.5," in first
    assert not list(out.glob("*.tmp")), "a finished layout left a temporary file"
    # Run again: nothing is run (argos3 started once a seed), the same summary.
    again = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    assert again == first
    assert len((work / "started").read_text().split()) == 2


def test_forage_on_argos_layouts_can_take_argos_deliveries_from_the_reference_runs(tmp_path):
    """--argos-reference: each seed's deliveries are its reference row (this cell and scenario only), its
    layout a one-second run's; a seed the reference lacks is named, and nothing runs."""
    work, out = fake_traced_work(tmp_path), tmp_path / "on-reference"
    reference = tmp_path / "reference.csv"
    reference.write_text("# a comment line\n"
                         "cell,algorithm,distribution,scenario,layout,seed,resources_delivered,argos_seconds\n"
                         "CPFA_c/clustered,CPFA_c,clustered,robots=6 arena_size=10 duration=120,own,1,40,3.0\n"
                         "CPFA_c/clustered,CPFA_c,clustered,robots=6 arena_size=10 duration=120,own,2,50,3.0\n"
                         "CPFA_c/clustered,CPFA_c,clustered,robots=6 arena_size=10 duration=120,forage,1,7,3.0\n"
                         "CPFA_c/clustered,CPFA_c,clustered,default,own,3,60,3.0\n")
    command = [sys.executable, str(SOURCE / "tools" / "argos" / "paired_layouts.py"), "--forage", BINARY,
               "--work", str(work), "--out", str(out), "--on-argos-layouts", "--argos-reference", str(reference),
               "--seconds", "120", "--forage-trials", "2", "--set", "robots=6", "--set", "arena_size=10"]
    missing = subprocess.run(command + ["--seeds", "1-3"], capture_output=True, text=True)
    assert missing.returncode != 0 and "reference.csv" in missing.stderr and "seed(s) 3" in missing.stderr
    assert not (work / "started").exists(), "a refused comparison ran ARGoS"
    first = subprocess.run(command + ["--seeds", "1-2"], check=True, capture_output=True, text=True).stdout
    for seed, delivered in ((1, 40), (2, 50)):
        assert (out / f"seed-{seed}-argos-layout.csv").read_text().splitlines()[1] == f"{seed}.0,-2.0"
        assert f"layout    {seed}: ARGoS {delivered:5d}" in first
    assert "ARGoS mean 45.0," in first
    assert len((work / "started").read_text().split()) == 2, "one short ARGoS run a layout"
    again = subprocess.run(command + ["--seeds", "1-2"], check=True, capture_output=True, text=True).stdout
    assert again == first and len((work / "started").read_text().split()) == 2, "a kept layout was run again"


def test_paired_layouts_takes_the_runs_length_from_seconds_not_a_duration_setting(tmp_path):
    """--set duration= clashed with the one-second placement runs deep inside trace.sh; it is refused up front."""
    command = [sys.executable, str(SOURCE / "tools" / "argos" / "paired_layouts.py"), "--forage", BINARY,
               "--work", str(tmp_path), "--out", str(tmp_path / "out"), "--placements", "--set", "robots=96",
               "--set", "duration=1800"]
    run = subprocess.run(command, capture_output=True, text=True)
    assert run.returncode == 2
    assert "--seconds" in run.stderr and "duration=" in run.stderr
    assert not (tmp_path / "out").exists(), "a refused command made its output directory"


def test_pressed_bodies_touch_in_both_simulators_whether_or_not_they_overlap():
    """forage's solver leaves pressed bodies exactly touching, chipmunk's a little inside each other:
    both are a touching pair, two bodies 1 cm apart are not."""
    touching = 2 * crowd_metrics.ROBOT_RADIUS
    ticks = {1: {0: (0.0, 0.0, 0, -1), 1: (touching, 0.0, 0, -1), 2: (5.0, 0.0, 0, -1),
                 3: (5.0 + touching - 0.00015, 0.0, 0, -1), 4: (-touching - 0.01, 0.0, 0, -1)},
             0: {0: (0.0, 0.0, 0, -1), 1: (touching, 0.0, 0, -1)}}
    [window] = crowd_metrics.metrics(ticks, 16, 60)
    assert window["contacts"] == (2 + 1) / 2, "two touching pairs at tick 1, one at tick 0 (in the first window)"
    assert abs(window["max_overlap_mm"] - 0.15) < 1e-6
    assert abs(window["mean_overlap_mm"] - 0.15) < 1e-6, "the mean overlap is over the pairs that overlap"
