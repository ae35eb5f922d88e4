"""Whether a kicked shot can be stopped at all: the goalie's reach after the kick (issue 20).

A goalie learns of a kick only through its sensing: the kick shows in the camera frames one
observation latency later, and its command acts one command latency after that (100 ms in
all under the thesis's sensing). :func:`reachable` takes the true ball path after a kick
and the goalie's true path, keeps the goalie on its own path through that latency (what it
was already doing) and asks whether any motion from there within the robot's rated
acceleration could have put its body on the ball's path before the ball crossed the goal
line: an upper bound on what the goalie could save once the ball is kicked (the robot's
speed limit and its turn are left out, which only widens the bound). ``acceleration=0``
asks whether it covered the shot without reacting at all, carried on at its velocity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keepout.sim.config import DEFAULT_TOTAL_LATENCY

BALL_RADIUS = 0.0215  # m
ROBOT_RADIUS = 0.09  # m
#: a sample whose direction of travel has turned this far from the kick's (rad) ends the
#: free path: the ball has hit something
DEFLECTED = np.deg2rad(20.0)


@dataclass(frozen=True)
class Shot:
    """One shot at a goal, as the true state had it (field frame, m, s).

    Attributes:
        goal: whether it was scored.
        path: (k, 3) ``t, x, y`` of the ball, from the last frame before the kick on
            (empty: no kick).
        keeper: (k, 4) the goalie's ``[x, y, vx, vy]`` at the same frames.
        line: the x of the goal line the goalie defends; ``goal_width`` its mouth.
    """

    goal: bool
    path: np.ndarray
    keeper: np.ndarray
    line: float
    goal_width: float

    @property
    def kicked(self) -> bool:
        return len(self.path) >= 2

    def free_path(self) -> np.ndarray:
        """The path from the kick until the ball reaches the goal line or is deflected (the
        frame it was deflected in carried on straight), with the goalie's: (k, 7) ``t, x,
        y`` and the goalie's ``x, y, vx, vy``."""
        p = np.concatenate([self.path, self.keeper], axis=1)
        side = np.sign(self.line)
        first = p[1, 1:3] - p[0, 1:3]
        for k in range(2, len(p)):
            step = p[k, 1:3] - p[k - 1, 1:3]
            turn = np.arctan2(first[0] * step[1] - first[1] * step[0], first @ step)
            if float(step @ step) < 1e-12 or abs(turn) > DEFLECTED:
                straight = p[k].copy()
                straight[1:3] = p[k - 1, 1:3] + (p[k - 1, 1:3] - p[k - 2, 1:3])
                return np.concatenate([p[:k], straight[None]])
            if side * p[k, 1] >= abs(self.line):
                return p[:k + 1]
        return p

    def on_target(self) -> bool:
        """Whether the shot needed stopping: scored, or its straight line crosses the goal
        line inside the mouth, or within a ball's radius of a post and the ball was turned
        before it got there (a ball that grazes a post goes in or out, as the post has it:
        untouched, it is off target)."""
        if not self.kicked:
            return False
        if self.goal:
            return True
        p = self.free_path()
        (x0, y0), (x1, y1) = p[0, 1:3], p[-1, 1:3]
        if (x1 - x0) * np.sign(self.line) <= 0:
            return False
        y = abs(y0 + (y1 - y0) * (self.line - x0) / (x1 - x0))
        turned = np.sign(self.line) * p[-1, 1] < abs(self.line)
        return bool(y < self.goal_width / 2 - BALL_RADIUS
                    or (y < self.goal_width / 2 + BALL_RADIUS and turned))


def reachable(shot: Shot, acceleration: float, latency: float = DEFAULT_TOTAL_LATENCY,
              substeps: int = 10) -> bool:
    """Whether the goalie could have got its body onto the ball's free path in time: on its
    own path until ``latency`` (s) after the last frame before the kick, from there carried
    on at its velocity plus any displacement within ``acceleration`` (m/s^2), within a
    robot's and a ball's radius of the ball at the same instant before the ball reaches the
    goal line (both paths interpolated ``substeps`` times a frame)."""
    if acceleration < 0 or latency < 0:
        raise ValueError(f"acceleration and latency must be >= 0, got {acceleration}, "
                         f"{latency}")
    if not shot.kicked:
        raise ValueError("the shot has no kick: nothing to reach")
    p = shot.free_path()
    fractions = np.linspace(0.0, 1.0, substeps, endpoint=False)
    t = np.concatenate([p[k, 0] + fractions * (p[k + 1, 0] - p[k, 0])
                        for k in range(len(p) - 1)] + [p[-1:, 0]])
    ball = np.stack([np.interp(t, p[:, 0], p[:, 1]), np.interp(t, p[:, 0], p[:, 2])], axis=1)
    keeper = np.stack([np.interp(t, p[:, 0], p[:, k]) for k in (3, 4)], axis=1)
    react = p[0, 0] + latency
    late = t >= react
    if late.any():  # the goalie's state once it can react: carried on from there
        k = int(np.argmax(late))
        since = t[late] - t[k]
        keeper[late] = keeper[k] + since[:, None] * np.array(
            [np.interp(t[k], p[:, 0], p[:, c]) for c in (5, 6)])
    reach = 0.5 * acceleration * np.maximum(t - react, 0.0) ** 2
    gap = np.hypot(*(ball - keeper).T) - ROBOT_RADIUS - BALL_RADIUS
    return bool(np.any(gap <= reach))


__all__ = ["Shot", "reachable"]
