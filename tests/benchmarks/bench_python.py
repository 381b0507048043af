"""Benchmark, not a test (docs/benchmarks.md, "Python module"):
1. simulate() from Python against `cotransport run --no-video` of the same
   scenario: the written trajectories' bytes, and the in-process simulate
   against the CLI's own simulate (the "N s wall" it prints);
2. a Python law's per-update overhead over the built-in pd against calling
   the same compute() from a plain Python loop with a prepared Sensing.

PYTHONPATH=build/python python3 tests/benchmarks/bench_python.py build/cotransport SCENARIO [ROUNDS]
"""

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cotransport as ct


class FeedForward:
    def __init__(self, params):
        self.kp, self.kd = params["kp"], params["kd"]

    def compute(self, s):
        f = -self.kd * (s.velocity - s.target_velocity) - self.kp * (s.position - s.target_position)
        return f, (0.0, 0.0, 0.0)


def timed(f, *args, **kwargs):
    start = time.perf_counter()
    result = f(*args, **kwargs)
    return time.perf_counter() - start, result


def main():
    binary, scenario_file = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 7
    scenario = ct.load_scenario(scenario_file)
    out = Path(tempfile.mkdtemp(prefix="bench-python-"))
    cli_simulate, cli_process, py_simulate, py_write, pd_runs, law_runs = [], [], [], [], [], []
    for k in range(rounds):
        seconds, done = timed(subprocess.run, [binary, "run", scenario_file, "--no-video", "--out", out / f"cli{k}"],
                              capture_output=True, text=True, check=True)
        cli_process.append(seconds)
        cli_simulate.append(float(re.search(r"steps, ([0-9.]+) s wall", done.stdout).group(1)))
        seconds, run = timed(ct.simulate, scenario)
        py_simulate.append(seconds)
        pd_runs.append(seconds)
        seconds, file = timed(run.write, out / f"py{k}")
        py_write.append(seconds)
        cli_file = out / f"cli{k}" / file.name
        assert cli_file.read_bytes() == file.read_bytes(), "the trajectories differ"
        seconds, _ = timed(ct.simulate, scenario, controller=FeedForward)
        law_runs.append(seconds)

    calls = []

    class Counting(FeedForward):
        def compute(self, s):
            calls.append(s)
            return super().compute(s)

    ct.simulate(scenario, controller=Counting)
    updates = len(calls)
    sensing = calls[len(calls) // 2]
    law = FeedForward(scenario.to_dict()["controller"])
    del calls[:]
    loop = []
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(updates):
            law.compute(sensing)
        loop.append((time.perf_counter() - start) / updates)

    m = statistics.median
    print(f"scenario {scenario_file}: {updates} control updates; rounds {rounds}; load average {os.getloadavg()}")
    print("trajectory bytes: equal in every round")
    print(f"CLI simulate (its 'wall'):   median {m(cli_simulate) * 1e3:.1f} ms, min {min(cli_simulate) * 1e3:.1f}")
    print(f"CLI whole run --no-video:    median {m(cli_process) * 1e3:.1f} ms, min {min(cli_process) * 1e3:.1f}")
    print(f"Python simulate():           median {m(py_simulate) * 1e3:.1f} ms, min {min(py_simulate) * 1e3:.1f}")
    print(f"Python run.write():          median {m(py_write) * 1e3:.1f} ms")
    print(f"ratio Python simulate / CLI simulate: median {m(py_simulate) / m(cli_simulate):.3f}, "
          f"min/min {min(py_simulate) / min(cli_simulate):.3f}")
    overhead = (m(law_runs) - m(pd_runs)) / updates
    print(f"Python law run: median {m(law_runs) * 1e3:.1f} ms; pd {m(pd_runs) * 1e3:.1f} ms")
    print(f"per update: overhead over pd {overhead * 1e6:.2f} us; plain loop compute {m(loop) * 1e6:.2f} us; "
          f"ratio {overhead / m(loop):.2f}")


if __name__ == "__main__":
    main()
