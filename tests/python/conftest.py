"""Shared fixtures of the Python tests: the built program, to compare the module with it."""
import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("CAPSULE_SOURCE_DIR", Path(__file__).resolve().parents[2]))


def capsule_exe():
    exe = os.environ.get("CAPSULE_EXE")
    if not exe:
        pytest.fail("CAPSULE_EXE is not set: run the Python tests through ctest (it names the built program)")
    return exe


def run_cli(*args, cwd=None):
    """Runs the built `capsule` with args and returns its JSON (stdout) as Python values."""
    p = subprocess.run([capsule_exe(), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=600)
    if p.returncode != 0:
        raise AssertionError(f"capsule {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return json.loads(p.stdout)


@pytest.fixture
def cli():
    return run_cli
