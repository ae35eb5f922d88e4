"""Keepout's state features and action points (§6.4.2, Figure 6.7), as pure functions.

All positions are in the field frame with the circle at the origin (m, m/s). The attacker's
bearing about the circle is irrelevant to the task, so the state is expressed in the frame
whose first axis ``u`` points from the centre to the attacker and whose second ``p`` is
``u`` turned +90°: seven numbers (attacker's distance; defender's position; both
velocities). The actions are points on the line through the centre along ``p``.
"""

from __future__ import annotations

import numpy as np

from keepout.learning.tiles import TileCoder, TilingGroup
from keepout.task.config import KeepoutConfig

STATE_DIMS = 7
_MIN_DISTANCE = 1e-6  # m: below this the attacker's bearing is undefined


def radial_frame(attacker_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Unit vectors ``u`` (centre -> attacker), ``p`` (``u`` turned +90°) and the distance."""
    distance = float(np.hypot(attacker_xy[0], attacker_xy[1]))
    if distance < _MIN_DISTANCE:
        u = np.array([1.0, 0.0])
    else:
        u = np.asarray(attacker_xy, dtype=float) / distance
    return u, np.array([-u[1], u[0]]), distance


def state_features(attacker: np.ndarray, defender: np.ndarray) -> np.ndarray:
    """The 7-D state from ``[x, y, vx, vy]`` of attacker and defender (one agent's view):
    ``[r, d_u, d_p, va_u, va_p, vd_u, vd_p]``."""
    u, p, r = radial_frame(attacker[:2])
    basis = np.stack([u, p])  # rows project onto u and p
    d = basis @ defender[:2]
    va = basis @ attacker[2:4]
    vd = basis @ defender[2:4]
    return np.array([r, d[0], d[1], va[0], va[1], vd[0], vd[1]])


def action_points(attacker_xy: np.ndarray, config: KeepoutConfig) -> np.ndarray:
    """(n_actions, 2) points evenly spaced on the line through the centre perpendicular to
    the attacker-centre line, of length ``line_factor`` x the attacker's distance."""
    _, p, r = radial_frame(attacker_xy)
    half = config.line_factor * r / 2
    offsets = np.linspace(-half, half, config.n_actions)
    return offsets[:, None] * p[None, :]


def defender_targets(attacker_xy: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The defender drives to the point bisecting the attacker and its chosen action point."""
    return (np.asarray(attacker_xy, dtype=float)[None, :] + points) / 2


def make_tile_coder(config: KeepoutConfig) -> TileCoder:
    """16 tilings over the 7-D state plus the action, whose tile is the whole line."""
    d, v = config.distance_tile, config.velocity_tile
    widths = (d, d, d, v, v, v, v, 1.0)
    return TileCoder([TilingGroup(tuple(range(8)), widths, config.tilings)], config.table_size)


def action_coordinates(n_actions: int) -> np.ndarray:
    """Each action's place along the line, 0 .. 1 (the line's length is one tile)."""
    return np.linspace(0.0, 1.0, n_actions)


def state_action_points(state: np.ndarray, n_actions: int) -> np.ndarray:
    """(n_actions, 8): the state with each action's coordinate appended."""
    tiled = np.empty((n_actions, STATE_DIMS + 1))
    tiled[:, :STATE_DIMS] = state
    tiled[:, STATE_DIMS] = action_coordinates(n_actions)
    return tiled
