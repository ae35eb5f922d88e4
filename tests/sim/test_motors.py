"""The robots' drive does not depend on which way they face, and saturates as one vector.

Issue 13: under ``implicitfast`` a diff robot facing 45 degrees accelerated at half its rate
(item 1); an omni robot stepped to a reachable set-point at the wheel speed limit turned by
up to 110 degrees, its wheels' servos saturating one by one (item 5).
"""

from __future__ import annotations

import numpy as np
import pytest

from keepout.sim import World, WorldConfig
from keepout.sim.robots import ROBOT_KINDS, world_to_body

QUIET = WorldConfig(
    position_noise=0.0, angle_noise=0.0, observation_latency=0.0, command_latency=0.0
)
HEADINGS = np.deg2rad(np.arange(0.0, 360.0, 15.0))


def drive(world: World, heading: float, plan: list[tuple[np.ndarray, float]],
          start: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Run ``plan`` (wheel speeds, seconds) from rest at ``start`` facing ``heading``; each
    frame's true [x, y, theta, vx, vy, omega] relative to the start, in its frame."""
    world.reset(poses={"r": (*start, heading)})
    rows = []
    for wheels, seconds in plan:
        world.send({"r": wheels})
        for _ in range(round(seconds / world.frame_dt)):
            world.step_frame()
            pose, velocity = world.true_pose("r"), world.true_velocity("r")
            rows.append([*world_to_body(pose[:2] - start, heading), pose[2] - heading,
                         *world_to_body(velocity[:2], heading), velocity[2]])
    out = np.array(rows)
    out[:, 2] = np.angle(np.exp(1j * out[:, 2]))
    return out


@pytest.mark.parametrize("kind_name", ROBOT_KINDS)
def test_acceleration_braking_and_turning_are_the_same_at_every_heading(kind_name):
    """Accelerate straight, turn on an arc, brake, spin on the spot: seen from where the
    robot started, the motion is the same whichever way it faced on the field."""
    world = World([("r", kind_name)], QUIET, ball=False)
    kind = world.kind("r")
    wheels = kind.body_to_wheels
    plan = [
        (wheels([kind.rated_speed, 0.0, 0.0]), 0.3),  # from rest, torque-limited
        (wheels([0.6, 0.0, 2.0]), 0.3),  # an arc
        (np.zeros(kind.n_wheels), 0.3),  # braking to rest
        (wheels([0.0, 0.0, kind.rated_angular_speed]), 0.2),  # spinning up on the spot
    ]
    runs = np.array([drive(world, heading, plan) for heading in HEADINGS])
    spread = runs.max(axis=0) - runs.min(axis=0)
    assert spread[:, :2].max() < 1e-3  # m
    assert spread[:, 2].max() < np.deg2rad(0.1)
    assert spread[:, 3:5].max() < 0.01  # m/s
    assert spread[:, 5].max() < 0.05  # rad/s
    # and what every heading shares is the rated drive: the first 0.2 s of the step reach the
    # rated acceleration, braking from the arc stops the robot
    frames = round(0.2 / world.frame_dt)
    assert runs[:, frames - 1, 3].min() / 0.2 >= kind.rated_acceleration
    assert np.abs(runs[:, 3 * round(0.3 / world.frame_dt) - 1, 3:5]).max() < 0.02


@pytest.mark.parametrize("kind_name", ROBOT_KINDS)
def test_a_straight_line_at_full_speed_stays_straight(kind_name):
    """A step from rest to a set-point at the wheel speed limit, in every direction the
    robot can drive: it goes straight, without turning, and reaches the set-point."""
    world = World([("r", kind_name)], QUIET, ball=False)
    kind = world.kind("r")
    angles = np.deg2rad(np.arange(0.0, 360.0, 20.0)) if kind.holonomic else np.array([0, np.pi])
    for angle in angles:
        direction = np.array([np.cos(angle), np.sin(angle)])
        wheels = kind.saturate(kind.body_to_wheels([*(10.0 * direction), 0.0]))
        assert np.max(np.abs(wheels)) == pytest.approx(kind.max_wheel_speed)
        target = kind.wheels_to_body(wheels)
        heading = 0.3
        start = -0.6 * np.array([np.cos(heading + angle), np.sin(heading + angle)])
        run = drive(world, heading, [(wheels, 0.8)], start)  # to 0.3 m short of a wall
        across = run[:, :2] @ np.array([-direction[1], direction[0]])
        assert np.abs(run[:, 2]).max() < np.deg2rad(0.5), np.rad2deg(angle)
        assert np.abs(across).max() < 0.005, np.rad2deg(angle)  # m off the line
        np.testing.assert_allclose(run[-1, 3:5], target[:2], atol=0.02)


def test_wheel_speeds_beyond_the_limit_are_scaled_as_a_whole():
    """A command beyond the motors' speed limit keeps the body velocity's direction and turn
    rate (so its path's curvature); clipping wheels one by one would not."""
    world = World([("r", "diff")], QUIET, ball=False)
    kind = world.kind("r")
    requested = np.array([2.0, 0.0, 4.0])  # 1.33x the wheels' limit, curvature 2 /m
    run = drive(world, 0.0, [(kind.body_to_wheels(requested), 1.2)])
    executed = world.wheel_commands("r")
    assert np.max(np.abs(executed)) == pytest.approx(kind.max_wheel_speed)
    body = kind.wheels_to_body(executed)
    assert body[2] / body[0] == pytest.approx(requested[2] / requested[0])
    speed = np.hypot(run[-1, 3], run[-1, 4])
    assert run[-1, 5] / speed == pytest.approx(2.0, rel=0.02)  # the curvature asked for, 2 /m


def test_the_world_command_line_drives_straight_at_full_speed(capsys):
    """``keepout world --wheels`` reaches the world through the same firmware."""
    from keepout.cli import main

    assert main(["world", "--seconds", "0.8", "--robot", "a:omni", "--no-ball", "--latency",
                 "0", "--noise", "0", "--wheels", "a=-80,40,40"]) == 0
    out = capsys.readouterr().out
    heading = float(out.split("θ=")[1].split("°")[0])
    assert abs(heading - 180.0) < 0.5 or abs(heading + 180.0) < 0.5  # it started facing pi

