"""Every example in examples/ runs (small settings) and leaves what it promises."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import forage
from conftest import BINARY, SMALL, SOURCE

EXAMPLES = SOURCE / "examples"


def run(command, **environment):
    result = subprocess.run(command, capture_output=True, text=True, cwd=SOURCE,
                            env={**os.environ, **environment})
    assert result.returncode == 0, f"{command} exited {result.returncode}:\n{result.stdout}{result.stderr}"
    return result.stdout


def test_deap_evolution(tmp_path):
    output = run([sys.executable, EXAMPLES / "deap_evolution.py", "--quick", "--out", tmp_path])
    assert "generation 2: best" in output
    strategy = forage.load_strategy(str(tmp_path / "best.yaml"))
    assert strategy.name == "CPFA_deap" and strategy.evolved_for == "clustered"


def test_trajectory_plot(tmp_path):
    out = tmp_path / "trajectories.png"
    run([sys.executable, EXAMPLES / "trajectory_plot.py", "CPFA_c", "--quick", "--out", out])
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10000


def test_pagmo_cmaes_from_the_command_line(tmp_path):
    out = tmp_path / "run"
    output = run(["bash", EXAMPLES / "pagmo_cmaes.sh", out, "--quick"], FORAGE=BINARY)
    assert "Stopped after" in output and "resources delivered: mean" in output
    assert (out / "checkpoint.bin").exists() and (out / "history.csv").exists()
    assert "optimizer pagmo:cmaes" in (out / "best.yaml").read_text()


def test_call_overhead_benchmark():
    output = run([sys.executable, SOURCE / "python" / "benchmarks" / "call_overhead.py", "--quick"], FORAGE=BINARY)
    assert "per-call overhead" in output


def test_adma_first_minutes(tmp_path):
    out = tmp_path / "first"
    output = run([sys.executable, EXAMPLES / "adma_first_minutes.py", "--quick", "--out", out], FORAGE=BINARY)
    assert "| robots that have made a pickup, minute 5 |" in output and "commit" in output
    result = json.loads((out / "first_minutes.json").read_text())
    adma, clustered, variant, both = result["strategies"]
    assert (adma, clustered, variant, both) == ("ADMA_first_pickup", "CPFA_c", "CPFA_c_uniform_search",
                                                "ADMA_first_pickup_on_CPFA_c_uniform_search")
    # The replays are read right: each trial's deliveries are forage evaluate's on the same trials.
    scenario = forage.Scenario(**{**SMALL, "duration": 300})
    for name, path in ((adma, EXAMPLES / "adma_first_pickup.yaml"), (clustered, "CPFA_c"),
                       (variant, out / "CPFA_c_uniform_search.yaml"), (both, out / f"{both}.yaml")):
        delivered = forage.evaluate(forage.load_strategy(str(path)), "clustered", trials=2, seed=1,
                                    scenario=scenario)["delivered"][0]
        assert result["strategies"][name]["delivered_per_trial"] == delivered.tolist(), name
    figures = result["strategies"]
    assert sum(figures[adma]["delivered_per_trial"]) > 0
    # The variant is CPFA_c with CPFA_u's uninformed search turn, nothing else.
    parameters = forage.load_strategy(str(EXAMPLES / "adma_first_pickup.yaml")).parameters
    genome = parameters["clustered_strategy"].copy()
    omega = forage.genome_spec()["names"].index("omega")
    genome[omega] = parameters["uniform_strategy"][omega]
    assert np.array_equal(forage.load_strategy(str(out / "CPFA_c_uniform_search.yaml")).genome, genome)
    # The fourth is the ADMA with the variant as its CPFA_c, its thresholds kept.
    on_variant = forage.load_strategy(str(out / f"{both}.yaml")).parameters
    assert np.array_equal(on_variant["clustered_strategy"], genome)
    assert np.array_equal(on_variant["uniform_strategy"], parameters["uniform_strategy"])
    assert (on_variant["pickup_threshold"], on_variant["nest_threshold"]) == (0, 0)
    # Only the ADMA's robots take CPFA_c, and pickups only accumulate.
    last = str(result["marks"][-1])
    assert figures[adma]["by_mark"][last]["on_cpfa_c"] > 0
    assert figures[both]["by_mark"][last]["on_cpfa_c"] > 0
    for name in (clustered, variant):
        assert all(mark["on_cpfa_c"] == 0 for mark in figures[name]["by_mark"].values())
    for name in figures:
        picked = figures[name]["mean_with_a_pickup_by_minute"]
        assert all(a <= b for a, b in zip(picked, picked[1:])) and picked[-1] <= SMALL["robots"]
    # CPFA_c's wide turn (omega 0.24 rad, above the 0.1 rad heading tolerance) makes it turn on the spot.
    assert figures[clustered]["turning_share"] > 3 * figures[variant]["turning_share"]
    # Until its first pickup an ADMA robot runs CPFA_u: the same run as the variant's (both sets have p_s = 1, p_r = 0).
    assert result["trial_0_same_run_until"] >= result["trial_0_first_pickup"] > 0
    pair = result["paired_differences"][f"{adma} - {clustered}"]
    expected = np.mean(np.subtract(figures[adma]["delivered_per_trial"], figures[clustered]["delivered_per_trial"]))
    assert pair["mean"] == pytest.approx(expected)
    for picture in ["first_minutes.png"] + [f"arena_{name}.png" for name in figures]:
        assert (out / picture).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", picture


def test_adma_first_pickup_files_have_zero_thresholds_over_their_library():
    for file, library in (("adma_first_pickup.yaml", SOURCE / "params"),
                          ("adma_first_pickup_evolved.yaml", SOURCE / "params" / "evolved")):
        parameters = forage.load_strategy(str(EXAMPLES / file)).parameters
        assert parameters["pickup_threshold"] == 0 and parameters["nest_threshold"] == 0, file
        for role, name in (("uniform", "CPFA_u"), ("clustered", "CPFA_c")):
            assert Path(parameters[f"{role}_strategy_file"]).resolve() == (library / f"{name}.yaml").resolve(), file
            assert np.array_equal(parameters[f"{role}_strategy"],
                                  forage.load_strategy(str(library / f"{name}.yaml")).genome), file


def test_adma_first_minutes_refuses_what_is_not_an_adma_file(tmp_path):
    for strategy, message in ((SOURCE / "params" / "CPFA_c.yaml", "not an ADMA file (algorithm cpfa)"),
                              (tmp_path / "missing.yaml", "missing.yaml")):
        result = subprocess.run([sys.executable, EXAMPLES / "adma_first_minutes.py", strategy, "--quick",
                                 "--out", tmp_path / "out"], capture_output=True, text=True,
                                env={**os.environ, "FORAGE": BINARY})
        assert result.returncode == 2 and message in result.stderr, result.stderr
        assert not (tmp_path / "out").exists()
