"""conisim.env: the Gymnasium-shaped API contract (run by ctest as Python.Env)."""
import numpy as np
import pytest

from conisim.env import AvoidanceEnv, VectorAvoidanceEnv

SHORT = {"sim.duration_s": 4.0}


def rollout(env, seed, steps=25):
    obs, info = env.reset(seed=seed)
    trace = [obs]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(0.5 * (obs["goal_N"] - obs["p_NB_N"]))
        trace.append(dict(obs, reward=np.array(r)))
        if term or trunc:
            break
    return trace


def test_spaces_and_types():
    env = AvoidanceEnv(overrides=SHORT, max_points=256)
    assert env.action_space.shape == (3,)
    assert env.observation_space["points_N"].shape == (256, 3)
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs) if hasattr(env.observation_space, "contains") else True
    assert obs["points_N"].dtype == np.float32 and obs["points_mask"].dtype == np.int8
    obs, r, term, trunc, info = env.step(env.action_space.sample())
    assert isinstance(r, float) and isinstance(term, bool) and isinstance(trunc, bool)
    assert {"clearance_m", "tracking_error_m", "t_s"} <= set(info)
    with pytest.raises(ValueError):
        env.step([np.nan, 0, 0])
    with pytest.raises(ValueError):
        AvoidanceEnv(action="torque")


def test_seeded_resets_are_reproducible_bit_for_bit():
    a, b = AvoidanceEnv(overrides=SHORT), AvoidanceEnv(overrides=SHORT)
    ta, tb = rollout(a, 11), rollout(b, 11)
    assert len(ta) == len(tb)
    for x, y in zip(ta, tb):
        for k in x:
            assert np.array_equal(x[k], y[k]), k
    tc = rollout(a, 12)
    assert not all(np.array_equal(x["p_NB_N"], y["p_NB_N"]) for x, y in zip(ta, tc))


def test_the_trial_end_terminates_or_truncates():
    env = AvoidanceEnv(overrides={"sim.duration_s": 1.0})
    env.reset(seed=2)
    for _ in range(50):
        obs, r, term, trunc, info = env.step([0.0, 0.0, 0.0])
        if term or trunc:
            break
    assert trunc and not term and info["outcome"] in ("completed", "timeout")
    # Flying into the ground is a failure: terminated, with the penalty.
    env = AvoidanceEnv(overrides={"sim.duration_s": 5.0})
    env.reset(seed=2)
    for _ in range(50):
        obs, r, term, trunc, info = env.step([0.0, 0.0, -2.0])
        if term or trunc:
            break
    assert term and info["outcome"] in ("ground_contact", "ugv_collision", "collision") and r < -50


@pytest.mark.parametrize("mode", ["threads", "processes"])
def test_a_vector_of_environments_equals_its_members_alone(mode):
    vec = VectorAvoidanceEnv(2, mode=mode, overrides=SHORT, max_points=128)
    obs, infos = vec.reset(seed=20)
    assert obs["points_N"].shape == (2, 128, 3)
    actions = np.array([[0.1, 0.0, 0.0], [0.0, -0.1, 0.0]])
    for _ in range(5):
        obs, rew, term, trunc, info = vec.step(actions)
    vec.close()
    for k in range(2):
        alone = AvoidanceEnv(overrides=SHORT, max_points=128)
        o, _ = alone.reset(seed=20 + k)
        for _ in range(5):
            o, r, *_ = alone.step(actions[k])
        assert np.array_equal(o["p_NB_N"], obs["p_NB_N"][k]) and r == rew[k]


class _EndedSimulation:
    """Stands in for a finished conisim.Simulation: every outcome label through step()."""

    def __init__(self, sim, outcome):
        self._sim, self.outcome = sim, outcome
        self.ended, self.outcome_message, self.metrics = True, "stand-in", {}

    def __getattr__(self, name):
        return getattr(self._sim, name)

    def step(self, n):
        pass


def test_every_outcome_conisim_declares_ends_the_episode_once():
    from conisim import _conisim
    from conisim.env import FAILURE, OUTCOME_CLASSES, TERMINAL, TRUNCATED
    assert {"landing_failed", "tracking_failed", "crashed", "success", "timeout"} <= set(OUTCOME_CLASSES)
    assert TERMINAL | TRUNCATED == set(OUTCOME_CLASSES) and not TERMINAL & TRUNCATED
    assert set(_conisim.OUTCOME_CLASSES.values()) == {"success", "failure", "truncated"}
    env = AvoidanceEnv(overrides=SHORT, max_points=16)
    for outcome in OUTCOME_CLASSES:
        env.reset(seed=3)
        env._sim = _EndedSimulation(env._sim, outcome)
        obs, r, term, trunc, info = env.step([0.0, 0.0, 0.0])
        assert term != trunc, outcome  # exactly one
        assert term == (outcome in TERMINAL) and info["outcome"] == outcome
        assert (r < -50) == (outcome in FAILURE), (outcome, r)
        # The end is paid once: another step returns the same flags and no reward.
        obs2, r2, term2, trunc2, _ = env.step([0.0, 0.0, 0.0])
        assert (term2, trunc2, r2) == (term, trunc, 0.0) and np.array_equal(obs2["p_NB_N"], obs["p_NB_N"])


def test_a_vector_environment_resets_a_finished_member_in_the_same_step():
    vec = VectorAvoidanceEnv(2, mode="threads", overrides={"sim.duration_s": 0.5}, max_points=16)
    vec.reset(seed=5)
    ended = None
    for _ in range(10):
        obs, rew, term, trunc, infos = vec.step(np.zeros((2, 3)))
        if trunc.any() or term.any():
            ended = infos
            break
    vec.close()
    assert ended is not None, "a 0.5 s trial ends within ten 0.1 s steps"
    k = int(np.argmax(trunc | term))
    assert "final_observation" in ended[k] and ended[k]["final_info"]["outcome"] in ("completed", "timeout")
    # The row returned is the new trial's first observation, not the ended one's last.
    assert not np.array_equal(obs["p_NB_N"][k], ended[k]["final_observation"]["p_NB_N"]) or ended[k]["seed"] != 5 + k
