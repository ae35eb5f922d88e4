"""The Gymnasium environments and the PettingZoo factories: registration, the libraries' own
checkers, bounded observations, seeding, and one trial loop under both."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_seed_test, state_test

import keepout  # noqa: F401  (registers keepout/Attacker-v0, keepout/Defender-v0)
from keepout.task.config import KeepoutConfig
from keepout.task.env import (
    OBSERVATION_LAYOUT,
    SIDE_ENTRY,
    KeepoutParallelEnv,
    env,
    parallel_env,
)
from keepout.task.geometry import state_features
from keepout.task.gym_env import KeepoutGymEnv
from keepout.task.rules import Outcome
from keepout.task.trial import SIDES

README = Path(__file__).resolve().parents[2] / "README.md"
SHORT = KeepoutConfig(time_limit=2.0)  # trials of at most 20 decisions


def episode(environment, seed: int, action_seed: int) -> list[tuple]:
    """One whole episode of a single-agent env under random actions."""
    rng = np.random.default_rng(action_seed)
    observation, _ = environment.reset(seed=seed)
    steps = [(observation,)]
    done = False
    while not done:
        step = environment.step(int(rng.integers(environment.action_space.n)))
        steps.append(step)
        done = step[2] or step[3]
    return steps


@pytest.mark.parametrize("env_id", ["keepout/Attacker-v0", "keepout/Defender-v0"])
def test_registered_envs_pass_gymnasium_check_env(env_id):
    made = gymnasium.make(env_id, opponent="wolf", config=SHORT)
    assert made.unwrapped.side == env_id.split("/")[1][:-3].lower()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker's warnings count as failures
        check_env(made.unwrapped, skip_render_check=True)
    space = made.observation_space
    assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))


def test_one_trial_loop_under_both_apis():
    """The attacker against ``straight`` (always the middle point) plays exactly the
    parallel env's trial with the defender choosing the middle point every step."""
    gym_env = KeepoutGymEnv("attacker", "straight", SHORT)
    parallel = KeepoutParallelEnv(SHORT)
    middle = SHORT.n_actions // 2
    for seed in (0, 1):
        single = episode(gym_env, seed, seed)
        rng = np.random.default_rng(seed)
        observations, _ = parallel.reset(seed=seed)
        np.testing.assert_array_equal(single[0][0], observations["attacker"])
        for observation, reward, terminated, truncated, info in single[1:]:
            action = int(rng.integers(SHORT.n_actions))
            observations, rewards, terminations, truncations, infos = parallel.step(
                {"attacker": action, "defender": middle})
            np.testing.assert_array_equal(observation, observations["attacker"])
            assert (reward, terminated, truncated) == (
                rewards["attacker"], terminations["attacker"], truncations["attacker"])
            assert info == infos["attacker"]
        assert parallel.agents == []


def test_same_seed_same_episode_and_np_random():
    first = KeepoutGymEnv("defender", "wolf", SHORT)
    second = KeepoutGymEnv("defender", "wolf", SHORT)
    a, b = episode(first, 5, 0), episode(second, 5, 0)
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x[0], y[0])
        assert x[1:] == y[1:]
    # unseeded resets draw their trials from np_random, seeded by the last seeded reset
    assert first.np_random.integers(1 << 30) == second.np_random.integers(1 << 30)
    np.testing.assert_array_equal(first.reset()[0], second.reset()[0])


def test_saved_policy_opponent(tmp_path):
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(trials=2, checkpoint_every=2, keepout=SHORT), tmp_path).train()
    made = gymnasium.make("keepout/Attacker-v0", opponent=str(summary.policies["defender"]),
                          config=SHORT)
    steps = episode(made, 0, 0)
    assert Outcome(steps[-1][-1]["outcome"]) in Outcome
    with pytest.raises(ValueError, match="cannot play defender"):
        KeepoutGymEnv("attacker", str(summary.policies["attacker"]), SHORT)


def test_bad_arguments():
    with pytest.raises(ValueError, match="side must be"):
        KeepoutGymEnv("goalie")
    with pytest.raises(ValueError, match="unknown player 'wolfe'"):
        KeepoutGymEnv("attacker", "wolfe")


def test_bounded_observations_and_side_indicator():
    parallel = KeepoutParallelEnv(SHORT, side_indicator=True)
    observations, _ = parallel.reset(seed=2)
    assert {side: observations[side][-1] for side in SIDES} == {"attacker": 0, "defender": 1}
    for side in SIDES:
        space = parallel.observation_space(side)
        assert space.shape == (len(OBSERVATION_LAYOUT) + 1,)
        assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
        assert space.contains(observations[side])
    plain = KeepoutParallelEnv(SHORT).observation_space("attacker")
    assert plain.shape == (len(OBSERVATION_LAYOUT),)
    # the bounds reach the field's corners: D is the half-diagonal
    field = parallel.match.world.field
    assert plain.high[0] == pytest.approx(np.hypot(field.half_length, field.half_width))


def test_pettingzoo_factories_state_and_seeding():
    api_test(env(SHORT), num_cycles=40)
    state_test(env(SHORT), parallel_env(SHORT), num_cycles=20)
    parallel_seed_test(lambda: parallel_env(SHORT), num_cycles=30)
    parallel = parallel_env(SHORT)
    parallel.reset(seed=3)
    for _ in range(5):
        parallel.step({side: 3 for side in SIDES})
    world = parallel.trial.world
    truth = [np.concatenate([world.true_poses()[i, :2], world.true_velocities()[i, :2]])
             for i in range(2)]
    state = parallel.state()
    assert parallel.state_space.contains(state)
    np.testing.assert_allclose(state, state_features(*truth), rtol=1e-6, atol=1e-6)
    # each agent sees the true state through its tracker: close, not equal
    assert np.abs(state[:3] - parallel._observe()["attacker"][:3]).max() < 0.1
    samples = [parallel.action_space("attacker").sample() for _ in range(8)]
    again = parallel_env(SHORT)
    again.reset(seed=3)
    assert samples == [again.action_space("attacker").sample() for _ in range(8)]


def test_observation_tables_match_the_layout():
    """The README's and the module docstring's tables name the entries in their order."""
    import keepout.task.env as module

    expected = [name for name, _, _ in (*OBSERVATION_LAYOUT, SIDE_ENTRY)]
    readme = re.findall(r"^\| (\d) \| `(\w+)` \| ([^|]+?) \|", README.read_text(), re.M)
    docstring = re.findall(r"^(\d)\s+``(\w+)``\s+(\S+)", module.__doc__, re.M)
    for rows in (readme, docstring):
        assert [int(index) for index, _, _ in rows] == list(range(len(expected)))
        assert [name for _, name, _ in rows] == expected
        assert [unit for _, _, unit in rows][:-1] == [unit for _, unit, _ in OBSERVATION_LAYOUT]


def readme_example() -> str:
    """The README's Stable-Baselines3 example (the python block after its marker)."""
    text = README.read_text()
    match = re.search(r"<!-- sb3-example -->\s*```python\n(.*?)```", text, re.S)
    assert match, "README lost its Stable-Baselines3 example"
    return match.group(1)


def test_readme_trains_a_stable_baselines3_agent(tmp_path, monkeypatch):
    pytest.importorskip("stable_baselines3")
    import torch

    code = readme_example()
    tiny = {"n_steps=1024": "n_steps=32", "batch_size=64": "batch_size=16",
            "total_timesteps=100_000": "total_timesteps=64"}
    for full, small in tiny.items():
        assert full in code, f"the README example no longer says {full}"
        code = code.replace(full, small)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # a tiny network: threads only contend on a busy machine
    try:
        exec(compile(code, "README.md", "exec"), namespace)
    finally:
        torch.set_num_threads(threads)
    assert (tmp_path / "ppo_attacker.zip").is_file()
    assert Outcome(namespace["info"]["outcome"]) in Outcome
    assert namespace["model"].num_timesteps >= 64


def test_keepout_never_imports_torch():
    import subprocess
    import sys

    code = ("import sys, gymnasium, keepout, keepout.task.gym_env, keepout.cli; "
            "gymnasium.make('keepout/Attacker-v0'); print('torch' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, cwd=README.parent)
    assert result.stdout.strip() == "False"
