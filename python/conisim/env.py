"""A Gymnasium-shaped environment over conisim's closed loop (docs/python.md).

The agent acts through the planner slot: its action is the reference the NMPC tracks (a velocity
in N, or a position in N), held for one environment step (`control_ticks` control ticks, 0.1 s by
default); the NMPC, the UAV and the UGV run in C++ between actions. Gymnasium is not a Debian
package, so this module does not need it: when it is importable the spaces are real
gymnasium.spaces, otherwise small stand-ins with the same fields (shape, low, high, dtype,
sample, contains).

Observation (all in N, what the UAV stack sees): p_NB_N, v_NB_N (3,) float64, the estimate;
goal_N (3,) the task's goal now; points_N (max_points, 3) float32, the latest LiDAR frame (the
nearest max_points to the UAV, zero-padded) with points_mask (max_points,) int8 (1 for a real
point).

Reward per step of dt seconds (documented defaults, every weight an argument):
    r = -w_track * |p - goal| * dt                      progress on the task (true relative position)
        - w_clear * max(0, clear_margin - clearance) * dt   near obstacles
        - collision_penalty                              once, when the trial ends in a collision,
                                                         a UGV collision, ground contact or divergence
        + success_bonus                                  once, when it ends in success
terminated: the trial ended in success or a failure; truncated: it ran out of time or had no
task (timeout, completed, no_ugv_goal). Which outcome is which is conisim's own declaration
(OUTCOME_CLASSES, from sim/trial_metrics.hpp), so every outcome, present and future, is one of the
two. The end's penalty or bonus is paid once: a step after the end returns the final observation,
reward 0 and the same flags. info has the outcome, its message, the metrics at the end, and the
true clearance.
"""
import itertools
import threading

import numpy as np

from . import _conisim

try:  # real spaces when Gymnasium is there
    import gymnasium
    from gymnasium import spaces as _gym_spaces
except ImportError:  # pragma: no cover - depends on the machine
    gymnasium = None
    _gym_spaces = None

# Every TrialOutcome label with its class ("success", "failure" or "truncated"), as C++ declares it.
OUTCOME_CLASSES = dict(_conisim.OUTCOME_CLASSES)
FAILURE = {o for o, c in OUTCOME_CLASSES.items() if c == "failure"}
TRUNCATED = {o for o, c in OUTCOME_CLASSES.items() if c == "truncated"}
TERMINAL = {o for o, c in OUTCOME_CLASSES.items() if c != "truncated"}


class Box:
    """A stand-in for gymnasium.spaces.Box: bounds, shape, dtype, sample(), contains()."""

    def __init__(self, low, high, shape, dtype):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        lo = np.where(np.isfinite(self.low), self.low, -1e3)
        hi = np.where(np.isfinite(self.high), self.high, 1e3)
        return self._rng.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class DictSpace(dict):
    """A stand-in for gymnasium.spaces.Dict."""

    def sample(self):
        return {k: v.sample() for k, v in self.items()}

    def contains(self, x):
        return set(x) == set(self) and all(self[k].contains(x[k]) for k in self)


def _box(low, high, shape, dtype):
    if _gym_spaces is not None:
        return _gym_spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    return Box(low, high, shape, dtype)


def _dict(d):
    return _gym_spaces.Dict(d) if _gym_spaces is not None else DictSpace(d)


# Each environment is its planner: conisim imports `conisim.env` and calls `_planners[<id>]`
# through a module attribute, so many environments share one process (and one interpreter).
_ids = itertools.count()
_lock = threading.Lock()


class AvoidanceEnv:
    """reset(seed=None, options=None) -> (obs, info); step(action) -> (obs, reward, terminated,
    truncated, info). `scenario` is a path ('' for the embedded default) or a conisim.Scenario's
    path; `overrides` apply on top (and on top of them the planner slot is the agent's)."""

    metadata = {"render_modes": []}

    def __init__(self, scenario="", overrides=None, action="velocity", control_ticks=10, max_points=1024,
                 max_speed_mps=2.0, position_bound_m=5.0, w_track=1.0, w_clear=5.0, clear_margin_m=0.5,
                 collision_penalty=100.0, success_bonus=10.0):
        if action not in ("velocity", "position"):
            raise ValueError("action: 'velocity' or 'position'")
        if control_ticks < 1 or max_points < 1:
            raise ValueError("control_ticks and max_points must be positive")
        self.scenario_path = scenario
        self.overrides = dict(overrides or {})
        self.action_kind = action
        self.control_ticks = int(control_ticks)
        self.max_points = int(max_points)
        self.max_speed_mps = float(max_speed_mps)
        self.w_track, self.w_clear, self.clear_margin_m = float(w_track), float(w_clear), float(clear_margin_m)
        self.collision_penalty, self.success_bonus = float(collision_penalty), float(success_bonus)
        with _lock:
            self._id = next(_ids)
        globals()[f"_planner_{self._id}"] = self._plan  # conisim calls conisim.env._planner_<id>
        if action == "velocity":
            self.action_space = _box(-self.max_speed_mps, self.max_speed_mps, (3,), np.float64)
        else:
            self.action_space = _box(-position_bound_m, position_bound_m, (3,), np.float64)
        inf = np.inf
        self.observation_space = _dict({
            "p_NB_N": _box(-inf, inf, (3,), np.float64),
            "v_NB_N": _box(-inf, inf, (3,), np.float64),
            "goal_N": _box(-inf, inf, (3,), np.float64),
            "points_N": _box(-inf, inf, (self.max_points, 3), np.float32),
            "points_mask": _box(0, 1, (self.max_points,), np.int8),
        })
        self._sim = None
        self._end = None  # (obs, terminated, truncated, info) once the trial has ended
        self._seed_rng = None
        self._action = np.zeros(3)
        self._last_obs = None

    def __del__(self):
        globals().pop(f"_planner_{getattr(self, '_id', -1)}", None)

    # The planner slot: called by conisim at each planner tick with the stack's observation.
    def _plan(self, obs):
        H, dt = obs["horizon"], obs["dt_s"]
        p0 = np.asarray(obs["p_NB_N"])
        steps = (np.arange(1, H + 1) * dt)[:, None]
        if self.action_kind == "velocity":
            v = np.broadcast_to(self._action, (H, 3))
            p = p0 + steps * self._action
        else:
            p = np.broadcast_to(self._action, (H, 3))
            v = np.zeros((H, 3))
        self._last_obs = {k: (np.array(v_, copy=True) if isinstance(v_, np.ndarray) else v_) for k, v_ in obs.items()}
        return {"p": np.array(p), "v": np.array(v)}

    def _observation(self):
        o = self._sim.observation()
        goal = self._last_obs["goal_N"] if self._last_obs is not None else np.array(o["p_NB_N"])
        pts = np.asarray(o["points_N"])
        padded = np.zeros((self.max_points, 3), dtype=np.float32)
        mask = np.zeros(self.max_points, dtype=np.int8)
        if len(pts):
            if len(pts) > self.max_points:  # the nearest ones
                d = np.linalg.norm(pts - np.asarray(o["p_NB_N"], dtype=np.float32), axis=1)
                pts = pts[np.argsort(d, kind="stable")[: self.max_points]]
            padded[: len(pts)] = pts
            mask[: len(pts)] = 1
        return {"p_NB_N": np.array(o["p_NB_N"]), "v_NB_N": np.array(o["v_NB_N"]), "goal_N": np.array(goal),
                "points_N": padded, "points_mask": mask}

    def reset(self, seed=None, options=None):
        """A new trial. seed: the trial's sim.seed (and the start of the sequence later resets
        without a seed take); options: {'overrides': {...}} for this trial only."""
        if seed is not None:
            self._seed_rng = np.random.default_rng(seed)
            trial_seed = int(seed)
        else:
            if self._seed_rng is None:
                self._seed_rng = np.random.default_rng()
            trial_seed = int(self._seed_rng.integers(0, 2**63 - 1))
        overrides = dict(self.overrides)
        overrides.update((options or {}).get("overrides", {}))
        overrides.update({"sim.seed": trial_seed, "planner.type": "python", "planner.python.module": "conisim.env",
                          "planner.python.callable": f"_planner_{self._id}", "planner.python.path": ""})
        scenario = _conisim.load_scenario(self.scenario_path, overrides)
        self._sim = _conisim.Simulation(scenario)
        self._end = None
        self._action = np.zeros(3) if self.action_kind == "velocity" else np.zeros(3)
        self._last_obs = None
        if self.action_kind == "position":
            self._action = np.array(self._sim.observation()["p_NB_N"], dtype=float)
        self._sim.step(1)  # the first control tick: the planner has seen the trial once
        return self._observation(), {"seed": trial_seed, "scenario": scenario.name}

    def step(self, action):
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(action, dtype=float).reshape(3)
        if not np.all(np.isfinite(a)):
            raise ValueError("step: a non-finite action")
        if self._end is not None:  # after the end: nothing moves and nothing is paid again
            obs, terminated, truncated, info = self._end
            return obs, 0.0, terminated, truncated, dict(info)
        self._action = np.clip(a, self.action_space.low, self.action_space.high)
        t0 = self._sim.time
        self._sim.step(self.control_ticks * self._sim.ticks_per_control)
        dt = self._sim.time - t0
        truth = self._sim.truth()
        goal = self._last_obs["goal_N"] if self._last_obs is not None else truth["p_NB_N"]
        err = float(np.linalg.norm(truth["p_NB_N"] - goal))
        clearance = float(truth["clearance_m"])
        reward = -self.w_track * err * dt - self.w_clear * max(0.0, self.clear_margin_m - clearance) * dt
        terminated = truncated = False
        info = {"clearance_m": clearance, "tracking_error_m": err, "t_s": self._sim.time}
        if self._sim.ended:
            outcome = self._sim.outcome
            terminated, truncated = outcome in TERMINAL, outcome in TRUNCATED
            if outcome in FAILURE:
                reward -= self.collision_penalty
            if outcome == "success":
                reward += self.success_bonus
            info.update(outcome=outcome, message=self._sim.outcome_message, metrics=self._sim.metrics)
            self._end = (self._observation(), terminated, truncated, info)
            return self._end[0], float(reward), terminated, truncated, info
        return self._observation(), float(reward), terminated, truncated, info

    def _step_autoreset(self, action):
        """step(), and when the trial ended, reset() at once (the next seed of this environment's
        sequence): the vector environment's autoreset. The ended trial's last observation and info
        are in info['final_observation'] and info['final_info']."""
        obs, reward, terminated, truncated, info = self.step(action)
        if terminated or truncated:
            final_obs, final_info = obs, info
            obs, reset_info = self.reset()
            info = dict(reset_info, final_observation=final_obs, final_info=final_info)
        return obs, reward, terminated, truncated, info

    @property
    def simulation(self):
        """The conisim.Simulation of the current trial (its truth(), metrics, write())."""
        return self._sim


class VectorAvoidanceEnv:
    """K environments stepped together. mode 'threads' (the NMPC's dense solver is thread-safe,
    and the C++ loop releases the GIL), 'processes' (one worker process each: for
    uav_controller.mpc.linear_solver mumps, which is not), or 'auto' (threads unless the
    overrides ask for mumps). reset(seed) seeds environment k with seed + k. An environment whose
    trial ends in step() is reset in that same step, as Gymnasium's vector environments do
    (same-step autoreset): its row of the returned observation is the new trial's first, and
    info[k] holds 'final_observation' and 'final_info' of the one that ended."""

    def __init__(self, num_envs, mode="auto", **env_kwargs):
        if num_envs < 1:
            raise ValueError("num_envs must be positive")
        solver = str((env_kwargs.get("overrides") or {}).get("uav_controller.mpc.linear_solver", "dense"))
        self.mode = ("processes" if solver == "mumps" else "threads") if mode == "auto" else mode
        if self.mode not in ("threads", "processes"):
            raise ValueError("mode: 'auto', 'threads' or 'processes'")
        self.num_envs = num_envs
        if self.mode == "threads":
            from concurrent.futures import ThreadPoolExecutor
            self.envs = [AvoidanceEnv(**env_kwargs) for _ in range(num_envs)]
            self._pool = ThreadPoolExecutor(max_workers=num_envs)
        else:
            import multiprocessing as mp
            ctx = mp.get_context("fork")
            self._pipes, self._procs = [], []
            for _ in range(num_envs):
                parent, child = ctx.Pipe()
                proc = ctx.Process(target=_worker, args=(child, env_kwargs), daemon=True)
                proc.start()
                child.close()
                self._pipes.append(parent)
                self._procs.append(proc)
        probe = self.envs[0] if self.mode == "threads" else AvoidanceEnv(**env_kwargs)
        self.single_action_space, self.single_observation_space = probe.action_space, probe.observation_space

    def _map(self, name, args):
        if self.mode == "threads":
            return list(self._pool.map(lambda ea: getattr(ea[0], name)(*ea[1]), zip(self.envs, args)))
        for pipe, a in zip(self._pipes, args):
            pipe.send((name, a))
        results = [pipe.recv() for pipe in self._pipes]
        for r in results:
            if isinstance(r, BaseException):
                raise r
        return results

    def reset(self, seed=None, options=None):
        out = self._map("reset", [((None if seed is None else seed + k), options) for k in range(self.num_envs)])
        return _stack([o for o, _ in out]), [i for _, i in out]

    def step(self, actions):
        out = self._map("_step_autoreset", [(np.asarray(actions)[k],) for k in range(self.num_envs)])
        obs, rew, term, trunc, info = zip(*out)
        return _stack(obs), np.array(rew), np.array(term), np.array(trunc), list(info)

    def close(self):
        if self.mode == "threads":
            self._pool.shutdown()
        else:
            for pipe in self._pipes:
                pipe.send(("close", ()))
            for proc in self._procs:
                proc.join(timeout=10)


def _stack(observations):
    return {k: np.stack([o[k] for o in observations]) for k in observations[0]}


def _worker(pipe, env_kwargs):  # pragma: no cover - runs in the child process
    env = AvoidanceEnv(**env_kwargs)
    while True:
        name, args = pipe.recv()
        if name == "close":
            pipe.close()
            return
        try:
            pipe.send(getattr(env, name)(*args))
        except BaseException as e:  # sent back and raised in the parent
            pipe.send(e)
