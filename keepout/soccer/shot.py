"""The clearance of a shot at each aim point of their goal mouth, and ``shoot Aim``'s
dribble point, compiled (issue 20's benchmark: ``shoot Aim`` runs every decision, and the
numpy versions spent some 40-180 us (the clearances) and 600-800 us (the dribble point) a
call on small temporaries for at most five opponents).

:func:`best_shot_y` is what :func:`keepout.soccer.tactics.best_shot` calls: scalar loops over
the 11 aim points and the seen opponents (each opponent's bearing and width once, each
line's direction once), one small scratch array. The numpy version it replaced is
kept as the tests' oracle (``tests/oracles/best_shot.py``; the dribble point's in
``tests/oracles/dribble_point.py``).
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
def _clearances_into(ball_x: float, ball_y: float, half_length: float, half_mouth: float,
                     opponents: np.ndarray, seen: np.ndarray, reach: float,
                     out: np.ndarray) -> None:
    """Each aim point's clearance (rad) into ``out[0]``: the least angle, seen from the
    ball, between the line to it and any seen opponent ahead of the ball on that line, less
    the opponent's half-width (``reach``: robot plus ball radius); pi when none is ahead.
    ``out`` (4, AIM_POINTS): rows 1-3 hold each line's direction, cosine and sine."""
    for k in range(AIM_POINTS):
        direction = math.atan2(_aim_y(k, half_mouth) - ball_y, half_length - ball_x)
        out[0, k], out[1, k] = math.pi, direction
        out[2, k], out[3, k] = math.cos(direction), math.sin(direction)
    for j in range(opponents.shape[0]):
        if not seen[j]:
            continue
        rx, ry = opponents[j, 0] - ball_x, opponents[j, 1] - ball_y
        width = math.asin(min(1.0, reach / max(math.hypot(rx, ry), 1e-6)))
        bearing = math.atan2(ry, rx)
        for k in range(AIM_POINTS):
            if not rx * out[2, k] + ry * out[3, k] > 0:  # behind the ball on this line
                continue
            turn = bearing - out[1, k]  # in (-2 pi, 2 pi): wrapped once to [-pi, pi]
            if turn > math.pi:
                turn -= 2 * math.pi
            elif turn < -math.pi:
                turn += 2 * math.pi
            gap = abs(turn) - width
            if gap < out[0, k]:
                out[0, k] = gap


@numba.njit(cache=True)
def best_shot_y(ball_x: float, ball_y: float, half_length: float, half_mouth: float,
                opponents: np.ndarray, seen: np.ndarray, reach: float) -> float:
    """The aim point's y (m) with the largest clearance (the first of equals); the middle
    one when no opponent is seen."""
    if not seen.any():
        return _aim_y(AIM_POINTS // 2, half_mouth)
    out = np.empty((4, AIM_POINTS))
    _clearances_into(ball_x, ball_y, half_length, half_mouth, opponents, seen, reach, out)
    best, best_k = -math.inf, 0
    for k in range(AIM_POINTS):
        if out[0, k] > best:
            best, best_k = out[0, k], k
    return _aim_y(best_k, half_mouth)


@numba.njit(cache=True)
def shot_clearances(ball_x: float, ball_y: float, half_length: float, half_mouth: float,
                    opponents: np.ndarray, seen: np.ndarray, reach: float,
                    out: np.ndarray) -> None:
    """Every aim point's clearance into ``out`` (AIM_POINTS,): what the tests hold to the
    numpy oracle."""
    scratch = np.empty((4, AIM_POINTS))
    _clearances_into(ball_x, ball_y, half_length, half_mouth, opponents, seen, reach, scratch)
    out[:] = scratch[0]


@numba.njit(cache=True)
def _best_clearance(ball_x: float, ball_y: float, half_length: float, half_mouth: float,
                    opponents: np.ndarray, seen: np.ndarray, reach: float,
                    scratch: np.ndarray) -> float:
    """The largest clearance (rad) of any aim point from ``(ball_x, ball_y)``."""
    _clearances_into(ball_x, ball_y, half_length, half_mouth, opponents, seen, reach, scratch)
    best = scratch[0, 0]
    for k in range(1, AIM_POINTS):
        best = max(best, scratch[0, k])
    return best


@numba.njit(cache=True)
def dribble_point(ball_x: float, ball_y: float, reach_x: float, reach_y: float,
                  half_length: float, half_mouth: float, opponents: np.ndarray,
                  seen: np.ndarray, reach: float, circle: float,
                  meet_squared: float) -> tuple[float, float, float, bool]:
    """``shoot Aim``'s dribble for an opening: of 12 points on each of two circles (radius
    ``circle`` / 2 and ``circle``) about the ball, inside ``|x| <= reach_x, |y| <= reach_y``
    and with no seen opponent within ``sqrt(meet_squared)`` of the ball's straight way there,
    the one whose best shot is the most open (the ball's own spot first; a point must beat
    it). Returns (x, y, that clearance, whether a point beat the ball's spot)."""
    scratch = np.empty((4, AIM_POINTS))
    best_x, best_y, moved = ball_x, ball_y, False
    best_room = _best_clearance(ball_x, ball_y, half_length, half_mouth, opponents, seen,
                                reach, scratch)
    for ring in range(2):
        radius = circle / 2 if ring == 0 else circle
        for k in range(12):
            a = k * math.pi / 6
            px, py = ball_x + radius * math.cos(a), ball_y + radius * math.sin(a)
            if not (-reach_x <= px <= reach_x and -reach_y <= py <= reach_y):
                continue  # too near a wall to carry the ball to
            wx, wy = px - ball_x, py - ball_y
            blocked = False
            for j in range(opponents.shape[0]):
                if not seen[j]:
                    continue
                rx, ry = opponents[j, 0] - ball_x, opponents[j, 1] - ball_y
                t = min(max((rx * wx + ry * wy) / (wx * wx + wy * wy), 0.0), 1.0)
                dx, dy = rx - t * wx, ry - t * wy
                if dx * dx + dy * dy < meet_squared:
                    blocked = True  # on the way or at the point: the robot would meet it
                    break
            if blocked:
                continue
            room = _best_clearance(px, py, half_length, half_mouth, opponents, seen, reach,
                                   scratch)
            if room > best_room:
                best_x, best_y, best_room, moved = px, py, room, True
    return best_x, best_y, best_room, moved
