"""Shared helpers for the forage module's tests: the forage binary (to compare
against), a small scenario (a trial takes milliseconds) and scratch space."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]
BINARY = os.environ.get("FORAGE_BINARY", str(SOURCE / "build" / "tools" / "forage"))
SMALL = {"duration": 120, "robots": 6, "resources": 200, "arena_size": 10}


def small_settings_arguments():
    """SMALL as the command line's --set arguments."""
    arguments = []
    for key, value in SMALL.items():
        arguments += ["--set", f"{key}={value}"]
    return arguments


def run_forage(*arguments, check=True):
    """Runs the forage binary; returns the completed process (text output)."""
    result = subprocess.run([BINARY, *map(str, arguments)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"forage {' '.join(map(str, arguments))} exited {result.returncode}:\n"
                             f"{result.stdout}{result.stderr}")
    return result


@pytest.fixture
def small():
    import forage
    return forage.Scenario(**SMALL)


def python_with_module():
    """The interpreter running the tests, with the module on its path (for subprocesses)."""
    return sys.executable
