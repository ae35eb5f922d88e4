"""The soccer env keeps the keepout env's conventions (tests/task/test_env_copy.py,
tests/task/test_render.py): seeded spaces of its own per agent, pickling and deep copies
that rebuild it and replay its episode exactly, SuperSuit's vector wrappers for
Stable-Baselines3, and overhead-camera rendering that shows the robots and the ball and
leaves the simulation as it was."""

import copy
import pickle

import numpy as np
import pytest

from keepout.soccer.env import MENU, SoccerParallelEnv
from tests.task.test_env_copy import same
from tests.task.test_render import pixel

COPIES = {"pickle": lambda env: pickle.loads(pickle.dumps(env)), "deepcopy": copy.deepcopy}


def menu_actions(k: int) -> dict[str, int]:
    return {"home0": (3 * k + 1) % len(MENU), "home1": MENU.index("shoot Aim"),
            "away0": MENU.index("goalie"), "away1": (5 * k) % len(MENU)}


def play(env, steps, first=0):
    """Observations, rewards and endings of ``steps`` menu steps from step ``first``."""
    out = []
    for k in range(first, first + steps):
        if not env.agents:
            break
        obs, rewards, terminated, truncated, _ = env.step(menu_actions(k))
        out.append((obs, rewards, terminated, truncated))
    return out


@pytest.fixture(scope="module")
def env():
    """Mid-episode, on non-default settings, after a reset without a seed and some steps."""
    env = SoccerParallelEnv(2, 2, seconds=3.0, decision_frames=2, end_on_goal=False)
    env.reset(seed=11)
    env.reset()  # the episode's seed drawn from np_random
    play(env, 3)
    return env


@pytest.mark.parametrize("how", COPIES)
def test_a_copy_mid_episode_continues_exactly_as_the_original(env, how):
    twin = COPIES[how](env)
    assert twin.agents == env.agents and twin.decision_frames == 2 and not twin.end_on_goal
    assert twin.match.world.time == env.match.world.time
    np.testing.assert_array_equal(twin.match.world.true_poses(), env.match.world.true_poses())
    assert twin.np_random.integers(2**32) == copy.deepcopy(env.np_random).integers(2**32)
    assert twin.action_space("away1").sample() == \
        copy.deepcopy(env.action_space("away1")).sample()
    same(play(copy.deepcopy(env), 6, 3), play(twin, 6, 3))


def test_direct_actions_replay_bit_for_bit():
    env = SoccerParallelEnv(1, 1, seconds=2.0, action_mode="direct")
    env.reset(seed=2)
    action = {"home0": np.array([-0.31, 0.27, 0.4, 0.0, 0.0]),  # float64, not float32
              "away0": np.array([0.5, -0.1, 0.0, 0.0, 1.0], dtype=np.float32)}
    for _ in range(3):
        env.step(action)
    twin = pickle.loads(pickle.dumps(env))
    for _ in range(3):
        a, b = env.step(action)[0], twin.step(action)[0]
        np.testing.assert_array_equal(a["home0"], b["home0"])


def test_a_copy_before_reset_and_its_next_reset():
    fresh = SoccerParallelEnv(1, 1, seconds=2.0)
    twin = pickle.loads(pickle.dumps(fresh))
    np.testing.assert_array_equal(twin.reset(seed=4)[0]["away0"],
                                  fresh.reset(seed=4)[0]["away0"])
    again = pickle.loads(pickle.dumps(fresh))
    np.testing.assert_array_equal(again.reset()[0]["home0"], fresh.reset()[0]["home0"])


def test_each_agent_has_its_own_seeded_spaces():
    env = SoccerParallelEnv(2, 2, seconds=2.0)
    assert env.action_space("home0") is not env.action_space("away0")
    env.reset(seed=3)
    draws = [env.action_space(a).sample() for a in env.possible_agents]
    env.reset(seed=3)
    assert [env.action_space(a).sample() for a in env.possible_agents] == draws
    env.reset(seed=3)
    env.action_space("home0").sample()  # drawing for one agent leaves the others' streams
    assert env.action_space("away1").sample() == draws[3]


def test_supersuit_vector_envs_for_stable_baselines3():
    ss = pytest.importorskip("supersuit")
    from keepout.soccer.env import parallel_env

    vec = ss.pettingzoo_env_to_vec_env_v1(parallel_env(home=1, away=1, seconds=2.0))
    vec = ss.concat_vec_envs_v1(vec, 2, num_cpus=0, base_class="stable_baselines3")
    obs = vec.reset()
    size = SoccerParallelEnv(1, 1).observation_space("home0").shape[0]
    assert obs.shape == (4, size) and obs.dtype == np.float32
    obs, rewards, dones, infos = vec.step(np.array([1, 2, 6, 0]))
    assert obs.shape == (4, size) and rewards.shape == (4,) and len(infos) == 4
    vec.close()


@pytest.fixture(scope="module")
def frames():
    """Two episodes with the robots in different places, rendered after three steps."""
    out = []
    for seed, moves in ((0, ("stop", "stop")), (0, ("clear", "steal"))):
        env = SoccerParallelEnv(1, 1, seconds=5.0, render_mode="rgb_array")
        env.reset(seed=seed)
        for _ in range(8):
            env.step({"home0": MENU.index(moves[0]), "away0": MENU.index(moves[1])})
        world = env.match.world
        out.append((env.render(), world.true_poses()[:, :2].copy(),
                    world.true_ball()[:2].copy(), env))
    return out


def test_a_frame_shows_the_robots_and_the_ball_where_they_are(frames):
    (first, poses, ball, env), (second, other_poses, other_ball, _) = frames
    assert first.shape == (480, 640, 3) and first.dtype == np.uint8
    assert env.metadata["render_fps"] == 10 and "rgb_array" in env.metadata["render_modes"]
    height, width = first.shape[:2]
    world = env.match.world
    moved = [(x, y) for x, y in poses if np.min(np.hypot(*(other_poses - (x, y)).T)) > 0.3]
    assert moved, "the two episodes should leave some robot in different places"
    for x, y in moved:  # where a robot stands in the first episode and in neither in the second
        row, col = pixel(world, x, y, height, width)
        patch = (slice(row - 2, row + 3), slice(col - 2, col + 3))
        assert np.abs(first[patch].astype(int) - second[patch].astype(int)).mean() > 20
    assert np.hypot(*(ball - other_ball)) > 0.2  # the second episode's robot moved the ball
    for x, y in (ball, other_ball):  # the ball shows where it lies in each, not in the other
        row, col = pixel(world, x, y, height, width)
        patch = (slice(row - 1, row + 2), slice(col - 1, col + 2))
        assert np.abs(first[patch].astype(int) - second[patch].astype(int)).mean() > 20
    # a corner outside the field, where nothing is in either episode, looks the same
    corner = (slice(5, 15), slice(5, 15))
    np.testing.assert_array_equal(first[corner], second[corner])


def test_rendering_leaves_the_simulation_as_it_was():
    plain = SoccerParallelEnv(1, 1, seconds=2.0)
    rendered = SoccerParallelEnv(1, 1, seconds=2.0, render_mode="rgb_array")
    plain.reset(seed=7)
    rendered.reset(seed=7)
    for k in range(4):
        rendered.render()
        actions = {"home0": MENU.index("shoot Aim"), "away0": (k * 3) % len(MENU)}
        a, b = plain.step(actions)[0], rendered.step(actions)[0]
        for agent in a:
            np.testing.assert_array_equal(a[agent], b[agent])
    rendered.reset(seed=8)  # a new match, a new model: the renderer follows it
    assert rendered.render().shape == (480, 640, 3)
    rendered.close()


def test_render_modes():
    assert SoccerParallelEnv(1, 1).render() is None  # render_mode None: nothing
    with pytest.raises(ValueError, match="render_mode must be one of"):
        SoccerParallelEnv(1, 1, render_mode="ascii")
    with pytest.raises(RuntimeError, match="call reset"):
        SoccerParallelEnv(1, 1, render_mode="rgb_array").render()
