"""The reaction bound (keepout.soccer.shot_bound) on paths worked by hand: a still goalie,
a ball passing it at a known distance and speed, the 100 ms latency."""

import numpy as np
import pytest

from keepout.soccer.shot_bound import BALL_RADIUS, ROBOT_RADIUS, Shot, reachable

FRAME = 1 / 30


def _shot(miss: float, speed: float = 4.0, goal: bool = True, keeper_v=(0.0, 0.0)) -> Shot:
    """A ball rolled along y = ``miss`` from x = 0 towards the goal line at x = 1.4, a goalie
    at (1.0, 0) (moving at ``keeper_v``)."""
    t = np.arange(0.0, 0.5, FRAME)
    x = np.minimum(speed * t, 1.45)
    path = np.stack([t, x, np.full_like(t, miss)], axis=1)
    keeper = np.tile([1.0, 0.0, *keeper_v], (len(t), 1))
    keeper[:, :2] += t[:, None] * np.asarray(keeper_v)
    return Shot(goal=goal, path=path, keeper=keeper, line=1.4, goal_width=0.5)


def test_a_shot_at_the_goalie_is_covered_and_one_beside_it_needs_reaching():
    touch = ROBOT_RADIUS + BALL_RADIUS
    assert reachable(_shot(0.05), 0.0)
    assert not reachable(_shot(touch + 0.03), 0.0)
    # the ball is level with the goalie after 0.25 s: 0.15 s after the latency, at 3 m/s^2
    # it can move 0.5 * 3 * 0.15^2 = 3.4 cm, not 5
    assert reachable(_shot(touch + 0.03), 3.0)
    assert not reachable(_shot(touch + 0.05), 3.0)
    assert reachable(_shot(touch + 0.05), 3.0, latency=0.0)  # 9.4 cm without the latency


def test_the_goalies_own_velocity_carries_it():
    assert reachable(_shot(0.2, keeper_v=(0.0, 0.5)), 0.0)
    assert not reachable(_shot(0.2, keeper_v=(0.0, -0.5)), 3.0)


def test_on_target_and_the_free_path():
    assert _shot(0.1, goal=False).on_target()
    assert not _shot(0.4, goal=False).on_target()  # wide of the 0.25 m half-mouth
    assert _shot(0.4, goal=True).on_target()  # scored: on target whatever the line says
    shot = _shot(0.0, goal=False)
    bounced = shot.path.copy()
    bounced[8:, 1] = bounced[7, 1] - (bounced[8:, 0] - bounced[7, 0])  # back off the goalie
    free = Shot(False, bounced, shot.keeper, 1.4, 0.5).free_path()
    assert len(free) == 9 and free[-1, 1] > free[-2, 1]  # the bounce's frame carried on straight


def test_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match="acceleration"):
        reachable(_shot(0.1), -1.0)
    empty = Shot(False, np.empty((0, 3)), np.empty((0, 4)), 1.4, 0.5)
    assert not empty.kicked and not empty.on_target()
    with pytest.raises(ValueError, match="no kick"):
        reachable(empty, 3.0)
