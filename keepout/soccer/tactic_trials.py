"""Seeded trials of the rest of Table 7.1 (issue 20): one scenario per tactic, its placement
drawn from the trial's own Generator, judged on the true state.

Each trial function takes a seed and returns whether the tactic did its job: it reported
success in time and the world agrees (the robot where it should be, facing where it should,
the ball held, untouched or sent where it should go). :data:`TRIALS` names them;
:func:`keepout.soccer.scenarios.measure` turns one into a rate with its Wilson interval
(``python -m keepout.soccer.scenarios --only tactics``).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from keepout.soccer.match import Match
from keepout.soccer.tactics import TOUCH, Status

#: a position counts as reached within this of where it should be (m), a heading within
#: this (rad): a little over the tactics' own tolerances (5 cm, 0.1 rad), for the robot's
#: settling after it reports success
NEAR, FACING = 0.07, 0.25


def _match(home: list[str], poses: dict, ball: tuple[float, float], seed: int,
           seconds: float, away: list[str] | None = None) -> Match:
    return Match(home, away or [], seed=seed, poses=poses, ball=ball, seconds=seconds)


def _until_success(match: Match) -> bool:
    """Play until robot 0's tactic succeeds; whether it did."""
    match.play(stop_when=lambda m: m.statuses[0] is Status.SUCCEEDED)
    return match.statuses[0] is Status.SUCCEEDED


def _xy(match: Match, name: str = "home0") -> np.ndarray:
    return match.world.true_pose(name)[:2]


def _heading_error(match: Match, heading: float, name: str = "home0") -> float:
    return abs(math.remainder(float(match.world.true_pose(name)[2]) - heading, 2 * math.pi))


def held(match: Match, name: str = "home0") -> bool:
    """The ball at the robot's front (true state): on its heading, touching it."""
    x, y, theta = match.world.true_pose(name)
    rel = match.world.true_ball() - np.array([x, y])
    along = rel[0] * math.cos(theta) + rel[1] * math.sin(theta)
    return bool(abs(along - TOUCH) < 0.04 and float(np.hypot(*rel)) < TOUCH + 0.05)


def _start_with_ball(rng: np.random.Generator) -> tuple[tuple, tuple]:
    """A robot in our half, any heading, and the ball 0.2-0.4 m from it in any direction
    (it may have to go round the ball to take it)."""
    x, y, theta = rng.uniform(-0.8, -0.4), rng.uniform(-0.6, 0.6), rng.uniform(-math.pi, math.pi)
    gap, off = rng.uniform(0.2, 0.4), rng.uniform(-math.pi, math.pi)
    ball = (x + gap * math.cos(theta + off), y + gap * math.sin(theta + off))
    return (x, y, theta), ball


def dribble_to_position(seed: int) -> bool:
    """Take the ball and carry it to a random point of their half, then turn to a random
    heading: there, so turned, with the ball held."""
    rng = np.random.default_rng([seed, 31])
    pose, ball = _start_with_ball(rng)
    target = np.array([rng.uniform(0.0, 0.6), rng.uniform(-0.6, 0.6)])
    theta = rng.uniform(-math.pi, math.pi)
    match = _match([f"dribble_to_position {{{round(target[0] * 1000)} "
                    f"{round(target[1] * 1000)}}} {theta:.4f}"], {"home0": pose}, ball, seed,
                   10.0)
    return _until_success(match) and float(np.hypot(*(_xy(match) - target))) < 0.1 and \
        _heading_error(match, theta) < FACING and held(match)


def dribble_to_region(seed: int) -> bool:
    """Take the ball and carry it into a random rectangle of their half: the ball in it,
    held."""
    rng = np.random.default_rng([seed, 32])
    pose, ball = _start_with_ball(rng)
    x, y, width = rng.uniform(0.3, 0.8), rng.uniform(-0.5, 0.5), rng.uniform(0.3, 0.5)
    match = _match([f"dribble_to_region {{R {{{round(x * 1000)} {round((y - 0.3) * 1000)}}} "
                    f"{{{round(x * 1000)} {round((y + 0.3) * 1000)}}} {round(width * 1000)}}}"],
                   {"home0": pose}, ball, seed, 10.0)
    if not _until_success(match):
        return False
    bx, by = match.world.true_ball()
    inside = abs(bx - x) <= width / 2 + 0.03 and abs(by - y) <= 0.3 + 0.03
    return bool(inside) and held(match)


def spin_to_region(seed: int) -> bool:
    """Holding the ball (at its front), spin to face a random circle 0.8-1.4 m away and send
    the ball there: the ball comes to rest in the circle."""
    rng = np.random.default_rng([seed, 33])
    x, y, theta = rng.uniform(-0.3, 0.3), rng.uniform(-0.4, 0.4), rng.uniform(-math.pi, math.pi)
    ball = (x + (TOUCH + 0.005) * math.cos(theta), y + (TOUCH + 0.005) * math.sin(theta))
    while True:  # a circle inside the field, 0.8-1.4 m from the robot
        angle, distance = rng.uniform(-math.pi, math.pi), rng.uniform(0.8, 1.4)
        centre = np.array([x + distance * math.cos(angle), y + distance * math.sin(angle)])
        if abs(centre[0]) < 1.1 and abs(centre[1]) < 0.85:
            break
    radius = 0.25
    match = _match([f"spin_to_region {{C {{{round(centre[0] * 1000)} "
                    f"{round(centre[1] * 1000)}}} {round(radius * 1000)}}}"],
                   {"home0": (x, y, theta)}, ball, seed, 8.0)
    if not _until_success(match) or match.world.kicks[0] != 1:
        return False
    end = match.world.time + 5.0
    match.play(stop_when=lambda m: m.world.time > end or float(
        np.hypot(*m.world.true_ball_velocity()[:2])) < 0.05)
    return float(np.hypot(*(match.world.true_ball() - centre))) <= radius


def charge_ball(seed: int) -> bool:
    """From somewhere in our half, run at a ball near the centre and kick it: within 1.5 s
    of the kick the ball has reached their goal area (within 0.3 m of their goal line) or
    gone in."""
    rng = np.random.default_rng([seed, 34])
    ball = (rng.uniform(-0.2, 0.2), rng.uniform(-0.3, 0.3))
    pose = (rng.uniform(-0.9, -0.3), rng.uniform(-0.8, 0.8), rng.uniform(-math.pi, math.pi))
    match = _match(["charge_ball"], {"home0": pose}, ball, seed, 8.0)
    if not _until_success(match):
        return False
    end = match.world.time + 1.5
    match.play(stop_when=lambda m: m.world.time > end or bool(m.result.goals)
               or m.world.true_ball()[0] > m.world.preset.half_length - 0.3)
    return bool(match.result.goals) or \
        bool(match.world.true_ball()[0] > match.world.preset.half_length - 0.3)


def _behind_ball(seed: int, tactic: str, gap: float, salt: int) -> bool:
    """A set play's kicker from a random start: ``gap`` beyond touching behind the ball,
    facing through it into their goal mouth, the ball untouched."""
    rng = np.random.default_rng([seed, salt])
    if tactic == "position_for_penalty":
        ball = (0.95 + rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02))
        away = ["goalie"]
        poses = {"away0": (1.28, 0.0, math.pi)}
    else:
        ball = (rng.uniform(-0.5, 0.8), rng.uniform(-0.8, 0.8))
        away, poses = [], {}
    while True:
        start = np.array([rng.uniform(-1.0, 1.0), rng.uniform(-0.9, 0.9)])
        if float(np.hypot(*(start - ball))) > 0.35 and start[0] < 1.05:
            break
    poses["home0"] = (*start, rng.uniform(-math.pi, math.pi))
    match = _match([tactic], poses, ball, seed, 8.0, away)
    if not _until_success(match):
        return False
    b = match.world.true_ball()
    x, y, theta = match.world.true_pose("home0")
    rel = b - (x, y)
    line = match.world.preset.half_length
    reach = b[1] + (line - b[0]) * math.tan(theta) if math.cos(theta) > 0 else math.inf
    return bool(float(np.hypot(*(b - ball))) < 0.03
                and abs(float(np.hypot(*rel)) - (TOUCH + gap)) < 0.06
                and abs(math.remainder(math.atan2(rel[1], rel[0]) - theta, 2 * math.pi)) < FACING
                and abs(reach) < match.world.preset.goal_width / 2)


def position_for_kick(seed: int) -> bool:
    """:func:`_behind_ball` for a free kick anywhere (0.15 m behind the ball)."""
    return _behind_ball(seed, "position_for_kick", 0.15, 35)


def position_for_penalty(seed: int) -> bool:
    """:func:`_behind_ball` at the penalty spot with their goalie in goal (0.25 m)."""
    return _behind_ball(seed, "position_for_penalty", 0.25, 36)


def position_for_start(seed: int) -> bool:
    """A kick-off place given anywhere on the field: the robot ends in our half, outside the
    centre circle, facing as told, and at the place itself when that place is legal."""
    rng = np.random.default_rng([seed, 37])
    place = np.array([rng.uniform(-1.0, 1.0), rng.uniform(-0.9, 0.9)])
    theta = rng.uniform(-math.pi, math.pi)
    pose = (rng.uniform(-1.1, -0.2), rng.uniform(-0.9, 0.9), rng.uniform(-math.pi, math.pi))
    match = _match([f"position_for_start {{{round(place[0] * 1000)} "
                    f"{round(place[1] * 1000)}}} {theta:.4f}"], {"home0": pose}, (0.0, 0.0),
                   seed, 8.0)
    if not _until_success(match):
        return False
    xy = _xy(match)
    clear = match.world.preset.centre_circle_radius + 0.09
    legal = place[0] < -0.11 and float(np.hypot(*place)) > clear + 0.02
    return bool(xy[0] < 0 and float(np.hypot(*xy)) > clear
                and _heading_error(match, theta) < FACING
                and (not legal or float(np.hypot(*(xy - place))) < NEAR))


def position_for_loose_ball(seed: int) -> bool:
    """Wait in a random rectangle at its point nearest the ball (the rectangle axis-aligned
    here, so that the judge clamps independently of the tactic)."""
    rng = np.random.default_rng([seed, 38])
    x, y0, y1 = rng.uniform(-0.9, 0.0), rng.uniform(-0.7, -0.1), rng.uniform(0.1, 0.7)
    width = rng.uniform(0.2, 0.4)
    ball = (rng.uniform(-0.2, 1.0), rng.uniform(-1.0, 1.0))
    pose = (rng.uniform(-1.0, 1.0), rng.uniform(-0.9, 0.9), rng.uniform(-math.pi, math.pi))
    match = _match([f"position_for_loose_ball {{R {{{round(x * 1000)} {round(y0 * 1000)}}} "
                    f"{{{round(x * 1000)} {round(y1 * 1000)}}} {round(width * 1000)}}}"],
                   {"home0": pose}, ball, seed, 8.0)
    if not _until_success(match):
        return False
    b = match.world.true_ball()
    nearest = np.array([min(max(b[0], x - width / 2), x + width / 2), min(max(b[1], y0), y1)])
    limit = np.array([match.world.preset.half_length, match.world.preset.half_width]) - 0.12
    nearest = np.clip(nearest, -limit, limit)
    return float(np.hypot(*(_xy(match) - nearest))) < NEAR


def position_for_deflection(seed: int) -> bool:
    """At a random circle's centre in their half, facing halfway between the ball and their
    goal."""
    rng = np.random.default_rng([seed, 39])
    centre = np.array([rng.uniform(0.3, 1.0), rng.uniform(-0.7, 0.7)])
    ball = (rng.uniform(-0.9, 0.2), rng.uniform(-0.9, 0.9))
    pose = (rng.uniform(-0.6, 0.4), rng.uniform(-0.9, 0.9), rng.uniform(-math.pi, math.pi))
    match = _match([f"position_for_deflection {{C {{{round(centre[0] * 1000)} "
                    f"{round(centre[1] * 1000)}}} 100}}"], {"home0": pose}, ball, seed, 8.0)
    if not _until_success(match):
        return False
    x, y = _xy(match)
    b = match.world.true_ball()
    to_ball = math.atan2(b[1] - y, b[0] - x)
    to_goal = math.atan2(-y, match.world.preset.half_length - x)
    between = to_ball + math.remainder(to_goal - to_ball, 2 * math.pi) / 2
    return float(np.hypot(x - centre[0], y - centre[1])) < NEAR and \
        _heading_error(match, between) < FACING


def receive_deflection(seed: int) -> bool:
    """A teammate passes from the side; the receiver, waiting in front of their empty goal,
    turns the pass into the goal with one touch: a goal within 5 s."""
    rng = np.random.default_rng([seed, 40])
    side = rng.choice([-1.0, 1.0])
    passer = (rng.uniform(0.4, 0.9), side * rng.uniform(0.75, 0.95))
    ball = (passer[0] + rng.uniform(-0.03, 0.03), passer[1] - side * 0.15)
    receiver = (rng.uniform(0.6, 0.95), -side * rng.uniform(0.0, 0.3), 0.0)
    poses = {"home0": (*passer, -side * math.pi / 2), "home1": receiver}
    match = _match(["pass 1", "receive_deflection"], poses, ball, seed, 5.0)
    match.play(stop_when=lambda m: bool(m.result.goals))
    return bool(match.result.goals) and match.world.kicks[1] >= 1


#: The trials, by tactic name.
TRIALS: dict[str, Callable[[int], bool]] = {f.__name__: f for f in (
    dribble_to_position, dribble_to_region, spin_to_region, charge_ball, position_for_kick,
    position_for_penalty, position_for_start, position_for_loose_ball,
    position_for_deflection, receive_deflection)}

__all__ = ["TRIALS", "held"]
