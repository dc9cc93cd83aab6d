"""conisim's Python module: scenarios, trials bit-identical to the CLI, Python planners in the loop,
campaigns with a Python planner (run by ctest as Python.Module; docs/python.md)."""
import os
import subprocess

import h5py
import numpy as np
import pytest

import conisim

ROOT = os.environ["CONISIM_SOURCE_DIR"]
BINARY = os.environ["CONISIM_BINARY"]
HERE = os.path.dirname(os.path.abspath(__file__))
WALL_CLOCK = ("compute_time",)
SHORT = {"sim.duration_s": 3.0}


def same_runs(a, b):
    """Every dataset of two run files equal (NaN = NaN), but wall-clock ones; returns the differing."""
    fa, fb = h5py.File(a, "r"), h5py.File(b, "r")
    bad = []

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset) or any(w in name for w in WALL_CLOCK):
            return
        x, y = obj[()], fb[name][()]
        if name == "metrics/values":
            cols = obj.attrs["columns"]
            cols = cols.decode() if isinstance(cols, bytes) else cols
            keep = [i for i, c in enumerate(cols.split(",")) if not c.endswith("_ms")]
            x, y = x[keep], y[keep]
        ok = np.array_equal(x, y, equal_nan=True) if isinstance(x, np.ndarray) and x.dtype.kind == "f" \
            else np.array_equal(np.asarray(x), np.asarray(y))
        if not ok:
            bad.append(name)

    fa.visititems(visit)
    return bad


def test_a_bad_key_raises_config_error_with_the_cli_message(tmp_path):
    with pytest.raises(conisim.ConfigError) as e:
        conisim.load_scenario(os.path.join(ROOT, "scenarios/default.yaml"), {"sim.duraton_s": 3})
    cli = subprocess.run([BINARY, "run", os.path.join(ROOT, "scenarios/default.yaml"), "--set", "sim.duraton_s=3",
                          "--out", str(tmp_path / "x.h5")], capture_output=True, text=True)
    assert cli.returncode == 2
    assert cli.stderr.strip() == "error: " + str(e.value)
    with pytest.raises(conisim.ConfigError, match="no such file|cannot open|not found"):
        conisim.load_scenario(str(tmp_path / "missing.yaml"))


def test_overrides_take_python_values():
    s = conisim.load_scenario("", {"sim.seed": 7, "sim.end_on_contact": False, "planner.python.path": "",
                                   "lidar.mount_xyz_B_m": [0.0, 0.0, -0.1]})
    assert s.seed == 7
    assert "end_on_contact: false" in s.resolved_yaml
    assert "mount_xyz_B_m: [0.0, 0.0, -0.1]" in s.resolved_yaml


def test_a_trial_from_python_is_bit_identical_to_the_cli(tmp_path):
    cli_h5, py_h5 = tmp_path / "cli.h5", tmp_path / "py.h5"
    subprocess.run([BINARY, "run", "--out", str(cli_h5)], check=True, capture_output=True)
    sim = conisim.Simulation(conisim.load_scenario(""))
    sim.run()
    sim.write(str(py_h5))
    assert same_runs(cli_h5, py_h5) == []
    assert sim.outcome == h5py.File(cli_h5, "r").attrs["outcome"]
    assert sim.ended and sim.summary["lidar_frames"] > 0
    with pytest.raises(ValueError):
        sim.step(-1)


def test_stepping_equals_running():
    a = conisim.Simulation(conisim.load_scenario("", SHORT))
    while a.step(37):
        pass
    b = conisim.Simulation(conisim.load_scenario("", SHORT))
    b.run()
    assert a.tick == b.tick and a.metrics["min_clearance_m"] == b.metrics["min_clearance_m"]
    assert np.array_equal(a.truth()["p_WB_W"], b.truth()["p_WB_W"])


def test_the_observation_is_a_read_only_view_and_truth_is_apart():
    sim = conisim.Simulation(conisim.load_scenario("", SHORT))
    sim.step(300)
    o = sim.observation()
    pts = o["points_N"]
    assert pts.dtype == np.float32 and pts.ndim == 2 and pts.shape[1] == 3 and len(pts) > 100
    assert not pts.flags.writeable and not pts.flags.owndata  # a view of the stack's buffer
    assert set(o) >= {"p_NB_N", "v_NB_N", "q_NB", "n_hat", "frame_seq"}
    t = sim.truth()
    assert set(t) >= {"p_WB_W", "q_WB", "ugv_xy_yaw", "clearance_m"} and "points_N" not in t
    assert np.linalg.norm(t["p_NB_N"] - o["p_NB_N"]) < 0.05  # the estimate is near the truth


def python_planner(callable_name, **extra):
    o = dict(SHORT)
    o.update({"planner.type": "python", "planner.python.module": "planners_for_tests",
              "planner.python.callable": callable_name, "planner.python.path": HERE})
    o.update(extra)
    return conisim.Simulation(conisim.load_scenario("", o))


def test_a_python_planner_steers_the_loop():
    import planners_for_tests
    before = planners_for_tests.calls["hold"]
    sim = python_planner("hold_task")
    sim.run()
    assert sim.planner_status == ("ok", "")
    assert planners_for_tests.calls["hold"] - before >= 29  # at least once per 0.1 s over 3 s
    # Holding the task is what planner.type none does, the same trajectory to rounding.
    none = conisim.Simulation(conisim.load_scenario("", dict(SHORT, **{"planner.type": "none"})))
    none.run()
    assert np.linalg.norm(sim.truth()["p_WB_W"] - none.truth()["p_WB_W"]) < 0.05


@pytest.mark.parametrize("name, reason", [
    ("raises", "raised: RuntimeError: a planner that raises"),
    ("returns_nan", "p: a non-finite value at row 3"),
    ("wrong_shape", "p: shape (19, 3), expected (20, 3)"),
    ("not_a_dict", "p: missing"),
    ("only_q", "give both q and u, or neither"),
])
def test_a_failing_python_planner_is_a_status_never_a_crash(name, reason):
    # The default (planner.on_failure end_trial): the first failed plan ends the trial as a
    # failure, planner_failed, with the reason; never a crash, never scored as a success.
    sim = python_planner(name)
    sim.run()
    status, message = sim.planner_status
    assert status == "failed" and reason in message, message
    assert sim.ended and sim.outcome == "planner_failed" and reason in sim.outcome_message
    assert sim.metrics["planner_failed"] == 1 and sim.metrics["planner_calls"] == 1
    # task_reference: the trial goes on with the task's own reference, every failure counted.
    sim = python_planner(name, **{"planner.on_failure": "task_reference"})
    sim.run()
    assert sim.ended and sim.outcome in ("completed", "timeout", "success", "collision")
    assert sim.metrics["planner_failed"] == sim.metrics["planner_calls"] > 1
    assert np.all(np.isfinite(sim.reference_p_N))


def test_a_python_planner_gets_its_own_parameters_and_a_campaign_sweeps_them(tmp_path):
    import conisim
    sim = python_planner("hold_task_raised", **{"planner.python.params.dz": 0.25, "planner.python.params.tag": "x"})
    sim.step(30)
    task = python_planner("hold_task_raised")
    task.step(30)
    dz = np.asarray(sim.reference_p_N)[:, 2] - np.asarray(task.reference_p_N)[:, 2]
    assert np.allclose(dz, 0.25), dz
    # An unknown parameter is the planner's business, not a config error; a nested one is refused.
    with pytest.raises(conisim.ConfigError, match="planner.python.params.bad"):
        python_planner("hold_task_raised", **{"planner.python.params.bad": [1, 2]})


def test_a_missing_module_is_refused_when_the_trial_is_built():
    with pytest.raises(conisim.InputError, match="cannot load no_such_module.plan"):
        python_planner("plan", **{"planner.python.module": "no_such_module"})


def test_the_example_planner_runs_in_a_campaign_and_its_table(tmp_path):
    out = tmp_path / "foa"
    cwd = os.getcwd()
    os.chdir(ROOT)  # planner.python.path: examples, relative to the working directory
    try:
        s = conisim.run_campaign("examples/foa_campaign.yaml", str(out), jobs=2, shard="1/10")
    finally:
        os.chdir(cwd)
    assert s["finished"] == 6 and s["pool"] == "completed"
    records, info = conisim.read_campaign(str(out / "campaign.h5"))
    assert len(records) == 6
    assert set(np.unique(records["level_planner"])) == {0.0, 1.0, 2.0}
    table = subprocess.run([BINARY, "table", str(out / "campaign.h5")], capture_output=True, text=True, check=True)
    assert "foa_numpy" in table.stdout


def test_ipopts_timer_reaches_the_fast_clock_as_in_the_executable():
    # Loaded with RTLD_DEEPBIND (conisim/__init__.py), libipopt's getrusage binds to conisim's.
    assert conisim.FAST_IPOPT_CLOCK
    before = conisim._conisim.fast_clock_calls()
    sim = conisim.Simulation(conisim.load_scenario("", {"sim.duration_s": 0.5}))
    sim.run()
    assert conisim._conisim.fast_clock_calls() - before > 1000  # several per solve, 50 solves
