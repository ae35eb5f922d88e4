"""The referee: goals, the ball out of play, a stuck ball and the time limit, compiled.

:func:`referee_check` runs once a frame on the true state: the goals come from MuJoCo's
``insidesite`` sensors (the ball's centre inside a goal's site), the rest from the ball's
position and speed. It returns one :class:`Call`; the match acts on it (a goal scores and
resets to kick-off, the conceding team kicking; a ball out or stuck is placed back in play;
time up ends the match). The state it keeps between frames is one small float array
(:func:`referee_state`), so the check allocates nothing.
"""

from __future__ import annotations

import enum
import math

import numba
import numpy as np

from keepout.engine.referee import compiled_referee


class Call(enum.IntEnum):
    """What the referee saw this frame."""

    NONE = 0
    GOAL_WEST = 1  # the ball in the goal at -x: the home team's goal, the away team scores
    GOAL_EAST = 2  # the ball in the goal at +x: the home team scores
    OUT = 3  # the whole ball over a boundary line (fields without walls)
    STUCK = 4  # the ball has not left a small circle for too long
    TIME_UP = 5


# slots of the parameter array
R_HALF_LENGTH, R_HALF_WIDTH, R_WALLS, R_TIME_LIMIT, R_STUCK_TIME, R_STUCK_RADIUS, \
    R_BALL_RADIUS = range(7)
# slots of the state array
S_ANCHOR_X, S_ANCHOR_Y, S_ANCHOR_TIME = range(3)


def referee_parameters(half_length: float, half_width: float, walls: bool, time_limit: float,
                       stuck_time: float = 10.0, stuck_radius: float = 0.05,
                       ball_radius: float = 0.0215) -> np.ndarray:
    """The parameter array :func:`referee_check` reads (m, s)."""
    if not (math.isfinite(time_limit) and time_limit > 0):
        raise ValueError(f"time limit must be a positive number of seconds, got {time_limit!r}")
    if not (math.isfinite(stuck_time) and stuck_time > 0):
        raise ValueError(f"stuck time must be a positive number of seconds, got {stuck_time!r}")
    return np.array([half_length, half_width, float(walls), time_limit, stuck_time,
                     stuck_radius, ball_radius])


def referee_state(ball: np.ndarray, time: float) -> np.ndarray:
    """A fresh state: the ball's anchor (where it was last seen moving from) is here, now."""
    return np.array([ball[0], ball[1], time])


@numba.njit(cache=True)
def referee_check(sensordata: np.ndarray, goal_west: int, goal_east: int, ball: np.ndarray,
                  time: float, state: np.ndarray, params: np.ndarray) -> int:
    """The :class:`Call` for the frame ending at ``time`` (s): the goal sensors at
    ``sensordata[goal_west]`` / ``[goal_east]``, the true ball ``[x, y]`` (m)."""
    if sensordata[goal_west] > 0.5:
        return 1
    if sensordata[goal_east] > 0.5:
        return 2
    if time >= params[R_TIME_LIMIT]:
        return 5
    if params[R_WALLS] < 0.5:
        over = params[R_BALL_RADIUS]
        if (abs(ball[0]) > params[R_HALF_LENGTH] + over
                or abs(ball[1]) > params[R_HALF_WIDTH] + over):
            return 3
    if math.hypot(ball[0] - state[S_ANCHOR_X], ball[1] - state[S_ANCHOR_Y]) \
            > params[R_STUCK_RADIUS]:
        state[S_ANCHOR_X], state[S_ANCHOR_Y], state[S_ANCHOR_TIME] = ball[0], ball[1], time
    elif time - state[S_ANCHOR_TIME] >= params[R_STUCK_TIME]:
        state[S_ANCHOR_TIME] = time
        return 4
    return 0


# where the soccer task's parameter array (:func:`keepout.sim.ball_handling.task_layout`)
# keeps the referee's parameters, its state and the goal sensors' addresses
_PARAMS, _STATE, _GOALS = slice(0, 7), slice(7, 10), 10


@compiled_referee
def soccer_referee(time, poses, n_robots, ball, sensordata, n_sensors, params, n_params):  # noqa: ANN001, ARG001
    """:func:`referee_check` as the engine's compiled frame calls a referee: everything it
    needs is in the soccer task's parameter array."""
    q = numba.carray(params, n_params)
    return referee_check(numba.carray(sensordata, n_sensors), int(q[_GOALS]),
                         int(q[_GOALS + 1]), numba.carray(ball, 2), time, q[_STATE],
                         q[_PARAMS])


def restart_spot(ball: np.ndarray, half_length: float, half_width: float,
                 robots: np.ndarray, clearance: float) -> np.ndarray:
    """Where a ball out of play or stuck is put back: 0.1 m inside the boundary for a ball
    out, else the nearest of the five neutral spots (centre and the four quarter points),
    the first of them -- nearest first -- that no robot covers. A stuck ball is never put
    back beside where it stuck (a ball still at a wall, 0.1 m from it, stays stuck)."""
    out = abs(float(ball[0])) > half_length or abs(float(ball[1])) > half_width
    x = float(np.clip(ball[0], -half_length + 0.1, half_length - 0.1))
    y = float(np.clip(ball[1], -half_width + 0.1, half_width - 0.1))
    spots = [(x, y)] if out else []
    neutral = [(0.0, 0.0)] + [(sx * half_length / 2, sy * half_width / 2)
                              for sx in (-1, 1) for sy in (-1, 1)]
    spots += sorted(neutral, key=lambda p: math.hypot(p[0] - ball[0], p[1] - ball[1]))
    for spot in spots:
        if not len(robots) or np.min(np.hypot(*(robots[:, :2] - spot).T)) > clearance:
            return np.array(spot)
    return np.array(spots[-1])


__all__ = ["Call", "referee_check", "referee_parameters", "referee_state", "restart_spot",
           "soccer_referee"]
