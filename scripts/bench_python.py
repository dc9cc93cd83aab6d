#!/usr/bin/python3
"""Speed of the conisim Python module (docs/python.md, "Speed"), as JSON lines:

  {"benchmark": "python_run", ...}         sim.run() of the default trial against `conisim run`'s
                                           own wall time, interleaved, medians of --repeats runs
  {"benchmark": "python_planner", ...}     the Python planner's per-call overhead: a callable that
                                           returns the task's arrays (no work of its own), median
                                           planner time per call against planner.type none
  {"benchmark": "vector_env", ...}         VectorAvoidanceEnv steps per second at K = 1, 2, 4

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py [--repeats 5] [--conisim build/conisim]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import conisim
from conisim.env import VectorAvoidanceEnv

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--conisim", default=os.path.join(HERE, "..", "build", "conisim"))
    ap.add_argument("--steps", type=int, default=100, help="vector-environment steps per measurement")
    a = ap.parse_args()

    cli, py = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.repeats):
            out = subprocess.run([a.conisim, "run", "--out", os.path.join(tmp, "x.h5"), "--json"], check=True,
                                 capture_output=True, text=True).stdout
            cli.append(json.loads(out)["wall_time_s"])
            sim = conisim.Simulation(conisim.load_scenario(""))
            sim.run()
            py.append(sim.summary["wall_time_s"])
    print(json.dumps({"benchmark": "python_run", "scenario": "default", "repeats": a.repeats,
                      "cli_median_wall_s": statistics.median(cli), "python_median_wall_s": statistics.median(py),
                      "ratio": statistics.median(py) / statistics.median(cli), "cli_wall_s": cli, "python_wall_s": py}))

    # The planner slot's cost: the same trial with a Python callable that does nothing but hand the
    # task's arrays back, against planner.type none (the task itself, in C++).
    sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))
    short = {"sim.duration_s": 10.0}
    per_call = {}
    for name, extra in (("none", {"planner.type": "none"}),
                        ("python", {"planner.type": "python", "planner.python.module": "planners_for_tests",
                                    "planner.python.callable": "hold_task",
                                    "planner.python.path": os.path.join(HERE, "..", "tests", "python")})):
        medians = []
        for _ in range(a.repeats):
            sim = conisim.Simulation(conisim.load_scenario("", dict(short, **extra)))
            sim.run()
            medians.append(sim.metrics["planner_median_ms"])
        per_call[name] = statistics.median(medians)
    print(json.dumps({"benchmark": "python_planner", "planner_median_ms_none": per_call["none"],
                      "planner_median_ms_python": per_call["python"],
                      "overhead_us": 1e3 * (per_call["python"] - per_call["none"])}))

    for mode in ("threads", "processes"):
        for k in (1, 2, 4):
            vec = VectorAvoidanceEnv(k, mode=mode, max_points=512)
            obs, _ = vec.reset(seed=1)
            actions = np.zeros((k, 3))
            t0 = time.perf_counter()
            done = 0
            for _ in range(a.steps):
                obs, r, term, trunc, info = vec.step(actions)
                done += k
                if np.any(term | trunc):
                    obs, _ = vec.reset(seed=int(time.time()))
            wall = time.perf_counter() - t0
            vec.close()
            print(json.dumps({"benchmark": "vector_env", "mode": mode, "num_envs": k, "env_steps": done,
                              "env_steps_per_s": done / wall, "sim_s_per_env_step": 0.1}))


if __name__ == "__main__":
    main()
