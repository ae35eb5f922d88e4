"""The compiled ``best_shot`` against the numpy version it replaced (tests/oracles)."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.soccer.field import field_preset
from keepout.soccer.shot import AIM_POINTS, shot_clearances
from keepout.soccer.tactics import BALL_RADIUS, ROBOT_RADIUS, RobotView, _dribble_point, best_shot
from tests.oracles.best_shot import numpy_best_shot, numpy_clearances
from tests.oracles.dribble_point import numpy_dribble_point


def _random_view(rng: np.random.Generator, preset: str) -> RobotView:
    """A view with the ball anywhere on the field and 0-5 opponents, some unseen (NaN), some
    on the ball, some behind it."""
    field = field_preset(preset)
    hl, hw = field.half_length, field.half_width
    ball = rng.uniform([-hl, -hw], [hl, hw])
    m = int(rng.integers(0, 6))
    opponents = rng.uniform([-hl, -hw], [hl, hw], size=(m, 2))
    near = rng.random(m) < 0.3  # crowd the ball: the arcsin's clip at 1 and the 1e-6 floor
    opponents[near] = ball + rng.normal(0.0, 0.1, size=(int(near.sum()), 2))
    if m and rng.random() < 0.1:
        opponents[0] = ball  # on the ball itself
    opponents[rng.random(m) < 0.2] = np.nan  # not seen yet
    pose = np.array([*(ball - [0.2, 0.0]), 0.0])
    return RobotView(pose, np.zeros(2), ball, np.zeros(2), np.full((1, 2), np.nan), opponents,
                     0, 0, field)


@pytest.mark.parametrize("preset", ["2002", "division_b"])
def test_the_kernel_gives_the_numpy_clearances_and_aim(preset):
    rng = np.random.default_rng(20)
    out = np.empty(AIM_POINTS)
    flips = 0
    for _ in range(3000):
        view = _random_view(rng, preset)
        ys, expected = numpy_clearances(view)
        aim = best_shot(view)
        if len(expected):
            shot_clearances(float(view.ball[0]), float(view.ball[1]), view.field.half_length,
                            view.field.goal_width / 2 - BALL_RADIUS - 0.03,
                            view.opponents, view.opponent_seen, ROBOT_RADIUS + BALL_RADIUS,
                            out)
            np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12)
            top = np.sort(expected)[-2:]
            if len(top) == 2 and top[1] - top[0] < 1e-12 and not top[1] == top[0]:
                flips += 1  # a near-tie the last ulp may decide: the aim is not compared
                continue
        np.testing.assert_array_equal(aim, numpy_best_shot(view))
        assert aim[1] in ys
    assert flips < 10


def test_the_aim_moves_off_an_opponent_on_the_middle_line():
    field = field_preset("2002")
    ball = np.array([0.5, 0.0])
    open_view = RobotView(np.array([0.3, 0.0, 0.0]), np.zeros(2), ball, np.zeros(2),
                          np.full((1, 2), np.nan), np.empty((0, 2)), 0, 0, field)
    assert best_shot(open_view)[1] == 0.0  # nobody seen: the middle of the mouth
    blocked = RobotView(np.array([0.3, 0.0, 0.0]), np.zeros(2), ball, np.zeros(2),
                        np.full((1, 2), np.nan), np.array([[1.0, 0.0]]), 0, 0, field)
    assert abs(best_shot(blocked)[1]) > 0.15  # to a post, away from the blocker


@pytest.mark.parametrize("preset", ["2002", "division_b"])
def test_the_dribble_point_kernel_picks_the_numpy_point(preset):
    """Over random views (balls by the walls too, opponents crowding the ball) the kernel
    picks the oracle's point and room; a near-tie the last ulp may decide is counted, not
    compared."""
    rng = np.random.default_rng(21)
    ties = moved = 0
    for _ in range(1500):
        view = _random_view(rng, preset)
        point, room = _dribble_point(view)
        expected_point, expected_room = numpy_dribble_point(view)
        assert room == pytest.approx(expected_room, abs=1e-12)
        if not np.array_equal(point, expected_point):
            ties += 1
            continue
        moved += not np.array_equal(point, view.ball)
    assert ties < 10 and moved > 300, (ties, moved)
