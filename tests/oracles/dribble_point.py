"""``shoot Aim``'s dribble point as numpy on the view (the version the kernel
``keepout.soccer.shot.dribble_point`` replaced): the 24 candidate points, each checked for
the wall and for an opponent on the ball's way, scored by ``shot_room``."""

from __future__ import annotations

import math

import numpy as np

from keepout.soccer.tactics import (
    BALL_RADIUS,
    DRIBBLE_CIRCLE,
    ROBOT_RADIUS,
    RobotView,
    _inside,
    shot_room,
)


def numpy_dribble_point(view: RobotView) -> tuple[np.ndarray, float]:
    """The point within DRIBBLE_CIRCLE of the ball with the most open shot, and that room."""
    ball = view.ball
    others = view.seen_opponents
    best, best_room = ball, shot_room(view)
    for radius in (DRIBBLE_CIRCLE / 2, DRIBBLE_CIRCLE):
        for k in range(12):
            a = k * math.pi / 6
            point = ball + radius * np.array([math.cos(a), math.sin(a)])
            if float(np.hypot(*(_inside(view, point, ROBOT_RADIUS + BALL_RADIUS + 0.03)
                                - point))) > 1e-9:
                continue  # too near a wall to carry the ball to
            blocked = False
            for other in others:
                rel, way = other - ball, point - ball
                t = min(max(float(rel @ way) / float(way @ way), 0.0), 1.0)
                if float(np.hypot(*(rel - t * way))) < 2 * ROBOT_RADIUS + 0.03:
                    blocked = True  # on the way or at the point: the robot would meet it
                    break
            if blocked:
                continue
            room = shot_room(view, point)
            if room > best_room:
                best, best_room = point, room
    return best, best_room
