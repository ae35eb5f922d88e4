"""The engine over team sizes, as dm_control's soccer tests are: 1 v 1 (keepout's), 2 v 1,
3 v 3 and 5 v 5 with the ball, omni and diff robots mixed. The compiled frames agree with a
frame-by-frame run through the oracles (filterpy's filters, ruckig's Python binding, the
controller's and navigator's Python methods); no robot passes through another or a wall;
every robot reaches a commanded pose in an open field and stops there."""

from __future__ import annotations

import math
from copy import deepcopy

import numpy as np
import pytest
from oracles import controller as oracle_controller

from keepout.engine import Engine, RobotController, controllers_for
from keepout.sim import World

TEAMS = [pytest.param(1, 1, False, id="1v1"), pytest.param(2, 1, True, id="2v1"),
         pytest.param(3, 3, True, id="3v3"), pytest.param(5, 5, True, id="5v5-ball")]
PENETRATION = 0.005  # m: what MuJoCo's soft contacts let two bodies overlap at most


def _world(home: int, away: int, ball: bool, seed: int = 3) -> World:
    robots = [(f"home{i}", "omni" if i % 2 == 0 else "diff") for i in range(home)]
    robots += [(f"away{i}", "diff" if i % 2 == 0 else "omni") for i in range(away)]
    return World(robots, ball=ball, seed=seed)


def _command(engine: Engine, rng: np.random.Generator, second: int) -> None:
    """Every robot to a random point, one robot in three holding a velocity instead in the
    second second."""
    limit_x, limit_y = engine.world.field.half_length - 0.3, engine.world.field.half_width - 0.3
    for i in range(len(engine.controllers)):
        if second == 1 and i % 3 == 2:
            engine.record.hold_velocity(i, *rng.uniform(-0.4, 0.4, 2), rng.uniform(-1, 1))
        else:
            engine.record.go_to(i, rng.uniform(-limit_x, limit_x), rng.uniform(-limit_y, limit_y))


def _rows(means: np.ndarray, n: int) -> np.ndarray:
    """A tracker's first ``n`` rows, zero-padded (its arrays grow as it sees robots)."""
    out = np.zeros((n, means.shape[1]))
    k = min(n, len(means))
    out[:k] = means[:k]
    return out.ravel()


def _run(home: int, away: int, ball: bool, compiled: bool, seconds: int = 3) -> tuple:
    world = _world(home, away, ball)
    engine = Engine(world, controllers_for(world, 11))
    engine._objects_only = not compiled  # the test hook: every frame through the objects
    rng = np.random.default_rng(5)
    poses, means, commands, balls = [], [], [], []
    n = len(world.robot_names)
    per_second = round(1 / world.frame_dt)
    for second in range(seconds):
        _command(engine, rng, second)
        for _ in range(per_second // 3):
            engine.sense()  # after it both paths have folded the same frames in
            poses.append(world.qpos.copy())
            means.append(np.concatenate([_rows(c.tracker.means, n) for c in engine.controllers]))
            commands.append(np.concatenate([c.command for c in engine.controllers]))
            balls.append(engine.ball_means.copy())
            engine.advance(3)
    return np.array(poses), np.array(means), np.array(commands), np.array(balls), engine


@pytest.mark.parametrize(("home", "away", "ball"), TEAMS)
def test_compiled_frames_play_the_frames_through_the_objects_bit_for_bit(home, away, ball):
    """Three seconds of many-frame compiled calls against every frame through the objects'
    methods (:meth:`RobotController.step`, :meth:`World.step_frame`, :meth:`Tracker.observe`),
    which the next test holds to the oracles."""
    compiled = _run(home, away, ball, compiled=True)
    objects = _run(home, away, ball, compiled=False)
    for name, got, expected in zip(("poses", "tracker means", "commands", "ball views"),
                                   compiled[:4], objects[:4], strict=True):
        assert np.array_equal(got, expected), (
            f"{name} differ by {np.abs(got - expected).max():.3g}")
    assert compiled[4]._compiled and not objects[4]._compiled
    assert not ball or compiled[4].ball_status[:, 1].all()  # every view has seen the ball


def _shadow(controller: RobotController) -> RobotController:
    """A copy of ``controller`` that runs the oracles: filterpy's filters, the navigator's and
    motion controller's Python methods, ruckig's Python binding."""
    controller._bundle = controller.tracker._bundle = None  # (compiled bundles do not copy)
    return oracle_controller.install(deepcopy(controller))


@pytest.mark.parametrize(("home", "away", "ball"), TEAMS)
def test_every_frame_through_the_objects_agrees_with_the_oracles(home, away, ball):
    """Two seconds frame by frame: before each robot's fold of each camera frame and before
    each robot's frame, a copy of it runs the oracles instead; the filters' means, the own
    prediction, the executed command and the wheel speeds agree to 1e-9. (Run on their
    own for seconds the two drift apart: a difference of 1e-15 flips one of ERRT's random
    choices sooner or later.)"""
    world = _world(home, away, ball)
    controllers = controllers_for(world, 11)
    rng = np.random.default_rng(5)
    names, observations = world.robot_names, []
    per_second = round(1 / world.frame_dt)
    engine = Engine(world, controllers)  # only to hand the commands to the controllers
    worst = 0.0
    for frame in range(2 * per_second):
        if frame % per_second == 0:
            _command(engine, rng, frame // per_second)
            engine.apply_record()
        for controller in controllers:
            for observation in observations:
                shadow = _shadow(controller)
                shadow.tracker.observe(observation)
                controller.tracker.observe(observation)
                worst = max(worst, np.abs(shadow.tracker.means - controller.tracker.means).max())
        commands = {}
        for controller in controllers:
            shadow = _shadow(controller)
            expected = shadow.step((), world.time)
            commands[controller.name] = got = controller.step((), world.time)
            worst = max(worst, np.abs(got - expected).max(),
                        np.abs(shadow.command - controller.command).max())
            if controller.predicted is not None:
                worst = max(worst, np.abs(shadow.predicted - controller.predicted).max())
        observations = world.step_frame(commands)
    assert all(c.tracker.layout(names) is not None for c in controllers)
    assert worst < 1e-9, f"the oracles differ by {worst:.3g}"


def _separations(world: World) -> tuple[float, float]:
    """The worst overlap of two robots and the worst reach of a robot past a wall, m."""
    poses = world.true_poses()
    radii = [world.kind(name).radius for name in world.robot_names]
    overlap = wall = -math.inf
    for i in range(len(poses)):
        for j in range(i + 1, len(poses)):
            gap = math.hypot(*(poses[i, :2] - poses[j, :2])) - radii[i] - radii[j]
            overlap = max(overlap, -gap)
        wall = max(wall, abs(poses[i, 0]) + radii[i] - world.field.half_length,
                   abs(poses[i, 1]) + radii[i] - world.field.half_width)
    return overlap, wall


@pytest.mark.parametrize(("home", "away", "ball"), TEAMS)
def test_robots_reach_commanded_poses_and_stop_without_passing_through_anything(
        home, away, ball):
    """Every robot to the point 1.0 m out from the centre on its own bearing (the start
    circle is 0.8 m), through the others; each stops within 3 cm of it, and at no frame do
    two robots overlap or a robot reach into a wall beyond the contacts' softness."""
    world = _world(home, away, ball, seed=8)
    engine = Engine(world, controllers_for(world, 2))
    n = len(world.robot_names)
    bearings = 2 * np.pi * np.arange(n) / n + np.pi / n  # between two start places
    targets = np.stack([0.95 * np.cos(bearings), 0.85 * np.sin(bearings)], axis=1)
    for i, (x, y) in enumerate(targets):
        engine.record.go_to(i, x, y)
    worst_overlap = worst_wall = -math.inf
    for _ in range(int(6 / world.frame_dt)):
        engine.sense()
        engine.advance(1)
        overlap, wall = _separations(world)
        worst_overlap, worst_wall = max(worst_overlap, overlap), max(worst_wall, wall)
    assert worst_overlap < PENETRATION, f"two robots overlapped by {worst_overlap:.4f} m"
    assert worst_wall < PENETRATION, f"a robot reached {worst_wall:.4f} m into a wall"
    errors = np.hypot(*(world.true_poses()[:, :2] - targets).T)
    assert errors.max() < 0.03, f"robots stopped {np.round(errors, 3).tolist()} m from targets"
    speeds = np.hypot(*world.true_velocities()[:, :2].T)
    assert speeds.max() < 0.02, f"robots still moving at {np.round(speeds, 3).tolist()} m/s"
