"""The kicker and the dribbler: forces on the ball between ``mj_step1`` and ``mj_step2``.

Each robot's front (its heading, +x of its body) carries a kicker and a dribbler bar, as on
the CMDragons' omni robots (thesis §7.1.1, Figure 7.2(b)). Both act only when the ball is
*at the front*: its centre ahead of the hull, within ``reach`` of touching it and within
``half_width`` of the heading line, on the floor. Both act through ``xfrc_applied`` (a
force at the ball's centre, the reaction on the robot), so MuJoCo's contacts, friction and
integrator handle everything else -- the ball stays a free body that walls and robots hit.

* **Kicker**: a robot whose command asks ``kick_speed`` > 0 fires once the ball is at its
  front: one step's impulse that brings the ball to ``kick_speed`` along the heading turned
  by a random error (normal, ``kick_direction_sigma``, drawn from a pool the caller fills
  from an explicit numpy Generator). The request is then cleared (a kick is one shot) and
  the robot's kick count goes up, which is how a tactic learns that its kick happened. The
  ball leaves without spin, so it slides (friction ``mu g``, about 5 m/s^2) until it rolls
  at 5/7 of its speed, then rolls at the rolling deceleration (a few tenths of m/s^2).
* **Dribbler**: a robot whose command asks ``dribble`` > 0 pulls the ball back into its
  front and centres it, with bounded forces: the net effect of the bar's back-spin against
  the floor. The bound is what loses the ball: a hard stop (the ball needs more pull than
  ``dribble_pull_max`` to decelerate with the robot), a sharp turn (more centripetal force
  than the pull, or more sideways force than ``dribble_lateral_max``), or an opponent's
  push; once the ball is out of the front zone the dribbler no longer acts.

The parameters live in one float array (:func:`handling_parameters`, slots ``P_*``) so the
compiled step reads them without Python objects.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from keepout.settings import check_fields

# slots of the parameter array
(P_KICK_LIMIT, P_KICK_SIGMA, P_REACH, P_HALF_WIDTH, P_PULL, P_PULL_MAX, P_DAMPING,
 P_CENTRING, P_LATERAL_MAX, P_BALL_RADIUS, P_BALL_MASS, P_DT) = range(12)
N_PARAMETERS = 12


@dataclass(frozen=True)
class BallHandling:
    """The kicker's and the dribbler's settings (SI units).

    Attributes:
        kick_limit: the fastest kick, m/s (the thesis's robots; current rules cap 6.5 m/s).
        kick_direction_sigma: standard deviation of a kick's direction error, rad.
        reach: how far in front of touching the hull the ball still counts as at the
            front, m.
        half_width: how far off the heading line it still counts, m (the bar's half length).
        dribble_pull: the dribbler's steady pull towards the hull at full level, N.
        dribble_pull_max: the most it pulls (with the damping), N: 0.12 N holds the 46 g
            ball through 2.6 m/s^2 of deceleration, less than a hard stop.
        dribble_damping: pull per m/s of the ball moving away from the bar, N s/m.
        dribble_centring: sideways spring towards the heading line, N/m.
        dribble_lateral_max: the most sideways force, N.
    """

    kick_limit: float = 5.0
    kick_direction_sigma: float = float(np.deg2rad(2.0))
    reach: float = 0.025
    half_width: float = 0.035
    dribble_pull: float = 0.06
    dribble_pull_max: float = 0.12
    dribble_damping: float = 0.5
    dribble_centring: float = 3.0
    dribble_lateral_max: float = 0.08

    def __post_init__(self) -> None:
        check_fields(self)
        for name in ("kick_limit", "reach", "half_width", "dribble_pull_max"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        for name in ("kick_direction_sigma", "dribble_pull", "dribble_damping",
                     "dribble_centring", "dribble_lateral_max"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name)!r}")
        if self.kick_limit > 6.5:
            raise ValueError(f"kick_limit {self.kick_limit} m/s is above the rules' 6.5 m/s")


def handling_parameters(handling: BallHandling, ball_radius: float, ball_mass: float,
                        dt: float) -> np.ndarray:
    """The parameter array :func:`handle_ball` reads."""
    p = np.empty(N_PARAMETERS)
    p[P_KICK_LIMIT], p[P_KICK_SIGMA] = handling.kick_limit, handling.kick_direction_sigma
    p[P_REACH], p[P_HALF_WIDTH] = handling.reach, handling.half_width
    p[P_PULL], p[P_PULL_MAX] = handling.dribble_pull, handling.dribble_pull_max
    p[P_DAMPING], p[P_CENTRING] = handling.dribble_damping, handling.dribble_centring
    p[P_LATERAL_MAX] = handling.dribble_lateral_max
    p[P_BALL_RADIUS], p[P_BALL_MASS], p[P_DT] = ball_radius, ball_mass, dt
    return p


def check_kicks(kick_speed: np.ndarray, names: tuple[str, ...], limit: float) -> None:
    """A clear error for a kick faster than the kicker can (before anything is stepped)."""
    for name, speed in zip(names, kick_speed.tolist(), strict=True):
        if not (math.isfinite(speed) and 0.0 <= speed <= limit):
            raise ValueError(f"kick speed {speed!r} m/s of {name!r} is outside the kicker's "
                             f"range [0, {limit}] m/s")


@numba.njit(cache=True)
def at_front(qpos: np.ndarray, robot_qpos: np.ndarray, robot: int, radius: float,
             ball_qpos: int, params: np.ndarray) -> tuple[bool, float, float, float, float]:
    """Whether the ball is at ``robot``'s front; also its offsets along and across the
    heading from touching (m) and the heading's unit vector."""
    x, y = qpos[robot_qpos[robot, 0]], qpos[robot_qpos[robot, 1]]
    theta = qpos[robot_qpos[robot, 2]]
    c, s = math.cos(theta), math.sin(theta)
    rx, ry = qpos[ball_qpos] - x, qpos[ball_qpos + 1] - y
    along = rx * c + ry * s - (radius + params[P_BALL_RADIUS])
    across = -rx * s + ry * c
    on_floor = qpos[ball_qpos + 2] < 2.0 * params[P_BALL_RADIUS]
    inside = (on_floor and -params[P_BALL_RADIUS] < along < params[P_REACH]
              and abs(across) < params[P_HALF_WIDTH])
    return inside, along, across, c, s


@numba.njit(cache=True)
def handle_ball(qpos: np.ndarray, qvel: np.ndarray, xfrc: np.ndarray, robot_qpos: np.ndarray,
                robot_qvel: np.ndarray, robot_body: np.ndarray, radii: np.ndarray,
                ball_qpos: int, ball_qvel: int, ball_body: int, kick_speed: np.ndarray,
                dribble: np.ndarray, kicks: np.ndarray, noise: np.ndarray, cursor: np.ndarray,
                params: np.ndarray) -> None:
    """One physics step's kicker and dribbler forces into ``xfrc`` (``data.xfrc_applied``)
    for every robot; call between ``mj_step1`` and ``mj_step2``.

    ``kick_speed`` and ``dribble`` are per robot (the command record's columns); a kick
    that fires zeroes its ``kick_speed`` and adds one to ``kicks[robot]``; each kick takes
    ``noise[cursor[0]]`` (standard normal) and advances the cursor, wrapping round.
    """
    xfrc[ball_body, 0] = 0.0
    xfrc[ball_body, 1] = 0.0
    for i in range(robot_body.shape[0]):
        xfrc[robot_body[i], 0] = 0.0
        xfrc[robot_body[i], 1] = 0.0
    mass, dt = params[P_BALL_MASS], params[P_DT]
    bvx, bvy = qvel[ball_qvel], qvel[ball_qvel + 1]
    for i in range(robot_body.shape[0]):
        if kick_speed[i] <= 0.0 and dribble[i] <= 0.0:
            continue
        inside, along, across, c, s = at_front(qpos, robot_qpos, i, radii[i], ball_qpos,
                                               params)
        if not inside:
            continue
        fx, fy = 0.0, 0.0
        if kick_speed[i] > 0.0:
            error = params[P_KICK_SIGMA] * noise[cursor[0]]
            cursor[0] = (cursor[0] + 1) % noise.shape[0]
            speed = min(kick_speed[i], params[P_KICK_LIMIT])
            kc, ks = math.cos(error), math.sin(error)
            dx, dy = c * kc - s * ks, s * kc + c * ks
            fx = mass * (speed * dx - bvx) / dt
            fy = mass * (speed * dy - bvy) / dt
            kick_speed[i] = 0.0
            kicks[i] += 1
        else:
            level = dribble[i]
            # the bar's velocity where the ball touches it (the robot turns about its centre)
            omega = qvel[robot_qvel[i, 2]]
            reach = radii[i] + params[P_BALL_RADIUS] + along
            px = qvel[robot_qvel[i, 0]] - omega * (reach * s + across * c)
            py = qvel[robot_qvel[i, 1]] + omega * (reach * c - across * s)
            rvx, rvy = bvx - px, bvy - py
            v_along, v_across = rvx * c + rvy * s, -rvx * s + rvy * c
            pull = -level * params[P_PULL] - params[P_DAMPING] * v_along
            pull = min(0.0, max(-level * params[P_PULL_MAX], pull))
            side = -params[P_CENTRING] * across - params[P_DAMPING] * v_across
            limit = level * params[P_LATERAL_MAX]
            side = min(limit, max(-limit, side))
            fx, fy = pull * c - side * s, pull * s + side * c
        xfrc[ball_body, 0] += fx
        xfrc[ball_body, 1] += fy
        xfrc[robot_body[i], 0] -= fx
        xfrc[robot_body[i], 1] -= fy


# -- the task's parameter array -----------------------------------------------------------
# The engine hands its frame one float array of the task's (``referee_params``); the soccer
# task lays the referee's numbers, the ball handling's and the per-robot layout out in it,
# so the engine's ball hook and the referee read the same array (kick counts and the noise
# cursor are written back into it). Slots, from the start:
T_REFEREE = 0  # 7: :mod:`keepout.soccer.referee`'s parameters
T_REFEREE_STATE = 7  # 3: its state (the stuck ball's anchor)
T_GOALS = 10  # 2: sensordata addresses of the west and east goal sensors
T_HANDLING = 12  # N_PARAMETERS: :func:`handling_parameters`
T_BALL_BODY = T_HANDLING + N_PARAMETERS
T_BALL_QVEL = T_BALL_BODY + 1
T_ROBOTS = T_BALL_QVEL + 1  # then the robot count, and per robot (n each): body, radius,
# kicks, qvel x, qvel y, qvel yaw; then the noise pool, its cursor, and the marker
HANDLING_MARKER = 2002.0


def task_layout(n_robots: int, pool: int) -> dict[str, slice | int]:
    """Where each part of the task's parameter array lies, for ``n_robots`` robots and a
    noise pool of ``pool`` draws."""
    base = T_ROBOTS + 1
    return {"bodies": slice(base, base + n_robots),
            "radii": slice(base + n_robots, base + 2 * n_robots),
            "kicks": slice(base + 2 * n_robots, base + 3 * n_robots),
            "qvel": slice(base + 3 * n_robots, base + 6 * n_robots),
            "noise": slice(base + 6 * n_robots, base + 6 * n_robots + pool),
            "cursor": base + 6 * n_robots + pool, "size": base + 6 * n_robots + pool + 2}


@numba.njit(cache=True)
def handle_ball_in_task(qpos: np.ndarray, qvel: np.ndarray, xfrc: np.ndarray,
                        qpos_index: np.ndarray, ball_qpos: int, record: np.ndarray,
                        params: np.ndarray) -> None:
    """:func:`handle_ball` with everything but MuJoCo's arrays and the command record read
    from the task's parameter array (:func:`task_layout`); nothing when the array does not
    end in :data:`HANDLING_MARKER` (a task without ball handling)."""
    if params.shape[0] < T_ROBOTS + 2 or params[params.shape[0] - 1] != HANDLING_MARKER:
        return
    n = int(params[T_ROBOTS])
    base = T_ROBOTS + 1
    bodies = params[base:base + n].astype(np.int64)
    radii = params[base + n:base + 2 * n]
    kicks = params[base + 2 * n:base + 3 * n]
    robot_qvel = params[base + 3 * n:base + 6 * n].astype(np.int64).reshape((n, 3))
    end = params.shape[0] - 2
    noise = params[base + 6 * n:end]
    cursor = np.array([int(params[end])])
    kick_speed, dribble = record["kick_speed"], record["dribble"]
    before = kicks.copy()
    counts = np.zeros(n, dtype=np.int64)
    handle_ball(qpos, qvel, xfrc, qpos_index, robot_qvel, bodies, radii, ball_qpos,
                int(params[T_BALL_QVEL]), int(params[T_BALL_BODY]), kick_speed, dribble,
                counts, noise, cursor, params[T_HANDLING:T_HANDLING + N_PARAMETERS])
    for i in range(n):
        kicks[i] = before[i] + counts[i]
    params[end] = cursor[0]


__all__ = ["HANDLING_MARKER", "BallHandling", "check_kicks", "handle_ball",
           "handle_ball_in_task", "handling_parameters", "task_layout"]
