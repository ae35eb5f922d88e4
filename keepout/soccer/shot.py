"""The clearance of a shot at each aim point of their goal mouth, compiled (issue 20's
benchmark: ``shoot Aim`` runs every decision, and the numpy version spent some 40-180 us a
call on (11, m) temporaries for at most five opponents).

:func:`best_shot_y` is what :func:`keepout.soccer.tactics.best_shot` calls; scalar loops over
the 11 aim points and the seen opponents, no arrays built. The numpy version it replaced is
kept as the tests' oracle (``tests/oracles/best_shot.py``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

AIM_POINTS = 11  # aim points across the goal mouth, ends included


@numba.njit(cache=True)
def _aim_y(k: int, half_mouth: float) -> float:
    """``np.linspace(-half_mouth, half_mouth, AIM_POINTS)[k]``, to the bit (numpy's own
    formula: ``k * step + start``, the last point set to ``stop``)."""
    if k == AIM_POINTS - 1:
        return half_mouth
    return k * ((2 * half_mouth) / (AIM_POINTS - 1)) - half_mouth


@numba.njit(cache=True)
def _clearance(k: int, ball_x: float, ball_y: float, half_length: float, half_mouth: float,
               opponents: np.ndarray, seen: np.ndarray, reach: float) -> float:
    """Aim point ``k``'s clearance (rad): the least angle, seen from the ball, between the
    line to it and any seen opponent ahead of the ball on that line, less the opponent's
    half-width (``reach``: robot plus ball radius); pi when none is ahead."""
    direction = math.atan2(_aim_y(k, half_mouth) - ball_y, half_length - ball_x)
    c, s = math.cos(direction), math.sin(direction)
    least = math.pi
    for j in range(opponents.shape[0]):
        if not seen[j]:
            continue
        rx, ry = opponents[j, 0] - ball_x, opponents[j, 1] - ball_y
        if not rx * c + ry * s > 0:  # behind the ball on this line (or NaN): no block
            continue
        distance = max(math.hypot(rx, ry), 1e-6)
        width = math.asin(min(1.0, reach / distance))
        turn = math.atan2(ry, rx) - direction
        gap = abs(math.atan2(math.sin(turn), math.cos(turn))) - width
        if gap < least:
            least = gap
    return least


@numba.njit(cache=True)
def best_shot_y(ball_x: float, ball_y: float, half_length: float, half_mouth: float,
                opponents: np.ndarray, seen: np.ndarray, reach: float) -> float:
    """The aim point's y (m) with the largest clearance (the first of equals); the middle
    one when no opponent is seen."""
    if not seen.any():
        return _aim_y(AIM_POINTS // 2, half_mouth)
    best, best_k = -math.inf, 0
    for k in range(AIM_POINTS):
        value = _clearance(k, ball_x, ball_y, half_length, half_mouth, opponents, seen, reach)
        if value > best:
            best, best_k = value, k
    return _aim_y(best_k, half_mouth)


@numba.njit(cache=True)
def shot_clearances(ball_x: float, ball_y: float, half_length: float, half_mouth: float,
                    opponents: np.ndarray, seen: np.ndarray, reach: float,
                    out: np.ndarray) -> None:
    """Every aim point's clearance into ``out`` (AIM_POINTS,): what the tests hold to the
    numpy oracle."""
    for k in range(AIM_POINTS):
        out[k] = _clearance(k, ball_x, ball_y, half_length, half_mouth, opponents, seen, reach)
