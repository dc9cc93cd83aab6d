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
