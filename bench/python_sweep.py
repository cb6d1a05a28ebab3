#!/usr/bin/python3
"""The Python module's speed against the C++ benchmark on the same work (issue 17).

    /usr/bin/python3 bench/python_sweep.py BUILD_DIR [--rounds N] [--repeat N] [--max-ratio R]

Problem: the Gemini preset at ~200k triangles (azimuthal segments round(sqrt(200000 / 1.367)),
as bench_file_path.cpp makes it), the alpha sweep 0..180 deg step 1 (181 attitudes, beta 0) at
the Gemini case, on the machine's threads (TBB, 2 here). Timed in rounds that alternate Python
and C++ (--rounds, default 3; --repeat timings each, default 3), each figure the best of all:

- file path:  capsule.load_mesh(STL) + capsule.Solver(mesh) + solver.coefficients(alpha) in
  Python, against BM_FilePath/gemini_stl/200k_triangles/alpha_0..180_step_1/threads:2 (read,
  build, sweep and evaluate in C++);
- in memory:  capsule.Solver(mesh) + coefficients, against BM_InMemoryPath/.../threads:2;
- sweep only: solver.coefficients(alpha) on a built solver, per attitude, against the C++
  benchmark's sweep_s counter (its sweep phase alone).

Prints each pair and the ratio Python / C++; with --max-ratio, exits 1 if a ratio exceeds it.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def best(n, f):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def cpp_times(build, repeat):
    exe = Path(build) / "bench" / "bench_aero"
    tail = "gemini{}/200k_triangles/alpha_0..180_step_1/threads:2/real_time$"
    pattern = f"^(BM_FilePath/{tail.format('_stl')}|BM_InMemoryPath/{tail.format('')})"
    out = subprocess.run([str(exe), f"--benchmark_filter={pattern}", "--benchmark_format=json",
                          f"--benchmark_repetitions={repeat}", "--benchmark_min_time=0.5"],
                         capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    result = {}
    for kind in ("BM_FilePath", "BM_InMemoryPath"):
        mine = [b for b in runs if b["name"].startswith(kind)]
        result[kind] = (min(b["real_time"] for b in mine) / 1e3, min(b["sweep_s"] for b in mine))
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build", help="the build folder (its python/ and bench/bench_aero)")
    ap.add_argument("--repeat", type=int, default=3, help="timings per figure and round")
    ap.add_argument("--rounds", type=int, default=3, help="rounds, alternating Python and C++")
    ap.add_argument("--max-ratio", type=float)
    a = ap.parse_args()
    sys.path.insert(0, str(Path(a.build) / "python"))
    import numpy as np
    import capsule

    segments = round(math.sqrt(200_000 / 1.367))
    alpha = np.arange(0.0, 181.0, 1.0)
    with tempfile.TemporaryDirectory() as tmp:
        stl = os.path.join(tmp, "gemini_200k.stl")
        mesh = capsule.shape("gemini", segments=segments)
        mesh.write(stl)
        solver = capsule.Solver(mesh)
        # Rounds alternate Python and C++ so that a shared host's drift falls on both; each figure is
        # the best over all rounds.
        file_s = memory_s = sweep_s = math.inf
        cpp = {"BM_FilePath": (math.inf, math.inf), "BM_InMemoryPath": (math.inf, math.inf)}
        for _ in range(a.rounds):
            file_s = min(file_s, best(a.repeat, lambda: capsule.Solver(capsule.load_mesh(stl)).coefficients(
                alpha, case="gemini")))
            memory_s = min(memory_s, best(a.repeat, lambda: capsule.Solver(mesh).coefficients(alpha, case="gemini")))
            sweep_s = min(sweep_s, best(a.repeat, lambda: solver.coefficients(alpha, case="gemini")))
            for kind, (total, sweep) in cpp_times(a.build, a.repeat).items():
                cpp[kind] = (min(cpp[kind][0], total), min(cpp[kind][1], sweep))
    rows = [("file path (read + build + 181-attitude sweep)", file_s, cpp["BM_FilePath"][0]),
            ("in memory (build + sweep)", memory_s, cpp["BM_InMemoryPath"][0]),
            ("sweep only, per attitude", sweep_s / alpha.size, cpp["BM_InMemoryPath"][1] / alpha.size)]
    print(f"Gemini, {mesh.num_triangles} triangles (segments {segments}), alpha 0..180 step 1, "
          f"best of {a.rounds} rounds x {a.repeat}")
    print(f"{'':48s} {'Python':>12s} {'C++':>12s} {'ratio':>7s}")
    worst = 0.0
    for name, py_s, cpp_s in rows:
        ratio = py_s / cpp_s
        worst = max(worst, ratio)
        print(f"{name:48s} {py_s * 1e3:10.3f} ms {cpp_s * 1e3:10.3f} ms {ratio:7.3f}")
    if a.max_ratio is not None and worst > a.max_ratio:
        print(f"python_sweep: a ratio {worst:.3f} exceeds {a.max_ratio}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
