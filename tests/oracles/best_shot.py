"""The numpy ``best_shot`` that :mod:`keepout.soccer.shot` compiled (the code of
``keepout.soccer.tactics.best_shot`` before issue 20's speed work, kept as it was): the
oracle its kernel is held to."""

from __future__ import annotations

import math

import numpy as np

from keepout.soccer.tactics import BALL_RADIUS, ROBOT_RADIUS, RobotView


def numpy_clearances(view: RobotView) -> tuple[np.ndarray, np.ndarray]:
    """The 11 aim points' y and their clearances (rad; empty when no opponent is seen)."""
    gw = view.field.goal_width / 2 - BALL_RADIUS - 0.03
    ys = np.linspace(-gw, gw, 11)
    hl = view.field.half_length
    directions = np.arctan2(ys - view.ball[1], hl - view.ball[0])  # (11,)
    rel = view.seen_opponents - view.ball  # (m, 2)
    if not len(rel):
        return ys, np.empty(0)
    distance = np.maximum(np.hypot(rel[:, 0], rel[:, 1]), 1e-6)
    ahead = rel[:, 0] * np.cos(directions)[:, None] + rel[:, 1] * np.sin(directions)[:, None]
    width = np.arcsin(np.minimum(1.0, (ROBOT_RADIUS + BALL_RADIUS) / distance))
    gap = np.abs(np.angle(np.exp(1j * (np.arctan2(rel[:, 1], rel[:, 0])[None, :]
                                       - directions[:, None])))) - width[None, :]
    return ys, np.where(ahead > 0, gap, math.pi).min(axis=1)  # (11,)


def numpy_best_shot(view: RobotView) -> np.ndarray:
    """The point of their goal mouth farthest (in angle, from the ball) from every opponent
    ahead of the ball."""
    ys, clearance = numpy_clearances(view)
    hl = view.field.half_length
    if not len(clearance):
        return np.array([hl, ys[len(ys) // 2]])
    return np.array([hl, ys[int(np.argmax(clearance))]])
