"""The agent loop in the MuJoCo world, with camera noise and 100 ms latency."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from oracles import controller as oracle_controller

from keepout.control.agent import Agent, UnreachableTargetWarning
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
    assert a.tracker.estimate("b").mean.shape == (6,)
    assert a.estimate("b").time <= world.time


def test_compiled_frame_matches_reference_frame():
    """The compiled frame and the object-by-object reference frame, fed the same camera
    frames, send the same wheel speeds and keep the same plans, waypoint caches and
    predictions -- an omni and a diff robot crossing each other, with an extra obstacle,
    targets (and headings) changed on the way, a blind spell long enough for the commands in
    flight to outgrow their buffers, and a spell with no target."""
    world, observations, cfg = _world(drop=0.1)
    pairs = {
        n: [Agent(n, world.kind(n), cfg, world.field, np.random.default_rng(i)),
            oracle_controller.install(  # the tracker stays compiled: its caches agree bitwise
                Agent(n, world.kind(n), cfg, world.field, np.random.default_rng(i)),
                tracker=False)]
        for i, n in enumerate(world.robot_names)
    }
    for agents in pairs.values():
        for agent in agents:
            agent.set_obstacles([[0.0, 0.4, 0.1]])
    targets = {"a": [(1.0, 0.3), (0.2, -0.5), None], "b": [(-1.0, -0.3), (0.0, 0.6), None]}
    trees = moved_goals = 0
    for frame in range(150):
        if frame % 50 == 0:
            for n, agents in pairs.items():
                for agent in agents:
                    heading = 0.5 if n == "a" else (-0.5 if frame == 50 else None)
                    agent.set_target(targets[n][frame // 50], heading=heading)
        seen = [] if 70 <= frame < 95 else observations  # frames 70-94: the camera is lost
        commands = {}
        for n, (fast, reference) in pairs.items():
            wheels = commands[n] = fast.step(seen, world.time)
            np.testing.assert_allclose(wheels, reference.step(seen, world.time),
                                       rtol=1e-9, atol=1e-9)
            if fast.predicted is None:
                assert reference.predicted is None
                continue
            np.testing.assert_allclose(fast.predicted, reference.predicted, atol=1e-12)
            if fast.plan is None:
                assert reference.plan is None
            else:
                np.testing.assert_allclose(fast.plan.path, reference.plan.path, atol=1e-12)
                assert fast.plan.straight == reference.plan.straight
                trees += not fast.plan.straight
            np.testing.assert_array_equal(fast.navigator.cache, reference.navigator.cache)
            np.testing.assert_array_equal(fast.navigator.goal_memory,
                                          reference.navigator.goal_memory)
            moved_goals += fast.navigator.goal_memory[0] > 0
        observations = world.step_frame(commands)
    assert trees > 5  # the comparison covered tree plans, not only straight lines
    assert moved_goals > 5  # and a target inside the extra obstacle, moved out of it
    assert len(pairs["a"][0].tracker.command_times) > 16  # the buffers grew on the way


# approach directions (deg) per kind: the diff robot only along the field's axes until it
# accelerates alike at every heading (issue 13, item 1)
APPROACHES = [("omni", bearing) for bearing in range(0, 360, 45)] + [
    ("diff", bearing) for bearing in range(0, 360, 45)]


@pytest.mark.parametrize("kind, bearing", APPROACHES)
def test_sent_into_a_parked_robot_it_stops_beside_it_without_touching(kind, bearing):
    """A target inside a parked robot (the centre, or off it by up to most of the grown
    radius): the robot approaches from ``bearing``, stops outside the robot and stays,
    never touching it, through camera noise and 100 ms latency."""
    rng = np.random.default_rng(bearing + len(kind))
    angle = np.radians(bearing)
    start = (0.8 * np.cos(angle), 0.8 * np.sin(angle), float(rng.uniform(-np.pi, np.pi)))
    offset = rng.uniform(0.0, 0.17) * np.array([np.cos(a := rng.uniform(-np.pi, np.pi)),
                                                np.sin(a)])
    poses = {"driver": start, "parked": (0.0, 0.0, 0.0)}
    cfg = WorldConfig()
    world = World([("driver", kind), ("parked", "omni")], config=cfg, ball=False,
                  seed=bearing, poses=poses)
    observations = world.reset(poses=poses)
    agent = Agent("driver", world.kind("driver"), cfg, world.field, np.random.default_rng(1))
    agent.set_target(offset)
    goals, positions = [], []
    for _ in range(int(5.0 / world.frame_dt)):
        wheels = agent.step(observations, world.time)
        observations = world.step_frame({"driver": wheels})
        assert frozenset(("driver", "parked")) not in world.contacts()
        goals.append(agent.plan.goal.copy() if agent.plan is not None else np.full(2, np.nan))
        positions.append(world.true_pose("driver")[:2])
    assert np.hypot(*world.true_pose("parked")[:2]) < 1e-3  # never pushed
    # the last two seconds: the goal stayed put, give or take the odd renewal of a
    # centimetre or two, and the robot stayed at it (a diff robot, which cannot strafe,
    # creeps the last centimetres in line)
    last, stay = np.array(goals[-60:]), np.array(positions[-60:])
    assert np.hypot(*(last - last[-1]).T).max() < 0.03
    assert np.hypot(*(stay - stay[-1]).T).max() < 0.03
    assert np.hypot(*(stay[-1] - last[-1])) < 0.05


@pytest.mark.parametrize("kind", ["omni", "diff"])
def test_a_target_the_body_cannot_reach_is_clamped_with_a_warning_and_reached(kind):
    """Targets nearer a wall than the robot's radius (against a wall, in a corner) are
    clamped to the nearest point its centre can reach, with a warning naming them; the
    robot then arrives there. Reachable targets are taken as they are, silently."""
    world, _, cfg = _world()
    name = {"omni": "a", "diff": "b"}[kind]  # _world's robots
    agent = Agent(name, world.kind(name), cfg, world.field, 0)
    field, radius = world.field, agent.kind.radius
    reach_x = field.half_length - radius - agent.navigator.config.wall_clearance
    reach_y = field.half_width - radius - agent.navigator.config.wall_clearance
    for target, clamped in [((1.4, 0.3), (reach_x, 0.3)), ((-0.2, -1.1), (-0.2, -reach_y)),
                            ((-1.38, 1.15), (-reach_x, reach_y))]:
        with pytest.warns(UnreachableTargetWarning, match=r"nearer a wall.*clamped to"):
            agent.set_target(target)
        np.testing.assert_allclose(agent.target, clamped, atol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        agent.set_target((reach_x, -reach_y))
    np.testing.assert_array_equal(agent.target, (reach_x, -reach_y))
    with pytest.warns(UnreachableTargetWarning):
        result = drive_around(kind, start=(0.2, 1.0, 0.0), target=(1.4, 1.15),
                              parked=(-0.5, -0.5, 0.0), duration=4.0)
    assert result.arrival_error < 0.03 and result.reached
    assert not result.touched


def test_aim_is_set_target_for_two_floats():
    """The engine's way in (``aim``, two floats read from the command record) checks and
    clamps as ``set_target`` does, and both warnings name their caller's line."""
    world, _, cfg = _world()
    agent = Agent("a", world.kind("a"), cfg, world.field, 0)
    for call in (lambda: agent.set_target((1.4, 0.3)), lambda: agent.aim(1.4, 0.3)):
        with pytest.warns(UnreachableTargetWarning) as caught:
            call()
        assert caught[0].filename == __file__
        clamped = agent.target.copy()
    with pytest.warns(UnreachableTargetWarning):
        agent.set_target((1.4, 0.3))
    np.testing.assert_array_equal(agent.target, clamped)
    agent.aim(0.25, -0.5, 1.0)
    assert agent.target.tolist() == [0.25, -0.5] and agent.heading == 1.0
    for x in (1.5, math.nan, math.inf):
        with pytest.raises(ValueError, match="outside the field"):
            agent.aim(x, 0.0)


def test_a_reset_agent_behaves_as_a_new_one():
    """Reusing an agent across trials (as keepout does) gives exactly a new agent's run."""

    def run(agent, frames=60):
        world, observations, _ = _world()
        agent.set_target((0.9, 0.2))
        sent = []
        for _ in range(frames):
            wheels = agent.step(observations, world.time)
            sent.append(wheels)
            observations = world.step_frame({"a": wheels})
        return np.array(sent), agent.navigator.cache

    world, _, cfg = _world()
    used = Agent("a", world.kind("a"), cfg, world.field, np.random.default_rng(8))
    used.set_obstacles([[0.2, 0.2, 0.1]])
    run(used)
    used.reset(np.random.default_rng(3))
    fresh = Agent("a", world.kind("a"), cfg, world.field, np.random.default_rng(3))
    (sent_used, cache_used), (sent_fresh, cache_fresh) = run(used), run(fresh)
    np.testing.assert_array_equal(sent_used, sent_fresh)
    np.testing.assert_array_equal(cache_used, cache_fresh)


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
