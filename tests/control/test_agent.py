"""The agent loop in the MuJoCo world, with camera noise and 100 ms latency."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.control.agent import Agent
from keepout.control.drive import drive_around
from keepout.sim import World, WorldConfig


@pytest.mark.parametrize("kind", ["omni", "diff"])
def test_drives_two_metres_around_a_parked_robot(kind):
    result = drive_around(
        kind, start=(-1.0, 0.0, 0.0), target=(1.0, 0.0), parked=(0.0, 0.0, 0.0), duration=6.0
    )
    assert result.reached
    assert result.arrival_error < 0.03
    assert not result.touched and result.min_clearance > 0.0


def test_same_seed_same_run():
    runs = [drive_around("omni", seed=4, duration=1.5) for _ in range(2)]
    assert runs[0].arrival_error == runs[1].arrival_error
    assert runs[0].min_clearance == runs[1].min_clearance


def _world(drop: float = 0.0):
    cfg = WorldConfig(drop_probability=drop)
    poses = {"a": (-1.0, 0.3, 0.0), "b": (1.0, -0.3, np.pi)}
    world = World([("a", "omni"), ("b", "diff")], config=cfg, ball=False, seed=2, poses=poses)
    return world, world.reset(poses=poses), cfg


def test_two_agents_swap_sides_through_dropped_frames():
    world, observations, cfg = _world(drop=0.2)
    agents = {
        n: Agent(n, world.kind(n), cfg, world.field, np.random.default_rng(i))
        for i, n in enumerate(world.robot_names)
    }
    agents["a"].set_target((1.0, 0.3))
    agents["b"].set_target((-1.0, -0.3))
    for _ in range(int(6.0 / world.frame_dt)):
        commands = {n: a.step(observations, world.time) for n, a in agents.items()}
        observations = world.step_frame(commands)
        assert frozenset(("a", "b")) not in world.contacts()
    assert np.hypot(*(world.true_pose("a")[:2] - (1.0, 0.3))) < 0.05
    assert np.hypot(*(world.true_pose("b")[:2] - (-1.0, -0.3))) < 0.05
    # the views are exposed: own prediction, opponent latent estimate, plan and tree
    a = agents["a"]
    assert a.predicted is not None and a.plan is not None
    assert a.tracker.estimate("b").state.shape == (6,)
    assert a.estimate("b").time <= world.time


def test_before_any_observation_it_sends_zero():
    world, observations, cfg = _world()
    agent = Agent("a", world.kind("a"), cfg, world.field, 0)
    agent.set_target((0.5, 0.5))
    np.testing.assert_array_equal(agent.step(observations, world.time), np.zeros(3))


def test_bad_input():
    world, _, cfg = _world()
    agent = Agent("a", world.kind("a"), cfg, world.field, 0)
    with pytest.raises(ValueError, match="outside the field"):
        agent.set_target((3.0, 0.0))
    with pytest.raises(ValueError, match="finite"):
        agent.set_target((np.nan, 0.0))
    with pytest.raises(ValueError, match="finite"):
        agent.set_obstacles([[0.0, 0.0, np.nan]])
    with pytest.raises(ValueError, match="finite"):
        agent.step([], float("nan"))
    agent.set_target(None)
    assert agent.target is None
