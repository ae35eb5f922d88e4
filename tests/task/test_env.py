"""The PettingZoo environment: API conformance, determinism, rewards and endings."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from keepout.task.config import KeepoutConfig
from keepout.task.env import KeepoutParallelEnv
from keepout.task.rules import PAYOFFS, Outcome
from keepout.task.scripted import FixedAction, ZigZag
from keepout.task.trial import SIDES, KeepoutMatch


@pytest.fixture(scope="module")
def env():
    return KeepoutParallelEnv()


def play(env: KeepoutParallelEnv, seed: int, action_seed: int) -> list[tuple]:
    """One whole trial under random actions drawn from ``action_seed``."""
    rng = np.random.default_rng(action_seed)
    observations, _ = env.reset(seed=seed)
    steps = [(observations,)]
    while env.agents:
        actions = {side: int(rng.integers(env.config.n_actions)) for side in env.agents}
        steps.append(env.step(actions))
    return steps


def test_parallel_api(env):
    parallel_api_test(env, num_cycles=120)


def test_spaces_and_observations(env):
    observations, infos = env.reset(seed=1)
    assert env.agents == list(SIDES) == env.possible_agents
    for side in SIDES:
        assert env.action_space(side).n == env.config.n_actions
        assert observations[side].shape == (7,) and observations[side].dtype == np.float32
        assert env.observation_space(side).contains(observations[side])
        assert infos[side]["outcome"] is None
    # each side sees the attacker about start_distance from the centre, with its own tracker
    for side in SIDES:
        assert observations[side][0] == pytest.approx(env.config.start_distance, abs=0.02)


@pytest.mark.parametrize("seed", [7, 9])
def test_reset_starts_the_trial_run_trial_plays(env, seed):
    """The environment driven by a zig-zag attacker and a pursuing defender plays, decision
    for decision, the trial ``run_trial`` plays with the same players and seed: the same
    decisions, outcome, duration and final poses, to the bit.

    Seeds whose trials have no decision with unchanged tiles: there ``run_trial`` keeps the
    side's target while the env, asking every agent every step, chooses it afresh from the
    current state (seeds 8 and 10 have such decisions; ``test_trial`` covers the rule)."""
    env.reset(seed=seed)
    assert env.trial.bearing == KeepoutMatch().begin(seed).bearing
    assert all(env.trial.ready(side) for side in SIDES)
    zigzag, steps, features = ZigZag(), 0, np.zeros((env.config.n_actions, 1))
    while env.agents:
        env.step({"attacker": zigzag.act(features, None), "defender": 3})
        steps += 1
    match = KeepoutMatch()
    result = match.run_trial({"attacker": ZigZag(), "defender": FixedAction(3)}, seed)
    assert result == env.trial.result()
    assert result.decisions == dict.fromkeys(SIDES, steps)
    assert np.array_equal(match.world.true_poses(), env.match.world.true_poses())


def test_same_seed_same_run(env):
    first, second = play(env, 3, 0), play(KeepoutParallelEnv(), 3, 0)
    assert len(first) == len(second)
    for a, b in zip(first, second, strict=True):
        for side in SIDES:
            np.testing.assert_array_equal(a[0][side], b[0][side])
        assert a[1:4] == b[1:4]


def test_rewards_and_endings_follow_the_referee(env):
    outcomes = set()
    for seed in range(4):
        *_, (_, rewards, terminated, truncated, infos) = play(env, seed, seed)
        outcome = Outcome(infos["attacker"]["outcome"])
        outcomes.add(outcome)
        assert rewards == {side: getattr(PAYOFFS[outcome], side) for side in SIDES}
        assert all(terminated.values()) == (outcome is not Outcome.TIMEOUT)
        assert all(truncated.values()) == (outcome is Outcome.TIMEOUT)
        assert env.agents == []
    assert Outcome.SCORED in outcomes


def test_time_limit_truncates():
    env = KeepoutParallelEnv(KeepoutConfig(time_limit=0.5))
    steps = play(env, 0, 0)
    _, rewards, terminated, truncated, infos = steps[-1]
    assert infos["attacker"]["outcome"] == "timeout"
    assert all(truncated.values()) and not any(terminated.values())
    assert rewards == dict.fromkeys(SIDES, 0.0)
    assert infos["attacker"]["time"] == pytest.approx(0.5)
    assert sum(step[-1]["attacker"]["dt"] for step in steps[1:]) == pytest.approx(0.4)


def test_bad_calls(env):
    fresh = KeepoutParallelEnv()
    with pytest.raises(RuntimeError, match="reset"):
        fresh.step({"attacker": 0, "defender": 0})
    env.reset(seed=0)
    with pytest.raises(ValueError, match="defender"):
        env.step({"attacker": 0})
    with pytest.raises(ValueError, match="action"):
        env.step({"attacker": 0, "defender": 7})
    with pytest.raises(ValueError, match="integer"):
        env.step({"attacker": 2.5, "defender": 0})
