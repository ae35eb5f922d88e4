"""Motion control: trapezoid timing, limits, the diff robot's sideways target."""

from __future__ import annotations

import math

import numpy as np
import pytest

from keepout.control.drive import drive_around
from keepout.control.motion import (
    MotionConfig,
    MotionController,
    MotionLimits,
    body_velocity,
    drive_wheels,
    turn_goal,
)
from keepout.control.response import ResponseModel
from keepout.sim.robots import robot_kind


def test_omni_one_metre_near_time_optimal_no_overshoot_within_limits():
    kind = robot_kind("omni")
    result = drive_around(
        "omni",
        start=(0.0, 0.0, 0.0),
        target=(1.0, 0.0),
        parked=(-1.0, -0.8, 0.0),
        duration=2.5,
        tolerance=0.02,
    )
    a, v = kind.rated_acceleration, kind.rated_speed
    distance = 1.0
    if distance < v * v / a:
        optimal = 2 * math.sqrt(distance / a)
    else:
        optimal = distance / v + v / a
    assert result.arrival_time <= 1.15 * optimal
    assert result.overshoot < 0.02
    assert result.arrival_error < 0.01
    assert result.max_speed <= 1.05 * kind.rated_speed
    assert result.max_wheel <= kind.max_wheel_speed + 1e-9


def test_diff_reaches_a_target_to_its_side():
    result = drive_around(
        "diff", start=(0.0, 0.0, 0.0), target=(0.0, 0.5), parked=(-1.0, -0.8, 0.0), duration=4.0
    )
    assert result.arrival_error < 0.03 and not np.isnan(result.arrival_time)


@pytest.mark.parametrize("kind_name", ["omni", "diff"])
def test_commands_respect_limits_on_an_ideal_robot(kind_name):
    """Closed loop on the response model alone: the commanded velocity never exceeds the
    rated speed, changes by at most the rated acceleration a frame, and ends at the target."""
    kind = robot_kind(kind_name)
    limits = MotionLimits.of(kind)
    dt = 1 / 30
    control = MotionController(limits, MotionConfig(lookahead=dt))
    model = ResponseModel.of(kind)
    state = np.zeros(6)
    target = np.array([0.8, 0.3])
    previous = np.zeros(2)
    for f in range(150):
        body = control.command(state, target)
        c, s = math.cos(state[2]), math.sin(state[2])
        v_field = np.array([c * body[0] - s * body[1], s * body[0] + c * body[1]])
        assert np.hypot(*v_field) <= limits.speed + 1e-9
        assert abs(body[2]) <= limits.angular_speed + 1e-9
        if kind.holonomic:
            # the trapezoid's per-axis bound recombined: within 1% of the rated value
            assert np.hypot(*(v_field - previous)) <= limits.acceleration * dt * 1.01 + 1e-9
        else:
            assert abs(body[1]) == 0.0
        previous = v_field
        state = model.replay(state, f * dt, (f + 1) * dt, np.array([f * dt]), body[None])
    assert np.hypot(*(state[:2] - target)) < 0.02


def test_bad_input():
    control = MotionController(MotionLimits.of(robot_kind("omni")))
    with pytest.raises(ValueError, match="finite"):
        control.command(np.array([np.nan, 0, 0, 0, 0, 0]), np.array([1.0, 0.0]))
    with pytest.raises(ValueError, match="finite"):
        control.command(np.zeros(6), np.array([np.inf, 0.0]))
    with pytest.raises(ValueError):
        MotionLimits(
            speed=0.0, acceleration=1, angular_speed=1, angular_acceleration=1, holonomic=True
        )


def test_the_same_state_gives_the_same_command():
    """Each frame is solved afresh: asking twice from the same state (a robot whose estimate
    did not change) must not step along the previous solve."""
    control = MotionController(MotionLimits.of(robot_kind("omni")))
    state = np.array([0.2, -0.1, 0.3, 0.4, 0.0, 0.5])
    first = control.command(state, np.array([1.0, 0.5]), heading=1.0)
    np.testing.assert_array_equal(control.command(state, np.array([1.0, 0.5]), heading=1.0),
                                  first)
    with pytest.raises(ValueError, match="lookahead"):
        MotionConfig(lookahead=0.0)


def test_compiled_wheel_map_matches_the_robot_kinds_maps():
    """``drive_wheels`` is ``saturate(body_to_wheels(v))`` and the body velocity those
    wheels produce, for both kinds, under and over the motor limit."""
    rng = np.random.default_rng(3)
    for name in ("omni", "diff"):
        kind = robot_kind(name)
        for body in rng.normal(scale=3.0, size=(50, 3)):
            wheels, executed = np.empty(kind.n_wheels), np.empty(3)
            drive_wheels(body, np.ascontiguousarray(kind.wheel_matrix),
                         np.ascontiguousarray(kind.wheel_pinv), kind.max_wheel_speed,
                         wheels, executed)
            expected = kind.saturate(kind.body_to_wheels(body))
            np.testing.assert_allclose(wheels, expected, atol=1e-12)
            np.testing.assert_allclose(executed, kind.wheels_to_body(expected), atol=1e-12)


# -- the diff robot's path following (issue 13): each rule below was missing before -------

def _diff_controller() -> MotionController:
    return MotionController(MotionLimits.of(robot_kind("diff")), MotionConfig(lookahead=0.04))


def test_a_moving_diff_robot_turns_toward_its_waypoint_not_along_its_velocity():
    """Driving east at 1.2 m/s with its waypoint 1 m away at 50 degrees, a diff robot must
    turn toward the waypoint at once. Aiming along the velocity the trapezoid asks for one
    lookahead on (mostly the velocity it has) turned it at under 1 rad/s, so its heading
    lagged the way to go and it ran wide into walls and parked robots."""
    control = _diff_controller()
    bearing = math.radians(50)
    gx, gy = math.cos(bearing), math.sin(bearing)
    fx, fy = control._field_velocity(0.0, 0.0, 1.2, 0.0, gx, gy, 0.0, 0.0)
    aim = turn_goal(0.0, 0.0, 0.0, gx, gy, fx, fy, math.nan, True, control.limit_numbers,
                    control.setting_numbers)
    assert aim == pytest.approx(bearing, abs=1e-9)
    body = control.command(np.array([0.0, 0.0, 0.0, 1.2, 0.0, 0.0]), np.array([gx, gy]))
    assert body[2] == pytest.approx(robot_kind("diff").rated_angular_acceleration * 0.04)


@pytest.mark.parametrize("off_degrees", [15, 30, 45, 60, 80, 100, 150])
def test_a_diff_robot_asked_to_move_off_its_heading_slides_no_more_than_its_turn_drift(
        off_degrees):
    """Asked for 1 m/s ``off`` its heading (starting, escaping, crawling round a robot), a
    diff robot slides across the wanted direction at forward * sin(off) until it has turned;
    over the time that turn takes at the rated angular acceleration the slide must stay
    within ``turn_drift``: it slows, turns, then drives (backwards past 90 degrees). Before,
    it drove at the projection of the wanted velocity up to 60 degrees off."""
    control = _diff_controller()
    kind = robot_kind("diff")
    off = math.radians(off_degrees)
    body = np.empty(3)
    body_velocity(off, 1.0, 0.0, 0.0, control.limit_numbers, control.setting_numbers, body)
    turned = min(off, math.pi - off)
    turn_time = math.sqrt(2 * turned / kind.rated_angular_acceleration)
    slide = abs(body[0]) * math.sin(turned) * turn_time / 2
    assert slide <= control.config.turn_drift * (1 + 1e-9)
    assert body[0] * math.cos(off) > 0  # it still drives the right way, only slower
    assert body[1] == 0.0


def test_a_diff_robot_is_not_asked_to_pass_a_near_waypoint_faster_than_it_can_reach():
    """A waypoint 2 cm away to be passed at 0.7 m/s, from rest: the time-optimal profile
    reaches that by backing off first for a run-up, so the robot drove away from its way --
    into the obstacle it was escaping. It must head for the waypoint."""
    control = _diff_controller()
    state = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    body = control.command(state, np.array([0.02, 0.0]), target_velocity=np.array([0.7, 0.0]),
                           final=False)
    assert body[0] > 0


def test_a_diff_robot_plans_to_stop_at_the_braking_it_achieves():
    """At 1 m/s, 0.3 m short of a target, a profile at the full rated 2 m/s^2 would still
    cruise (it stops in 0.25 m) but the re-planned loop brakes at about 1.6 m/s^2, needing
    0.31 m: the diff robot must already be braking, or it overshoots -- into a wall when
    the target is near one."""
    control = _diff_controller()
    state = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    body = control.command(state, np.array([0.3, 0.0]))
    assert body[0] < 1.0
