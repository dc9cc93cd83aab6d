"""Python planners for tests/python: one that holds the task, and every way one can go wrong."""
import numpy as np

calls = {"hold": 0}


def hold_task(obs):
    calls["hold"] += 1
    return {"p": obs["task_p_N"], "v": obs["task_v_N"]}


def raises(obs):
    raise RuntimeError("a planner that raises")


def returns_nan(obs):
    p = np.array(obs["task_p_N"], dtype=float)
    p[3, 1] = np.nan
    return {"p": p, "v": obs["task_v_N"]}


def wrong_shape(obs):
    return {"p": np.zeros((obs["horizon"] - 1, 3)), "v": obs["task_v_N"]}


def not_a_dict(obs):
    return 42


def only_q(obs):
    H = obs["horizon"]
    return {"p": obs["task_p_N"], "v": obs["task_v_N"], "q": np.tile([1.0, 0, 0, 0], (H, 1))}


def flaky(obs):
    """The task's own trajectory, but on every tenth planner tick (0.09 s, 0.19 s, ... at 100 Hz)
    an array of the wrong shape: a method that fails now and then, the same ticks in every run
    (scenarios/on_failure.yaml measures what planner.on_failure does with it)."""
    if int(round(obs["t_s"] * 100.0)) % 10 == 9:
        return {"p": np.zeros((obs["horizon"] - 1, 3)), "v": obs["task_v_N"]}
    return {"p": obs["task_p_N"], "v": obs["task_v_N"]}


def hold_task_raised(obs):
    """The task's own trajectory, raised by planner.python.params.dz (m; 0 without it)."""
    p = np.array(obs["task_p_N"], dtype=float)
    p[:, 2] += float(obs["params"].get("dz", 0.0))
    return {"p": p, "v": obs["task_v_N"]}
