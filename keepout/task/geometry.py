"""Keepout's state features and action points (§6.4.2, Figure 6.7).

The plain functions say what they are; :func:`decision_geometry` computes all three of one
decision in a single compiled call, and the tests hold it to them.

All positions are in the field frame with the circle at the origin (m, m/s). The attacker's
bearing about the circle is irrelevant to the task, so the state is expressed in the frame
whose first axis ``u`` points from the centre to the attacker and whose second ``p`` is
``u`` turned +90°: seven numbers (attacker's distance; defender's position; both
velocities). The actions are points on the line through the centre along ``p``.
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np

from keepout.compiled import hypot
from keepout.learning.tiles import TileCoder, TilingGroup
from keepout.task.config import KeepoutConfig

STATE_DIMS = 7
_MIN_DISTANCE = 1e-6  # m: below this the attacker's bearing is undefined


def _radial(x: float, y: float) -> tuple[float, float, float]:
    distance = math.hypot(x, y)
    if distance < _MIN_DISTANCE:
        return 1.0, 0.0, distance
    return x / distance, y / distance, distance


def state_features(attacker: np.ndarray, defender: np.ndarray) -> np.ndarray:
    """The 7-D state from ``[x, y, vx, vy]`` of attacker and defender (one agent's view):
    ``[r, d_u, d_p, va_u, va_p, vd_u, vd_p]``."""
    ax, ay, vax, vay = attacker[:4].tolist()
    dx, dy, vdx, vdy = defender[:4].tolist()
    ux, uy, r = _radial(ax, ay)
    return np.array([
        r, ux * dx + uy * dy, ux * dy - uy * dx,
        ux * vax + uy * vay, ux * vay - uy * vax,
        ux * vdx + uy * vdy, ux * vdy - uy * vdx,
    ])


def action_points(attacker_xy: np.ndarray, config: KeepoutConfig) -> np.ndarray:
    """(n_actions, 2) points evenly spaced on the line through the centre perpendicular to
    the attacker-centre line, of length ``line_factor`` x the attacker's distance."""
    ux, uy, r = _radial(float(attacker_xy[0]), float(attacker_xy[1]))
    offsets = unit_offsets(config.n_actions) * (config.line_factor * r)
    return np.outer(offsets, (-uy, ux))


@functools.cache
def unit_offsets(n_actions: int) -> np.ndarray:
    """Where the actions sit along a line of unit length centred on the circle."""
    offsets = np.linspace(-0.5, 0.5, n_actions)
    offsets.flags.writeable = False
    return offsets


@numba.njit(cache=True)
def defender_target(attacker_xy: np.ndarray, point: np.ndarray) -> tuple[float, float]:
    """The defender drives to the point bisecting the attacker and its chosen action point."""
    return (attacker_xy[0] + point[0]) / 2, (attacker_xy[1] + point[1]) / 2


@numba.njit(cache=True)
def navigation_target(points: np.ndarray, action: int, attacker_xy: np.ndarray,
                      defender: bool, limit_x: float, limit_y: float) -> tuple[float, float]:
    """Where a side drives for action point ``action`` (a row of ``points``): the point, or
    for the defender :func:`defender_target`, held within ``|x| <= limit_x``, ``|y| <=
    limit_y`` (m)."""
    x, y = points[action, 0], points[action, 1]
    if defender:
        x, y = defender_target(attacker_xy, points[action])
    return min(max(x, -limit_x), limit_x), min(max(y, -limit_y), limit_y)


def make_tile_coder(config: KeepoutConfig) -> TileCoder:
    """``config.tilings`` tilings (16) over the 7-D state plus the action, whose tile is the
    whole line."""
    d, v = config.distance_tile, config.velocity_tile
    widths = (d, d, d, v, v, v, v, 1.0)
    return TileCoder([TilingGroup(tuple(range(8)), widths, config.tilings)], config.table_size)


@functools.cache
def action_coordinates(n_actions: int) -> np.ndarray:
    """Each action's place along the line, 0 .. 1 (the line's length is one tile)."""
    coordinates = np.linspace(0.0, 1.0, n_actions)
    coordinates.flags.writeable = False
    return coordinates


def state_action_points(state: np.ndarray, n_actions: int) -> np.ndarray:
    """(n_actions, 8): the state with each action's coordinate appended."""
    tiled = np.empty((n_actions, STATE_DIMS + 1))
    tiled[:, :STATE_DIMS] = state
    tiled[:, STATE_DIMS] = action_coordinates(n_actions)
    return tiled


@numba.njit(cache=True)
def decision_geometry(
    attacker: np.ndarray,
    defender: np.ndarray,
    line_factor: float,
    unit_offsets: np.ndarray,
    coordinates: np.ndarray,
    state: np.ndarray,
    points: np.ndarray,
    tiled: np.ndarray,
) -> None:
    """:func:`state_features`, :func:`action_points` and :func:`state_action_points` of one
    decision in one compiled call (each side decides ten times a second): writes the 7-D
    ``state``, the (n_actions, 2) action ``points`` and the (n_actions, 8) ``tiled`` input.
    ``unit_offsets`` and ``coordinates`` are ``unit_offsets(n)`` and
    ``action_coordinates(n)``."""
    ax, ay = attacker[0], attacker[1]
    r = hypot(ax, ay)
    ux, uy = (ax / r, ay / r) if r >= _MIN_DISTANCE else (1.0, 0.0)
    dx, dy, vdx, vdy = defender[0], defender[1], defender[2], defender[3]
    vax, vay = attacker[2], attacker[3]
    state[0] = r
    state[1], state[2] = ux * dx + uy * dy, ux * dy - uy * dx
    state[3], state[4] = ux * vax + uy * vay, ux * vay - uy * vax
    state[5], state[6] = ux * vdx + uy * vdy, ux * vdy - uy * vdx
    length = line_factor * r
    for k in range(unit_offsets.shape[0]):
        offset = unit_offsets[k] * length
        points[k, 0] = offset * -uy
        points[k, 1] = offset * ux
        for j in range(STATE_DIMS):
            tiled[k, j] = state[j]
        tiled[k, STATE_DIMS] = coordinates[k]
