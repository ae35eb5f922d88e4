"""Motion control: trapezoidal velocity profiles per axis, recombined (§7.1.2).

Each frame the controller solves, from the tracked (predicted) state, the time-optimal
bounded-acceleration, bounded-speed profile to the next waypoint -- ``ruckig`` with
unbounded jerk gives exactly the trapezoid -- and commands the velocity the profile reaches
one frame later. Re-planning every frame from the tracked state closes the loop.

An ``omni`` robot gets that velocity directly (in its own frame). A ``diff`` robot cannot
move sideways: the controller turns the desired field velocity into a forward speed (its
projection on the heading) and a turn rate that brings the heading round to it, and drives
backwards when that is the shorter turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

if TYPE_CHECKING:
    from keepout.sim.robots import RobotKind


@dataclass(frozen=True)
class MotionLimits:
    """What the controller may ask of a robot (SI units)."""

    speed: float  # m/s
    acceleration: float  # m/s^2
    angular_speed: float  # rad/s
    angular_acceleration: float  # rad/s^2
    holonomic: bool

    @classmethod
    def of(cls, kind: RobotKind) -> MotionLimits:
        return cls(
            speed=kind.rated_speed,
            acceleration=kind.rated_acceleration,
            angular_speed=kind.rated_angular_speed,
            angular_acceleration=kind.rated_angular_acceleration,
            holonomic=kind.holonomic,
        )

    def __post_init__(self) -> None:
        for name in ("speed", "acceleration", "angular_speed", "angular_acceleration"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"MotionLimits.{name} must be positive and finite, got {value!r}")


@dataclass(frozen=True)
class MotionConfig:
    """Tuning of the controller.

    Attributes:
        lookahead: time along the profile whose velocity is commanded, s (default one frame).
        arrival_tolerance: closer than this to the final target, stop translating, m (default).
        aim_distance: a diff robot farther than this from its target steers toward it;
            nearer, it only creeps along its heading so that noise cannot spin it, m (default).
        allow_reverse: a diff robot may drive backwards when that is the shorter turn.
    """

    lookahead: float = 1.0 / 30.0
    arrival_tolerance: float = 0.005
    aim_distance: float = 0.06
    allow_reverse: bool = True


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


class MotionController:
    """Velocity commands for one robot from its tracked state and a waypoint."""

    def __init__(self, limits: MotionLimits, config: MotionConfig | None = None) -> None:
        self.limits = limits
        self.config = config if config is not None else MotionConfig()
        self._otg_xy = Ruckig(2)
        self._in_xy = InputParameter(2)
        self._in_xy.synchronization = Synchronization.Phase
        self._traj_xy = Trajectory(2)
        self._otg_th = Ruckig(1)
        self._in_th = InputParameter(1)
        self._in_th.max_velocity = [limits.angular_speed]
        self._in_th.max_acceleration = [limits.angular_acceleration]
        self._traj_th = Trajectory(1)

    def field_velocity(
        self,
        position: np.ndarray,
        velocity: np.ndarray,
        target: np.ndarray,
        target_velocity: np.ndarray | None = None,
    ) -> np.ndarray:
        """Field-frame velocity one lookahead along the trapezoid from the state to ``target``.

        Speed and acceleration limits are shared between the axes in proportion to the
        direction of travel, so the recombined vector respects the robot's limits.
        """
        lim = self.limits
        px, py = float(position[0]), float(position[1])
        vx, vy = float(velocity[0]), float(velocity[1])
        gx, gy = float(target[0]), float(target[1])
        tvx, tvy = (0.0, 0.0) if target_velocity is None else map(float, target_velocity)
        dx, dy = gx - px, gy - py
        dist = math.hypot(dx, dy)
        speed = math.hypot(vx, vy)
        lookahead = self.config.lookahead
        if (
            dist < self.config.arrival_tolerance
            and tvx == 0.0
            and tvy == 0.0
            and speed < lim.acceleration * lookahead
        ):
            return np.zeros(2)
        ux, uy = (dx / dist, dy / dist) if dist > 1e-9 else (0.0, 0.0)
        hx, hy = (vx / speed, vy / speed) if speed > 1e-6 else (0.0, 0.0)
        # each axis gets the share of the limits its part of the motion needs: exact for a
        # straight run; when the velocity points elsewhere, the axes that must brake keep
        # their authority and the recombined vector is capped below
        sx = max(abs(ux), abs(hx), 0.1)
        sy = max(abs(uy), abs(hy), 0.1)
        cx, cy = lim.speed * sx, lim.speed * sy
        inp = self._in_xy
        inp.current_position = [px, py]
        inp.current_velocity = [vx, vy]
        inp.current_acceleration = [0.0, 0.0]
        inp.target_position = [gx, gy]
        inp.target_velocity = [min(max(tvx, -cx), cx), min(max(tvy, -cy), cy)]
        inp.target_acceleration = [0.0, 0.0]
        inp.max_velocity = [cx, cy]
        inp.max_acceleration = [lim.acceleration * sx, lim.acceleration * sy]
        result = self._otg_xy.calculate(inp, self._traj_xy)
        if result not in (Result.Working, Result.Finished):
            raise ValueError(
                f"ruckig could not plan from {[px, py]} {[vx, vy]} to {[gx, gy]}: {result}"
            )
        _, vel, _ = self._traj_xy.at_time(min(lookahead, self._traj_xy.duration))
        ox, oy = vel
        # the recombined vector: at most the rated acceleration and speed
        ex, ey = ox - vx, oy - vy
        most = lim.acceleration * lookahead
        norm = math.hypot(ex, ey)
        if norm > most:
            ox, oy = vx + ex * most / norm, vy + ey * most / norm
        norm = math.hypot(ox, oy)
        if norm > lim.speed:
            ox, oy = ox * lim.speed / norm, oy * lim.speed / norm
        return np.array([ox, oy])

    def turn_rate(self, theta: float, omega: float, heading: float) -> float:
        """Turn rate one lookahead along the angular trapezoid from ``theta`` to ``heading``."""
        lim = self.limits
        inp = self._in_th
        inp.current_position = [theta]
        inp.current_velocity = [float(np.clip(omega, -lim.angular_speed, lim.angular_speed))]
        inp.current_acceleration = [0.0]
        inp.target_position = [theta + _wrap(heading - theta)]
        inp.target_velocity = [0.0]
        inp.target_acceleration = [0.0]
        result = self._otg_th.calculate(inp, self._traj_th)
        if result not in (Result.Working, Result.Finished):
            raise ValueError(f"ruckig could not turn from {theta} to {heading}: {result}")
        t = min(self.config.lookahead, self._traj_th.duration)
        _, vel, _ = self._traj_th.at_time(t)
        return float(vel[0])

    def command(
        self,
        state: np.ndarray,
        target: np.ndarray,
        target_velocity: np.ndarray | None = None,
        heading: float | None = None,
        final: bool = True,
    ) -> np.ndarray:
        """Body velocity ``[vx, vy, omega]`` (robot frame) that drives ``state`` to ``target``.

        ``state`` is ``[x, y, theta, vx, vy, omega]`` (field frame); ``heading`` is the
        orientation wanted on arrival (an omni robot keeps its heading when None; a diff
        robot's heading follows its motion); ``final`` says the target is the end of the path,
        not a waypoint to pass.
        """
        s = np.asarray(state, dtype=float)
        if s.shape != (6,) or not np.isfinite(s).all():
            raise ValueError(f"state must be 6 finite numbers, got {s!r}")
        goal = np.asarray(target, dtype=float)
        if goal.shape != (2,) or not np.isfinite(goal).all():
            raise ValueError(f"target must be 2 finite numbers, got {goal!r}")
        theta, omega = float(s[2]), float(s[5])
        v_field = self.field_velocity(s[:2], s[3:5], goal, target_velocity)
        c, sn = math.cos(theta), math.sin(theta)
        if self.limits.holonomic:
            w = self.turn_rate(theta, omega, theta if heading is None else heading)
            # the command acts while the robot turns: aim it at the mid-frame heading
            mid = theta + 0.5 * w * self.config.lookahead
            cm, sm = math.cos(mid), math.sin(mid)
            return np.array(
                [cm * v_field[0] + sm * v_field[1], -sm * v_field[0] + cm * v_field[1], w]
            )
        return self._diff_command(s, goal, v_field, heading, final, c, sn)

    def _diff_command(
        self,
        s: np.ndarray,
        goal: np.ndarray,
        v_field: np.ndarray,
        heading: float | None,
        final: bool,
        c: float,
        sn: float,
    ) -> np.ndarray:
        theta, omega = float(s[2]), float(s[5])
        dist = float(np.hypot(*(goal - s[:2])))
        forward = c * v_field[0] + sn * v_field[1]
        speed = float(np.hypot(*v_field))
        if dist > self.config.aim_distance or not final:
            if speed > 1e-3:
                aim = math.atan2(v_field[1], v_field[0])
            else:
                aim = math.atan2(goal[1] - s[1], goal[0] - s[0])
            if self.config.allow_reverse and abs(_wrap(aim - theta)) > math.pi / 2:
                aim = _wrap(aim + math.pi)
            w = self.turn_rate(theta, omega, aim)
        elif heading is not None:
            w = self.turn_rate(theta, omega, heading)
        else:
            w = self.turn_rate(theta, omega, theta)
        # only the part of the wanted velocity along the heading can be produced; when facing
        # far from it, wait for the turn rather than sliding off course
        misalignment = (
            abs(_wrap(math.atan2(v_field[1], v_field[0]) - theta)) if speed > 1e-3 else 0.0
        )
        if min(misalignment, math.pi - misalignment) > math.radians(60):
            forward *= 0.25
        return np.array([forward, 0.0, w])


def wheel_command(kind: RobotKind, body_velocity: np.ndarray) -> np.ndarray:
    """Wheel speeds (rad/s) for a body velocity, scaled down together to the motor limit."""
    return kind.saturate(kind.body_to_wheels(body_velocity))
