"""The long calls release the GIL: another Python thread runs while they work.

Deterministic, not timed: with the switch interval set to 100 s, a thread that holds the GIL keeps
it for the whole of a call unless the call releases it. The worker signals that it has started,
then makes the call; the main thread can take the GIL before the call returns only if the call
released it, and it records whether the call was still running when it got in.
"""
import sys
import threading

import numpy as np
import pytest

import capsule
from conftest import SOURCE_DIR

MESH = capsule.shape("gemini", segments=96)
SOLVER = capsule.Solver(MESH)

CALLS = {
    "Solver()": lambda: capsule.Solver(MESH),
    "Solver.coefficients": lambda: SOLVER.coefficients(np.arange(-180.0, 180.5, 0.5), case="gemini"),
    "Solver.trim": lambda: SOLVER.trim(case="gemini"),
    "Mesh.check": lambda: MESH.check(),
    "flight.entry": lambda: capsule.flight.entry("point-mass", atmosphere="us76"),
    "flight.pitch": lambda: capsule.flight.pitch("linear"),
    "stability.SplitBody.derivatives": lambda: capsule.stability.SplitBody(MESH).derivatives(
        10.0, afterbody="reattachment", case="gemini"),
    "studies.run_whatif": lambda: capsule.studies.run_whatif(SOURCE_DIR / "examples" / "gemini_whatif_cg.toml"),
}


@pytest.mark.parametrize("name", list(CALLS))
def test_the_call_lets_other_threads_run(name):
    call = CALLS[name]
    started, finished = threading.Event(), threading.Event()
    state = {"returned": False, "main_ran_during_call": None}

    def worker():
        started.set()
        call()
        state["returned"] = True
        finished.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        t = threading.Thread(target=worker)
        t.start()
        started.wait()  # the main thread gets here only when the worker lets go of the GIL
        state["main_ran_during_call"] = not state["returned"]
        finished.wait()
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert state["main_ran_during_call"], f"{name} held the GIL for the whole call"
