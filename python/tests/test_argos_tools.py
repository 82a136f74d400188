"""The ARGoS harness's forage side (tools/argos/forage_trace.py, and the trips
paired_layouts.py reads from a trace): a trace must say what forage's robots
did, or every comparison against ARGoS's trace is wrong where it looks right."""
import csv
import subprocess
import sys

import forage

from conftest import SOURCE

sys.path.insert(0, str(SOURCE / "tools" / "argos"))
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
