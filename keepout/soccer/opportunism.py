"""Opportunism on the match (§7.2.3): "any robot with a quick, likely shot takes it".

:class:`MatchShots` is the executor's :class:`~keepout.soccer.execution.ShotEvaluator` on a
real match. It rates a robot's immediate shot from that robot's own tracked view
(:func:`shot_chance`) and, when the executor picks the robot, runs the match's own
``shoot Aim`` tactic for it. The thesis gives neither the rating nor the thresholds; the
model here is keepout's:

* **time**: how long the robot needs to stand behind the ball on the line of the best shot
  (:func:`keepout.soccer.tactics.best_shot`) and face along it -- the distance at
  :data:`~keepout.soccer.tactic_adapter.COST_SPEED` plus the turn at :data:`TURN_RATE`, a
  detour round the ball when it is on the wrong side; a ball rolling faster than
  :data:`MOVING_BALL` offers no quick shot (``inf``);
* **probability**: that a kick along that line, its direction off by a normal error of
  :data:`AIM_SPREAD`, passes between the posts and clear of every opponent ahead of the
  ball, each opponent's shadow widened by how far it can move (:data:`OPPONENT_SPEED`)
  while the ball (:data:`SHOT_SPEED`) travels to it.
"""

from __future__ import annotations

import math

import numpy as np

from keepout.engine.command import CommandRecord
from keepout.soccer.execution import ShotChance, TacticStatus
from keepout.soccer.tactic_adapter import COST_SPEED, TeamSide
from keepout.soccer.tactics import (
    BALL_RADIUS,
    ROBOT_RADIUS,
    TOUCH,
    Order,
    RobotView,
    Tactic,
    best_shot,
    make_tactic,
)
from keepout.soccer.view import TeamView

TURN_RATE = 4.0  # rad/s, a robot's typical turn while lining up
MOVING_BALL = 0.5  # m/s, a ball faster than this is no quick shot
AIM_SPREAD = math.radians(3.0)  # the standard deviation of a shot's direction
SHOT_SPEED = 5.0  # m/s, the speed ``shoot`` kicks at
OPPONENT_SPEED = 1.0  # m/s, how fast an opponent closes a shot's line
#: A shot not asked for again within this (s) is over: the next one starts afresh.
SHOT_GAP = 0.1
_DIRECTIONS = np.linspace(-4.0, 4.0, 161)  # the error's grid, in standard deviations
_WEIGHTS = np.exp(-0.5 * _DIRECTIONS ** 2)


def _wrap(angle: float | np.ndarray) -> float | np.ndarray:
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def shot_time(view: RobotView, target: np.ndarray) -> float:
    """Seconds for the robot to line up a kick of the ball towards ``target``."""
    if float(np.hypot(*view.ball_velocity)) > MOVING_BALL:
        return math.inf
    aim = np.asarray(target, dtype=float) - view.ball
    heading = math.atan2(float(aim[1]), float(aim[0]))
    unit = aim / max(float(np.hypot(*aim)), 1e-9)
    behind = view.ball - unit * TOUCH
    rel = view.position - view.ball
    detour = 0.0 if float(rel @ unit) < -TOUCH + 0.02 else 2 * TOUCH  # round the ball
    distance = float(np.hypot(*(view.position - behind))) + detour
    return distance / COST_SPEED + abs(float(_wrap(view.pose[2] - heading))) / TURN_RATE


def shot_probability(view: RobotView, target: np.ndarray) -> float:
    """How likely a kick from the ball towards ``target`` scores (see the module)."""
    ball = view.ball
    hl = view.field.half_length
    post = view.field.goal_width / 2 - BALL_RADIUS
    if ball[0] >= hl:
        return 0.0
    heading = math.atan2(float(target[1] - ball[1]), float(target[0] - ball[0]))
    directions = heading + AIM_SPREAD * _DIRECTIONS
    low = math.atan2(-post - float(ball[1]), hl - float(ball[0]))
    high = math.atan2(post - float(ball[1]), hl - float(ball[0]))
    open_ = (directions > low) & (directions < high)
    rel = np.asarray(view.seen_opponents, dtype=float).reshape(-1, 2) - ball
    for dx, dy in rel:
        distance = math.hypot(dx, dy)
        if distance < 1e-6 or dx * math.cos(heading) + dy * math.sin(heading) <= 0:
            continue  # behind the ball: it cannot block the shot
        reach = ROBOT_RADIUS + BALL_RADIUS + OPPONENT_SPEED * distance / SHOT_SPEED
        shadow = math.asin(min(1.0, reach / distance))
        open_ &= np.abs(_wrap(directions - math.atan2(dy, dx))) > shadow
    return float(_WEIGHTS[open_].sum() / _WEIGHTS.sum())


def shot_chance(view: RobotView) -> ShotChance:
    """The duration and likelihood of the robot shooting at the best open spot now."""
    target = best_shot(view)
    return ShotChance(shot_time(view, target), shot_probability(view, target))


class MatchShots:
    """The :class:`~keepout.soccer.execution.ShotEvaluator` of one team on a match: rates
    from each robot's own view; shoots with the match's ``shoot Aim``."""

    def __init__(self, side: TeamSide) -> None:
        self.side = side
        self._shots: dict[int, tuple[Tactic, float]] = {}

    def chance(self, robot: int, view: TeamView) -> ShotChance:
        robot_view = self.side.robot_view(robot)
        if robot_view is None:
            return ShotChance(math.inf, 0.0)
        return shot_chance(robot_view)

    def shoot(self, robot: int, view: TeamView, commands: CommandRecord) -> TacticStatus:
        order = Order()
        robot_view = self.side.robot_view(robot)
        if robot_view is None:
            self.side.write(robot, order, commands)
            return TacticStatus.RUNNING
        shot, last = self._shots.get(robot, (None, -math.inf))
        if shot is None or robot_view.time - last > SHOT_GAP:
            shot = make_tactic("shoot Aim")  # a new chance: its own count of kicks
        status = shot.step(robot_view, order)
        self.side.write(robot, order, commands)
        if status.value == TacticStatus.SUCCEEDED.value:
            self._shots.pop(robot, None)
        else:
            self._shots[robot] = (shot, robot_view.time)
        return TacticStatus(status.value)


__all__ = ["MatchShots", "shot_chance", "shot_probability", "shot_time"]
