"""Keepout's referee: when a trial ends and what each side is paid (§6.1.2, §6.4.2).

The referee sees the true state, not either agent's view.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numba
import numpy as np

from keepout.compiled import hypot
from keepout.engine.referee import compiled_referee
from keepout.task.config import KeepoutConfig


class Outcome(enum.Enum):
    SCORED = "scored"  #: the attacker reached the circle: attacker +1, defender -1
    TIMEOUT = "timeout"  #: the time limit passed: 0 to both
    COLLISION = "collision"  #: they collided with the defender nearer the circle: 0 to both


@dataclass(frozen=True)
class Payoff:
    """Rewards paid at the end of a trial; keepout has no others."""

    attacker: float
    defender: float


PAYOFFS = {
    Outcome.SCORED: Payoff(attacker=1.0, defender=-1.0),
    Outcome.TIMEOUT: Payoff(attacker=0.0, defender=0.0),
    Outcome.COLLISION: Payoff(attacker=0.0, defender=0.0),
}


def judge(
    attacker_xy: np.ndarray,
    defender_xy: np.ndarray,
    touching: bool,
    time: float,
    config: KeepoutConfig,
) -> Outcome | None:
    """The outcome if the trial ends now, else None.

    The attacker scores when its centre is inside the circle. With the collision rule on,
    touching robots end the trial when the defender is nearer the centre than the attacker
    (it stands between the attacker and the circle).
    """
    return OUTCOMES[referee(float(attacker_xy[0]), float(attacker_xy[1]), float(defender_xy[0]),
                            float(defender_xy[1]), bool(touching), float(time),
                            config.circle_radius, config.collision_rule, config.time_limit)]


OUTCOMES = (None, Outcome.SCORED, Outcome.COLLISION, Outcome.TIMEOUT)  # by :func:`referee` code


@numba.njit(cache=True)
def referee(attacker_x: float, attacker_y: float, defender_x: float, defender_y: float,
            touching: bool, time: float, circle_radius: float, collision_rule: bool,
            time_limit: float) -> int:
    """:func:`judge`'s ruling as an index into ``OUTCOMES``, for compiled callers (the fused
    frames), so that both paths rule with the same arithmetic (positions m, time s)."""
    attacker_distance = hypot(attacker_x, attacker_y)
    if attacker_distance <= circle_radius:
        return 1
    if collision_rule and touching and hypot(defender_x, defender_y) < attacker_distance:
        return 2
    if time >= time_limit - 1e-9:
        return 3
    return 0


@compiled_referee
def keepout_referee(time, poses, n_robots, ball, sensordata, n_sensors, params, n_params):  # noqa: ARG001
    """:func:`referee` as the engine calls it (:mod:`keepout.engine.referee`): the world's
    first robot is the attacker, the second the defender; ``params`` is
    :func:`referee_params`."""
    p = numba.carray(poses, (n_robots, 3))
    rules = numba.carray(params, n_params)
    touching = numba.carray(sensordata, n_sensors)[int(rules[3])] > 0
    return referee(p[0, 0], p[0, 1], p[1, 0], p[1, 1], touching, time, rules[0],
                   rules[1] != 0.0, rules[2])


def referee_params(config: KeepoutConfig, touch_sensor: int) -> list[float]:
    """:func:`keepout_referee`'s parameters: the rules, and the sensordata address of the
    two robots' contact sensor."""
    return [config.circle_radius, float(config.collision_rule), config.time_limit,
            float(touch_sensor)]


def discounted_return(outcome: Outcome, time: float, config: KeepoutConfig) -> float:
    """The attacker's discounted reward of a trial that ended at ``time`` seconds."""
    return PAYOFFS[outcome].attacker * config.discount**time
