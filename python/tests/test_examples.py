"""Every example in examples/ runs (small settings) and leaves what it promises."""
import os
import subprocess
import sys

import forage
from conftest import BINARY, SOURCE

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
