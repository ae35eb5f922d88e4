"""Soccer for learners (issue 20, item 8): the PettingZoo env, and GraWoLF against a script."""

import numpy as np
from occlusion import hide_from_camera
from pettingzoo.test import parallel_api_test

from keepout.learning.grawolf import GraWoLF, keepout_config
from keepout.learning.tiles import TileCoder, TilingGroup
from keepout.soccer.env import MENU, SoccerParallelEnv


def test_parallel_api():
    env = SoccerParallelEnv(1, 1, seconds=2.0)
    parallel_api_test(env, num_cycles=4)


def test_direct_actions_write_the_record():
    env = SoccerParallelEnv(1, 1, seconds=2.0, action_mode="direct")
    obs, _ = env.reset(seed=1)
    assert env.observation_space("home0").contains(obs["home0"])
    for _ in range(5):
        obs, *_ = env.step({"home0": np.array([-0.5, 0.3, 0.0, 0.0, 0.0], dtype=np.float32),
                            "away0": np.array([0.5, 0.0, 0.0, 0.0, 1.0], dtype=np.float32)})
    record = env.match.engine.record.array
    assert record["x"][0] == -0.5 and record["x"][1] == -0.5  # away's frame mirrored
    assert record["dribble"][1] == 1.0


def test_same_seed_same_episode():
    def run():
        env = SoccerParallelEnv(1, 1, seconds=2.0)
        obs, _ = env.reset(seed=4)
        for _ in range(4):
            obs, *_ = env.step({"home0": 1, "away0": 6})
        return obs["home0"]

    assert np.array_equal(run(), run())


def test_a_grawolf_team_plays_a_scripted_one():
    env = SoccerParallelEnv(2, 2, seconds=3.0)
    coder = TileCoder([TilingGroup((6, 7), (0.4, 0.4), 4), TilingGroup((0, 1), (0.5, 0.5), 4)],
                      4096)
    learners = {a: GraWoLF(keepout_config(4096)) for a in ("home0", "home1")}
    rng = np.random.default_rng(0)
    obs, _ = env.reset(seed=0)
    for learner in learners.values():
        learner.begin_episode()
    scripted = {"away0": MENU.index("goalie"), "away1": MENU.index("shoot Aim")}
    steps = 0
    while env.agents:
        actions = dict(scripted)
        for agent, learner in learners.items():
            tiles = coder.tiles(obs[agent][:8].astype(float))  # own and ball position
            features = (tiles[None, :] * len(MENU) + np.arange(len(MENU))[:, None]) % 4096
            actions[agent] = learner.act(features, rng)
        obs, rewards, terminated, truncated, _ = env.step(actions)
        done = any(terminated.values()) or any(truncated.values())
        for agent, learner in learners.items():
            learner.observe(rewards[agent], 0.1, done=done)
        steps += 1
    assert 3 <= steps <= 31
    assert all(learner.stats().updates > 0 for learner in learners.values())


def test_each_robot_keeps_its_observation_slot_while_another_is_not_seen():
    """A robot its tracker has not seen reads (0, 0, presence 0) in its own slot, and the
    others stay in theirs (the view's fixed robot axis), no NaN leaking through."""
    from keepout.soccer.match import Match

    env = SoccerParallelEnv(2, 2, seconds=5.0)
    env.reset(seed=3)
    match = env.match = Match(["stop"] * 2, ["stop"] * 2, seed=3, seconds=5.0,
                              decision_frames=env.decision_frames)
    world = match.world
    hide_from_camera(world, "away0")
    while world.time < 1.0:
        match.step()
    obs = env._observe()["home0"]
    assert np.isfinite(obs).all()
    n = env.preset.robots_per_side  # slots: n - 1 teammates, then n opponents
    opponents = obs[10 + 3 * (n - 1):].reshape(n, 3)
    assert opponents[0].tolist() == [0.0, 0.0, 0.0]
    assert opponents[1, 2] == 1.0
    np.testing.assert_allclose(opponents[1, :2], world.true_pose("away1")[:2], atol=0.02)
