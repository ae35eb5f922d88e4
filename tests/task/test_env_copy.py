"""KeepoutParallelEnv pickles and deep-copies by rebuilding from its configs and replaying
its trial: the copy's next steps give exactly the original's observations, so SuperSuit's
vector wrappers (which pickle the env) work on it."""

import copy
import pickle

import numpy as np
import pytest

from keepout.task.config import KeepoutConfig
from keepout.task.env import KeepoutParallelEnv

COPIES = {"pickle": lambda env: pickle.loads(pickle.dumps(env)), "deepcopy": copy.deepcopy}


def play(env, actions):
    """Observations, rewards and endings of ``actions`` (a list of (attacker, defender))."""
    out = []
    for a, d in actions:
        if not env.agents:
            break
        obs, rewards, terminated, truncated, _ = env.step({"attacker": a, "defender": d})
        out.append((obs, rewards, terminated, truncated))
    return out


def same(left, right):
    """Two runs of :func:`play` (or any env's steps) are equal, step by step, to the bit."""
    assert len(left) == len(right) > 0
    for (o1, *rest1), (o2, *rest2) in zip(left, right, strict=True):
        assert o1.keys() == o2.keys()
        for agent in o1:
            np.testing.assert_array_equal(o1[agent], o2[agent])
        assert rest1 == rest2


@pytest.fixture(scope="module")
def env():
    """Mid-trial, on a non-default task, after a reset with a seed and some steps."""
    env = KeepoutParallelEnv(KeepoutConfig(attacker_kind="diff", circle_radius=0.3),
                             side_indicator=True)
    env.reset(seed=11)
    play(env, [(1, 5), (6, 0), (3, 3)])
    return env


@pytest.mark.parametrize("how", COPIES)
def test_a_copy_mid_trial_continues_exactly_as_the_original(env, how):
    twin = COPIES[how](env)
    assert twin.config == env.config and twin.side_indicator and twin.agents == env.agents
    np.testing.assert_array_equal(twin.state(), env.state())
    assert twin.np_random.integers(2**32) == copy.deepcopy(env.np_random).integers(2**32)
    assert twin.action_space("defender").sample() == \
        copy.deepcopy(env.action_space("defender")).sample()
    actions = [(k % 7, (3 * k) % 7) for k in range(8)]
    same(play(copy.deepcopy(env), actions), play(twin, actions))


def test_a_copy_before_reset_and_its_next_reset(env):
    fresh = KeepoutParallelEnv()
    twin = pickle.loads(pickle.dumps(fresh))
    first = fresh.reset(seed=4)[0]
    np.testing.assert_array_equal(twin.reset(seed=4)[0]["attacker"], first["attacker"])
    # a reset without a seed draws from np_random, which the copy carries over
    fresh.reset(seed=5)
    twin.reset(seed=5)
    again = pickle.loads(pickle.dumps(fresh))
    np.testing.assert_array_equal(again.reset()[0]["defender"], fresh.reset()[0]["defender"])


def test_supersuit_vector_envs_for_stable_baselines3():
    ss = pytest.importorskip("supersuit")
    from keepout.task.env import parallel_env

    vec = ss.pettingzoo_env_to_vec_env_v1(parallel_env())
    vec = ss.concat_vec_envs_v1(vec, 2, num_cpus=0, base_class="stable_baselines3")
    obs = vec.reset()
    assert obs.shape == (4, 7) and obs.dtype == np.float32
    obs, rewards, dones, infos = vec.step(np.array([1, 2, 3, 4]))
    assert obs.shape == (4, 7) and rewards.shape == (4,) and len(infos) == 4
    vec.close()
