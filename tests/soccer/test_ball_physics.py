"""The ball, the kicker and the dribbler in MuJoCo (issue 20, item 1), on the real physics."""

import math

import numpy as np
import pytest

from keepout.sim.ball_handling import BallHandling
from keepout.soccer.world import SoccerWorld

FRONT = 0.09 + 0.0215 + 0.002  # robot radius + ball radius + a hair: the ball at the front


def world_with(pose=(0.0, 0.0, 0.0), ball=None, seed=0, **kw):
    """One omni robot (home0) and the ball, placed by hand, on the 2002 field."""
    if ball is None:
        ball = (pose[0] + FRONT * math.cos(pose[2]), pose[1] + FRONT * math.sin(pose[2]))
    return SoccerWorld(["omni"], poses={"home0": pose}, ball_position=ball, seed=seed, **kw)


def body_wheels(world, vx, vy, omega):
    """Wheel speeds for a body-frame velocity (m/s, rad/s)."""
    return world.kind("home0").wheel_matrix @ np.array([vx, vy, omega])


def set_ball_velocity(world, vx, vy, rolling):
    q = world._ball_qvel
    world.data.qvel[q: q + 6] = 0.0
    world.data.qvel[q], world.data.qvel[q + 1] = vx, vy
    if rolling:  # spin that matches rolling: omega = z x v / r
        world.data.qvel[q + 3], world.data.qvel[q + 4] = -vy / 0.0215, vx / 0.0215


def ball_speed(world):
    return float(np.hypot(*world.true_ball_velocity()))


def test_rolling_deceleration_is_a_few_tenths():
    world = world_with(pose=(1.2, 1.0, 0.0), ball=(-1.0, 0.0))
    set_ball_velocity(world, 1.5, 0.0, rolling=True)
    world.advance(60)
    v0 = ball_speed(world)
    world.advance(600)  # 1 s
    decel = v0 - ball_speed(world)
    assert 0.2 < decel < 0.6, decel


def test_a_ball_launched_without_spin_slides_then_rolls():
    world = world_with(pose=(1.2, 1.0, 0.0), ball=(-1.2, 0.0))
    set_ball_velocity(world, 3.0, 0.0, rolling=False)
    world.advance(12)  # 20 ms of sliding: friction mu g, several m/s^2
    sliding = (3.0 - ball_speed(world)) / 0.02
    world.advance(300)  # rolling by now, at about 5/7 of the speed
    rolling_speed = ball_speed(world)
    assert sliding > 2.0, sliding
    assert 0.6 * 3.0 < rolling_speed < 0.75 * 3.0, rolling_speed


def test_the_ball_rebounds_off_a_wall():
    world = world_with(pose=(1.2, -1.0, 0.0), ball=(0.0, 0.8))
    set_ball_velocity(world, 0.0, 2.0, rolling=True)
    for _ in range(60):  # up to 0.5 s (it reaches the north wall, 0.33 m away, in 0.2 s)
        world.advance(5)
        if world.true_ball_velocity()[1] < 0:
            break
    world.advance(10)
    vy = world.true_ball_velocity()[1]
    assert vy < -0.3, vy  # it came back...
    assert abs(vy) < 2.0  # ...losing some speed
    assert world.true_ball()[1] < world.preset.half_width


@pytest.mark.parametrize("speed", [1.0, 3.0, 5.0])
def test_a_kick_reaches_its_commanded_speed(speed):
    world = world_with()
    world.record.kick(0, speed)
    for _ in range(20):
        world.advance(1)
        if world.kicks[0]:
            break
    assert world.kicks[0] == 1
    assert world.record.array["kick_speed"][0] == 0.0  # one shot
    assert abs(ball_speed(world) - speed) <= 0.05 * speed
    direction = math.atan2(*world.true_ball_velocity()[::-1])
    assert abs(direction) < math.radians(10)  # along the heading, give or take the error


def test_kick_direction_error_is_random_and_seeded():
    def directions(seed):
        out = []
        for trial in range(12):
            world = world_with(seed=seed * 100 + trial)
            world.record.kick(0, 2.0)
            world.advance(3)
            out.append(math.atan2(*world.true_ball_velocity()[::-1]))
        return np.array(out)

    first, again = directions(1), directions(1)
    assert np.array_equal(first, again)  # same seed, same kicks
    spread = float(np.std(first))
    assert math.radians(0.5) < spread < math.radians(5), math.degrees(spread)


def test_no_kick_without_the_ball_at_the_kicker():
    world = world_with(ball=(0.5, 0.3))
    world.record.kick(0, 4.0)
    world.advance(60)
    assert world.kicks[0] == 0 and ball_speed(world) < 1e-3
    assert world.record.array["kick_speed"][0] == 4.0  # still asked


def test_a_kick_above_the_limit_is_refused():
    world = world_with()
    world.record.kick(0, 7.0)
    with pytest.raises(ValueError, match="kick speed 7.0 m/s of 'home0'"):
        world.advance(1)
    with pytest.raises(ValueError, match="6.5"):
        BallHandling(kick_limit=8.0)


def drive(world, frames, vx, omega):
    """Hold a body velocity for some frames (commands land after the latency)."""
    for _ in range(frames):
        world.step_frame({"home0": body_wheels(world, vx, 0.0, omega)})


def ball_at_front(world):
    x, y, theta = world.true_pose("home0")
    bx, by = world.true_ball()
    along = (bx - x) * math.cos(theta) + (by - y) * math.sin(theta)
    across = -(bx - x) * math.sin(theta) + (by - y) * math.cos(theta)
    return along < 0.09 + 0.0215 + 0.025 and abs(across) < 0.035 and along > 0


def test_a_dribbling_robot_keeps_the_ball_through_a_slow_90_degree_turn():
    world = world_with(pose=(-0.5, 0.0, 0.0))
    world.record.dribble(0, 1.0)
    drive(world, 10, 0.0, 0.0)
    drive(world, 36, 0.0, 1.5)  # 1.2 s at 1.5 rad/s: about 90 degrees after the latency
    drive(world, 15, 0.0, 0.0)
    assert math.degrees(world.true_pose("home0")[2]) > 70
    assert ball_at_front(world)


def test_without_the_dribbler_the_same_turn_loses_the_ball():
    world = world_with(pose=(-0.5, 0.0, 0.0))
    drive(world, 10, 0.0, 0.0)
    drive(world, 36, 0.0, 1.5)
    drive(world, 15, 0.0, 0.0)
    assert not ball_at_front(world)


def test_a_dribbling_robot_loses_the_ball_in_a_hard_stop():
    world = world_with(pose=(-1.0, 0.0, 0.0))
    world.record.dribble(0, 1.0)
    for k in range(30):  # ramp to 1.2 m/s over a second, carrying the ball
        drive(world, 1, 1.2 * (k + 1) / 30, 0.0)
    drive(world, 10, 1.2, 0.0)
    assert ball_at_front(world)
    drive(world, 20, 0.0, 0.0)  # stop at once: the motors brake at their limit
    assert not ball_at_front(world)
    assert world.true_ball()[0] > world.true_pose("home0")[0] + 0.2  # rolled on ahead


def test_a_gentle_stop_keeps_the_ball():
    world = world_with(pose=(-1.0, 0.0, 0.0))
    world.record.dribble(0, 1.0)
    for k in range(30):
        drive(world, 1, 0.6 * (k + 1) / 30, 0.0)
    for k in range(30):
        drive(world, 1, 0.6 * (29 - k) / 30, 0.0)
    drive(world, 10, 0.0, 0.0)
    assert ball_at_front(world)


def test_a_diff_robot_kicks_along_its_heading_too():
    theta = 0.5
    ball = (FRONT * math.cos(theta), FRONT * math.sin(theta))
    world = SoccerWorld(["diff"], poses={"home0": (0.0, 0.0, theta)}, ball_position=ball)
    world.record.kick(0, 3.0)
    for _ in range(20):
        world.advance(1)
        if world.kicks[0]:
            break
    assert world.kicks[0] == 1 and abs(ball_speed(world) - 3.0) <= 0.15
    direction = math.atan2(*world.true_ball_velocity()[::-1])
    assert abs(direction - theta) < math.radians(10)
