"""The rest of Table 7.1 (issue 20): each tactic in one seeded MuJoCo scenario, judged on
the true state (it ends where it should, it keeps or sends the ball where it should)."""

import math

import numpy as np
import pytest

from keepout.soccer.match import Match
from keepout.soccer.tactics import TOUCH, Status


def _play(home, away=(), *, poses, ball, seconds=6.0, seed=0, until_success=True):
    match = Match(list(home), list(away), seed=seed, poses=poses, ball=ball, seconds=seconds)
    if until_success:
        match.play(stop_when=lambda m: m.statuses[0] is Status.SUCCEEDED)
    else:
        match.play()
    return match


def _xy(match, name="home0"):
    return match.world.true_pose(name)[:2]


def _held(match, name="home0"):
    """The ball at the robot's front (true state)."""
    x, y, theta = match.world.true_pose(name)
    rel = match.world.true_ball() - np.array([x, y])
    along = rel[0] * math.cos(theta) + rel[1] * math.sin(theta)
    return abs(along - TOUCH) < 0.04 and float(np.hypot(*rel)) < TOUCH + 0.05


def test_dribble_to_position_carries_the_ball_there_and_turns():
    match = _play(["dribble_to_position {300 -200} 1.5708"],
                  poses={"home0": (-0.6, 0.3, 0.0)}, ball=(-0.35, 0.3))
    assert match.statuses[0] is Status.SUCCEEDED, match.world.time
    assert float(np.hypot(*(_xy(match) - (0.3, -0.2)))) < 0.1
    assert abs(math.remainder(match.world.true_pose("home0")[2] - math.pi / 2, 2 * math.pi)) < 0.25
    assert _held(match)


def test_dribble_to_region_ends_with_the_ball_in_the_region():
    match = _play(["dribble_to_region {R {600 -300} {600 300} 400}"],
                  poses={"home0": (-0.3, 0.2, 0.0)}, ball=(-0.05, 0.2))
    assert match.statuses[0] is Status.SUCCEEDED, match.world.time
    bx, by = match.world.true_ball()
    assert 0.4 - 0.03 <= bx <= 0.8 + 0.03 and -0.3 - 0.03 <= by <= 0.3 + 0.03
    assert _held(match)


def test_spin_to_region_turns_with_the_ball_and_sends_it_into_the_circle():
    match = _play(["spin_to_region {C {-600 600} 250}"], poses={"home0": (0.2, -0.2, 0.0)},
                  ball=(0.2 + TOUCH + 0.005, -0.2))
    assert match.statuses[0] is Status.SUCCEEDED and match.world.kicks[0] == 1
    match.play(stop_when=lambda m: float(np.hypot(*m.world.true_ball_velocity()[:2])) < 0.05)
    assert float(np.hypot(*(match.world.true_ball() - (-0.6, 0.6)))) < 0.4


def test_charge_ball_drives_the_ball_towards_their_goal():
    match = _play(["charge_ball"], poses={"home0": (-0.35, 0.2, 0.0)}, ball=(0.0, 0.0))
    assert match.statuses[0] is Status.SUCCEEDED
    start = match.world.time
    match.play(stop_when=lambda m: m.world.time > start + 0.6 or bool(m.result.goals))
    assert match.result.goals or match.world.true_ball()[0] > 0.8


@pytest.mark.parametrize(("tactic", "gap"), [("position_for_kick", 0.15),
                                             ("position_for_penalty", 0.25)])
def test_set_play_kickers_wait_behind_the_ball_without_touching_it(tactic, gap):
    ball = (0.5, 0.3) if tactic == "position_for_kick" else (0.95, 0.0)
    away = ["goalie"] if tactic == "position_for_penalty" else []
    poses = {"home0": (1.0, -0.5, math.pi), **({"away0": (1.28, 0.0, math.pi)} if away else {})}
    match = _play([tactic], away, poses=poses, ball=ball)
    assert match.statuses[0] is Status.SUCCEEDED, match.world.time
    b = match.world.true_ball()
    assert float(np.hypot(*(b - ball))) < 0.03  # the ball not touched
    x, y, theta = match.world.true_pose("home0")
    rel = b - (x, y)
    assert abs(float(np.hypot(*rel)) - (TOUCH + gap)) < 0.06
    assert abs(math.remainder(math.atan2(rel[1], rel[0]) - theta, 2 * math.pi)) < 0.25
    reach = b + (1.4 - b[0]) / math.cos(theta) * np.array([math.cos(theta), math.sin(theta)])
    assert abs(reach[1]) < 0.25  # facing into the goal mouth


def test_position_for_start_stays_in_our_half_outside_the_centre_circle():
    match = _play(["position_for_start {300 100} 0"], poses={"home0": (-0.8, -0.6, 0.0)},
                  ball=(0.0, 0.0))
    assert match.statuses[0] is Status.SUCCEEDED, match.world.time
    x, y = _xy(match)
    assert x < 0 and math.hypot(x, y) > 0.25 + 0.09


def test_position_for_loose_ball_waits_at_the_regions_point_nearest_the_ball():
    match = _play(["position_for_loose_ball {R {-800 -400} {-800 400} 300}"],
                  poses={"home0": (-0.2, -0.6, 0.0)}, ball=(0.5, 0.9))
    assert match.statuses[0] is Status.SUCCEEDED, match.world.time
    assert float(np.hypot(*(_xy(match) - (-0.65, 0.4)))) < 0.07


def test_position_for_deflection_faces_between_ball_and_goal():
    match = _play(["position_for_deflection {C {700 -400} 100}"],
                  poses={"home0": (0.0, 0.0, 0.0)}, ball=(-0.5, 0.5))
    assert match.statuses[0] is Status.SUCCEEDED, match.world.time
    x, y, theta = match.world.true_pose("home0")
    assert math.hypot(x - 0.7, y + 0.4) < 0.07
    to_ball = math.atan2(0.5 - y, -0.5 - x)
    to_goal = math.atan2(-y, 1.4 - x)
    between = to_ball + math.remainder(to_goal - to_ball, 2 * math.pi) / 2
    assert abs(math.remainder(theta - between, 2 * math.pi)) < 0.2


def test_receive_deflection_turns_a_pass_at_the_goal():
    # the pass comes in from the side (+y), the goal is ahead (+x): a one-touch deflection
    poses = {"home0": (0.7, 0.9, -math.pi / 2), "home1": (0.8, -0.2, 0.0)}
    match = Match(["pass 1", "receive_deflection"], [], seed=0, poses=poses,
                  ball=(0.7, 0.75), seconds=4.0)
    match.play(stop_when=lambda m: bool(m.result.goals))
    assert match.world.kicks[0] == 1 and match.world.kicks[1] == 1
    assert match.result.home == 1
