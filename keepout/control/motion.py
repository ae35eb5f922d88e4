"""Motion control: trapezoidal velocity profiles per axis, recombined (§7.1.2).

Each frame the controller solves, from the tracked (predicted) state, the time-optimal
bounded-acceleration, bounded-speed profile to the next waypoint -- ``ruckig`` with
unbounded jerk gives exactly the trapezoid -- and commands the velocity the profile reaches
one frame later. Re-planning every frame from the tracked state closes the loop.

An ``omni`` robot gets that velocity directly (in its own frame). A ``diff`` robot cannot
move sideways: it turns to face its waypoint (backwards when that is the shorter turn) and
drives at the desired velocity's projection on its heading, slowed while it is far off the
way so that it turns before it drives. Its trapezoids are planned at the braking it
achieves, and to passing speeds it can reach by the waypoint (:data:`DIFF_PLAN_SHARE`,
:func:`xy_request`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numba
import numpy as np

from keepout.compiled import hypot
from keepout.control.ruckig_bridge import FINISHED, WORKING, result_name, trapezoid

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

    def numbers(self) -> np.ndarray:
        """``[speed, acceleration, angular_speed, angular_acceleration, holonomic]`` for the
        kernels."""
        return np.array([self.speed, self.acceleration, self.angular_speed,
                         self.angular_acceleration, float(self.holonomic)])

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
        turn_drift: how far a diff robot may slide across the wanted direction while it
            turns to it; it drives slower the farther off it heads, m (default).
    """

    lookahead: float = 1.0 / 30.0
    arrival_tolerance: float = 0.005
    aim_distance: float = 0.06
    allow_reverse: bool = True
    turn_drift: float = 0.01

    def __post_init__(self) -> None:
        for name in ("lookahead", "arrival_tolerance", "aim_distance", "turn_drift"):
            value = getattr(self, name)
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"MotionConfig.{name} must be positive and finite, got {value!r}")

    def numbers(self) -> np.ndarray:
        """``[lookahead, arrival_tolerance, aim_distance, allow_reverse, turn_drift]`` for
        the kernels."""
        return np.array([self.lookahead, self.arrival_tolerance, self.aim_distance,
                         float(self.allow_reverse), self.turn_drift])


#: the share of its rated acceleration a diff robot's trapezoids plan with. Re-planned each
#: frame from the predicted state, a command ramps by one lookahead's worth of acceleration
#: from where the wheels have got to, and the wheels lag it, so a diff robot brakes at about
#: 80% of the rating (1.6 of 2 m/s^2): a profile planned at the full rating is late every
#: frame and overshoots its target by centimetres -- into a wall, when the target is near one.
DIFF_PLAN_SHARE = 0.75


@numba.njit(cache=True)
def wrap(angle: float) -> float:
    """An angle wrapped to [-pi, pi), rad."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


# -- kernels: the controller's arithmetic around its two ruckig calls ------------------------
# ``limits`` is MotionLimits.numbers() and ``settings`` MotionConfig.numbers(); the compiled
# agent frame calls these inside its own kernels, the controller calls them one by one.


@numba.njit(cache=True)
def xy_request(
    px: float, py: float, vx: float, vy: float, gx: float, gy: float, tvx: float, tvy: float,
    limits: np.ndarray, settings: np.ndarray, request: np.ndarray,
) -> bool:
    """The per-axis trapezoid problem from the state to ``(gx, gy)``: writes ruckig's inputs
    ``[px, py, vx, vy, gx, gy, tvx, tvy, vmax_x, vmax_y, amax_x, amax_y]`` to ``request``;
    False when the robot has arrived and should simply stop.

    Speed and acceleration limits are shared between the axes in proportion to the
    direction of travel, so the recombined vector respects the robot's limits: each axis
    gets the share its part of the motion needs (exact for a straight run); when the
    velocity points elsewhere, the axes that must brake keep their authority. A diff robot
    plans at :data:`DIFF_PLAN_SHARE` of its acceleration, and a passing speed it cannot
    reach by the waypoint is cut to one it can.
    """
    speed_limit, acceleration = limits[0], limits[1]
    dx, dy = gx - px, gy - py
    dist = hypot(dx, dy)
    speed = hypot(vx, vy)
    if (dist < settings[1] and tvx == 0.0 and tvy == 0.0
            and speed < acceleration * settings[0]):
        return False
    ux, uy = (dx / dist, dy / dist) if dist > 1e-9 else (0.0, 0.0)
    hx, hy = (vx / speed, vy / speed) if speed > 1e-6 else (0.0, 0.0)
    sx = max(abs(ux), abs(hx), 0.1)
    sy = max(abs(uy), abs(hy), 0.1)
    cx, cy = speed_limit * sx, speed_limit * sy
    plan_acceleration = acceleration
    if limits[4] == 0.0:
        plan_acceleration = DIFF_PLAN_SHARE * acceleration
        # a passing speed it cannot reach by the waypoint, the time-optimal profile would
        # reach by first backing off for a run-up: a diff robot cannot do that sideways
        closing = max(vx * ux + vy * uy, 0.0)
        reach = math.sqrt(closing * closing + 2.0 * plan_acceleration * dist)
        wanted = hypot(tvx, tvy)
        if wanted > reach:
            tvx, tvy = tvx * reach / wanted, tvy * reach / wanted
    request[0], request[1], request[2], request[3] = px, py, vx, vy
    request[4], request[5] = gx, gy
    request[6] = min(max(tvx, -cx), cx)
    request[7] = min(max(tvy, -cy), cy)
    request[8], request[9] = cx, cy
    request[10], request[11] = plan_acceleration * sx, plan_acceleration * sy
    return True


@numba.njit(cache=True)
def xy_limit(
    vx: float, vy: float, ox: float, oy: float, limits: np.ndarray, settings: np.ndarray
) -> tuple[float, float]:
    """The recombined profile velocity ``(ox, oy)`` held to the rated acceleration (from the
    current ``(vx, vy)``, over one lookahead) and the rated speed."""
    speed_limit, acceleration = limits[0], limits[1]
    ex, ey = ox - vx, oy - vy
    most = acceleration * settings[0]
    norm = hypot(ex, ey)
    if norm > most:
        ox, oy = vx + ex * most / norm, vy + ey * most / norm
    norm = hypot(ox, oy)
    if norm > speed_limit:
        ox, oy = ox * speed_limit / norm, oy * speed_limit / norm
    return ox, oy


@numba.njit(cache=True)
def turn_goal(
    px: float, py: float, theta: float, gx: float, gy: float, fx: float, fy: float,
    heading: float, final: bool, limits: np.ndarray, settings: np.ndarray,
) -> float:
    """The orientation the angular trapezoid aims at, unwrapped next to ``theta`` (rad).

    ``heading`` is the one wanted on arrival (NaN: none). An omni robot turns to it or keeps
    ``theta``. A diff robot farther than ``aim_distance`` from its target faces it -- the
    line of sight, not the wanted velocity ``(fx, fy)``, which is mostly the velocity it
    already has, so that aiming along it the heading lags the way to go and the robot runs
    wide; within ``aim_distance`` of a waypoint it passes, it faces along ``(fx, fy)``
    (which leads on past it); backwards when that is the shorter turn and allowed. Nearer
    its final target it turns to ``heading`` or holds still.
    """
    if limits[4] != 0.0:
        aim = theta if math.isnan(heading) else heading
    elif hypot(gx - px, gy - py) > settings[2] or not final:
        if hypot(gx - px, gy - py) > settings[2] or hypot(fx, fy) <= 1e-3:
            aim = math.atan2(gy - py, gx - px)
        else:
            aim = math.atan2(fy, fx)
        if settings[3] != 0.0 and abs(wrap(aim - theta)) > math.pi / 2:
            aim = wrap(aim + math.pi)
    elif not math.isnan(heading):
        aim = heading
    else:
        aim = theta
    return theta + wrap(aim - theta)


@numba.njit(cache=True)
def body_velocity(
    theta: float, fx: float, fy: float, w: float, limits: np.ndarray, settings: np.ndarray,
    body: np.ndarray,
) -> None:
    """Robot-frame ``[vx, vy, omega]`` for field velocity ``(fx, fy)`` and turn rate ``w``.

    Omni: the field velocity rotated at the mid-frame heading (the command acts while the
    robot turns). Diff: only the part along the heading can be produced, and when the wanted
    direction is far from it the robot slows so that it slides no more than ``turn_drift``
    across it before the turn is done, rather than sliding off course.
    """
    if limits[4] != 0.0:
        mid = theta + 0.5 * w * settings[0]
        cm, sm = math.cos(mid), math.sin(mid)
        body[0] = cm * fx + sm * fy
        body[1] = -sm * fx + cm * fy
        body[2] = w
        return
    forward = math.cos(theta) * fx + math.sin(theta) * fy
    misalignment = abs(wrap(math.atan2(fy, fx) - theta)) if hypot(fx, fy) > 1e-3 else 0.0
    off = min(misalignment, math.pi - misalignment)
    if off > 1e-6:
        # turning through ``off`` at the rated angular acceleration takes sqrt(2 off / a),
        # and meanwhile the robot slides across the wanted direction at forward * sin(off)
        # (on average half that): hold that sideways slide to ``turn_drift``
        align = math.sqrt(2.0 * off / limits[3])
        most = 2.0 * settings[4] / (math.sin(off) * align)
        forward = min(max(forward, -most), most)
    body[0] = forward
    body[1] = 0.0
    body[2] = w


class MotionController:
    """Velocity commands for one robot from its tracked state and a waypoint."""

    def __init__(self, limits: MotionLimits, config: MotionConfig | None = None) -> None:
        self.limits = limits
        self.config = config if config is not None else MotionConfig()
        self.limit_numbers = limits.numbers()
        self.setting_numbers = self.config.numbers()
        self._request = np.empty(12)

    def _field_velocity(
        self, px: float, py: float, vx: float, vy: float, gx: float, gy: float,
        tvx: float, tvy: float,
    ) -> tuple[float, float]:
        request = self._request
        if not xy_request(px, py, vx, vy, gx, gy, tvx, tvy, self.limit_numbers,
                          self.setting_numbers, request):
            return 0.0, 0.0
        ox, oy = self.solve_xy(request)
        return xy_limit(vx, vy, ox, oy, self.limit_numbers, self.setting_numbers)

    def solve_xy(self, request: np.ndarray) -> tuple[float, float]:
        """ruckig's time-optimal trapezoids for an :func:`xy_request` (through the compiled
        bridge, :func:`~keepout.control.ruckig_bridge.trapezoid`); the velocity one
        lookahead along them (the end state's when they are shorter)."""
        velocity = np.empty(2)
        result = trapezoid(request, self.config.lookahead, True, velocity)
        if result != WORKING and result != FINISHED:
            px, py, vx, vy, gx, gy = request[:6].tolist()
            raise ValueError(f"ruckig could not plan from {[px, py]} {[vx, vy]} to "
                             f"{[gx, gy]}: {result_name(result)}")
        return float(velocity[0]), float(velocity[1])

    def solve_turn(self, theta: float, omega: float, goal: float) -> float:
        """ruckig's angular trapezoid from ``theta`` turning at ``omega`` to rest at ``goal``
        (already unwrapped next to ``theta``); the turn rate one lookahead along it."""
        most = self.limits.angular_speed
        turn = np.array([theta, min(max(omega, -most), most), goal, 0.0, most,
                         self.limits.angular_acceleration])
        velocity = np.empty(1)
        result = trapezoid(turn, self.config.lookahead, False, velocity)
        if result != WORKING and result != FINISHED:
            raise ValueError(f"ruckig could not turn from {theta} to {goal}: "
                             f"{result_name(result)}")
        return float(velocity[0])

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
        px, py, theta, vx, vy, omega = _finite_floats("state", state, 6)
        gx, gy = _finite_floats("target", target, 2)
        tvx, tvy = (0.0, 0.0) if target_velocity is None else map(float, target_velocity)
        fx, fy = self._field_velocity(px, py, vx, vy, gx, gy, tvx, tvy)
        lim, cfg = self.limit_numbers, self.setting_numbers
        wanted = math.nan if heading is None else float(heading)
        goal = turn_goal(px, py, theta, gx, gy, fx, fy, wanted, final, lim, cfg)
        w = self.solve_turn(theta, omega, goal)
        body = np.empty(3)
        body_velocity(theta, fx, fy, w, lim, cfg, body)
        return body


def _finite_floats(name: str, value: np.ndarray, n: int) -> list[float]:
    """``value`` as ``n`` Python floats; a ValueError names it when the shape or a number
    is wrong."""
    array = np.asarray(value, dtype=float)
    if array.shape != (n,):
        raise ValueError(f"{name} must be {n} finite numbers, got {value!r}")
    floats = array.tolist()
    if not all(map(math.isfinite, floats)):
        raise ValueError(f"{name} must be {n} finite numbers, got {value!r}")
    return floats


@numba.njit(cache=True)
def drive_wheels(
    body: np.ndarray, wheel_matrix: np.ndarray, wheel_pinv: np.ndarray, max_speed: float,
    wheels: np.ndarray, executed: np.ndarray,
) -> None:
    """Wheel speeds for a body velocity, scaled down together to the motor limit, and the
    body velocity those wheels produce (what the tracker's response model replays)."""
    peak = 0.0
    for i in range(wheel_matrix.shape[0]):
        wheels[i] = (wheel_matrix[i, 0] * body[0] + wheel_matrix[i, 1] * body[1]
                     + wheel_matrix[i, 2] * body[2])
        peak = max(peak, abs(wheels[i]))
    if peak > max_speed:
        for i in range(wheels.shape[0]):
            wheels[i] *= max_speed / peak
    for j in range(3):
        total = 0.0
        for i in range(wheels.shape[0]):
            total += wheel_pinv[j, i] * wheels[i]
        executed[j] = total
