"""The agent: one robot's column tracker -> navigator -> motion control, once a frame.

Each frame it folds in the observations that have arrived (delayed by the observation
latency), predicts its own robot to the moment the command being computed will land (the
command latency later), plans with ERRT around the other robots as it tracks them --
extrapolated to that moment, which is all it can know of them -- and turns the first leg of
the plan into wheel speeds. The loop around it belongs to the caller::

    agents = {name: RobotController(name, world.kind(name), world.config, world.field, rng) ...}
    observations = world.reset(poses=...)
    while ...:
        commands = {n: a.step(observations, world.time) for n, a in agents.items()}
        observations = world.step_frame(commands)

Speed: every robot runs this every frame, and Python's cost per call dwarfs the arithmetic.
So by default a frame is one compiled call, :func:`agent_frame`, on the tracker's,
navigator's and controller's own arrays, built from the same kernels those objects use; it
reaches ruckig through :mod:`~keepout.control.ruckig_bridge`. The tests hold it to the frame
through the objects' public methods and ruckig's Python binding (``tests/oracles/controller.py``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numba
import numpy as np
from numba.experimental import structref

from keepout.compiled import (
    BundleType,
    define_bundle,
    held_bundle,
    hold_bundle,
    hypot,
    recurring_array,
)
from keepout.control.errt import ERRTConfig, Navigator, Plan, plan_path
from keepout.control.motion import (
    MotionConfig,
    MotionController,
    MotionLimits,
    body_velocity,
    drive_wheels,
    turn_goal,
    xy_limit,
    xy_request,
)
from keepout.control.ruckig_bridge import FINISHED, WORKING, result_name, trapezoid
from keepout.control.tracker import (
    Estimate,
    ObservationLike,
    Tracker,
    TrackerArrays,
    TrackerConfig,
    extrapolate_mean_into,
    predict_mean_into,
)

if TYPE_CHECKING:
    from keepout.sim.config import FieldGeometry, WorldConfig
    from keepout.sim.robots import RobotKind

# slots of RobotController.goal, the command as the kernels read it: the mode (the command
# record's, keepout.engine.command.CommandMode: 0 stop, 1 go to a pose, 2 hold a velocity),
# the target, its heading, the heading an omni robot keeps on the way, the velocity to hold
GOAL_MODE, GOAL_X, GOAL_Y, GOAL_HEADING, GOAL_HOLD, GOAL_VX, GOAL_VY, GOAL_OMEGA = range(8)
MODE_STOP, MODE_POSE, MODE_VELOCITY = 0.0, 1.0, 2.0
# slots of RobotController._request past ruckig's twelve xy inputs: the leg the frame drives
_WX, _WY, _LEG_HEADING, _FINAL, _TURN_GOAL = range(12, 17)


# -- kernels ---------------------------------------------------------------------------------


@numba.njit(cache=True)
def leg(path: np.ndarray, m: int, reached: bool, limits: np.ndarray) -> tuple[
    float, float, float, float, bool
]:
    """The first leg of a path of ``m`` points: waypoint, the velocity to pass it with, and
    whether it ends the path (then the velocity is zero).

    Passing speed: what still allows stopping at the end of the path, reduced by the turn
    the path takes at the waypoint. An omni robot passes in the direction of the next leg; a
    diff robot, which cannot change its direction of travel on the spot, along the way in
    (it turns there), so that its trapezoid is a straight run to the waypoint.
    """
    if m <= 2:
        return path[m - 1, 0], path[m - 1, 1], 0.0, 0.0, reached
    wx, wy = path[1, 0], path[1, 1]
    ox, oy = path[2, 0] - wx, path[2, 1] - wy
    out_len = hypot(ox, oy)
    ix, iy = wx - path[0, 0], wy - path[0, 1]
    in_len = hypot(ix, iy)
    if out_len < 1e-9:
        return wx, wy, 0.0, 0.0, False
    remaining = out_len
    for k in range(2, m - 1):
        remaining += hypot(path[k + 1, 0] - path[k, 0], path[k + 1, 1] - path[k, 1])
    speed = min(limits[0], math.sqrt(2 * limits[1] * remaining))
    if in_len > 1e-9:
        cos_turn = (ix * ox + iy * oy) / (in_len * out_len)
        if cos_turn < 0.95:
            speed *= max(0.0, cos_turn) * 0.5 + 0.1
        if limits[4] == 0.0:  # a diff robot passes along its way in and turns there
            return wx, wy, ix / in_len * speed, iy / in_len * speed, False
    return wx, wy, ox / out_len * speed, oy / out_len * speed, False


@numba.njit(cache=True)
def field_velocity(
    predicted: np.ndarray, solved: bool, ox: float, oy: float, limits: np.ndarray,
    motion: np.ndarray,
) -> tuple[float, float]:
    """The xy solve's velocity (``ox, oy``) held to the limits; zero when stopping."""
    if not solved:
        return 0.0, 0.0
    return xy_limit(predicted[3], predicted[4], ox, oy, limits, motion)


@numba.njit(cache=True)
def aim_frame(
    predicted: np.ndarray, request: np.ndarray, solved: bool, ox: float, oy: float,
    limits: np.ndarray, motion: np.ndarray,
) -> float:
    """A diff robot's orientation to turn to, which follows the xy solve."""
    fx, fy = field_velocity(predicted, solved, ox, oy, limits, motion)
    return turn_goal(predicted[0], predicted[1], predicted[2], request[_WX], request[_WY],
                     fx, fy, request[_LEG_HEADING], request[_FINAL] != 0.0, limits, motion)


@numba.njit(cache=True)
def finish_frame(
    predicted: np.ndarray, solved: bool, ox: float, oy: float, w: float, limits: np.ndarray,
    motion: np.ndarray, wheel_matrix: np.ndarray, wheel_pinv: np.ndarray,
    max_wheel_speed: float, wheels: np.ndarray, executed: np.ndarray,
) -> None:
    """The body command for the xy solve and turn rate ``w``, as saturated wheel speeds and
    the body velocity they produce."""
    fx, fy = field_velocity(predicted, solved, ox, oy, limits, motion)
    body = np.empty(3)
    body_velocity(predicted[2], fx, fy, w, limits, motion, body)
    drive_wheels(body, wheel_matrix, wheel_pinv, max_wheel_speed, wheels, executed)


@numba.njit(cache=True)
def velocity_frame(
    predicted: np.ndarray, goal: np.ndarray, limits: np.ndarray, motion: np.ndarray,
    wheel_matrix: np.ndarray, wheel_pinv: np.ndarray, max_wheel_speed: float,
    wheels: np.ndarray, executed: np.ndarray,
) -> None:
    """A held velocity (``goal``'s field velocity and turn rate), approached from the
    predicted one by at most the rated accelerations over the lookahead and held to the
    rated speeds, as saturated wheel speeds and the body velocity they produce. No plan:
    the caller steers."""
    horizon = motion[0]
    dvx, dvy = goal[GOAL_VX] - predicted[3], goal[GOAL_VY] - predicted[4]
    change, most = hypot(dvx, dvy), limits[1] * horizon
    if change > most:
        dvx, dvy = dvx * most / change, dvy * most / change
    fx, fy = predicted[3] + dvx, predicted[4] + dvy
    speed = hypot(fx, fy)
    if speed > limits[0]:
        fx, fy = fx * limits[0] / speed, fy * limits[0] / speed
    wanted = min(max(goal[GOAL_OMEGA], -limits[2]), limits[2])
    turn, most_turn = wanted - predicted[5], limits[3] * horizon
    w = predicted[5] + min(max(turn, -most_turn), most_turn)
    body = np.empty(3)
    body_velocity(predicted[2], fx, fy, w, limits, motion, body)
    drive_wheels(body, wheel_matrix, wheel_pinv, max_wheel_speed, wheels, executed)


# which solve of agent_frame failed (its first result)
_XY_FAILED, _TURN_FAILED = 1, 2


@structref.register
class FrameArraysType(BundleType):
    """numba's type of :class:`FrameArrays`."""


class FrameArrays(structref.StructRefProxy):
    """A controller's own arrays for :func:`agent_frame` (its navigator's, motion
    controller's and its own buffers) as one argument (:mod:`keepout.compiled`);
    :meth:`RobotController.frame_arrays` builds it."""


define_bundle(FrameArrays, FrameArraysType, (
    "opponent_radii", "extra", "pool", "pad", "bounds", "settings", "cache", "counts",
    "nodes", "parents", "path", "free_goal", "goal", "limits", "motion", "plan_info",
    "request", "wheel_matrix", "wheel_pinv", "max_wheel_speed", "goal_memory",
))


@numba.njit(cache=True)
def frame_arrays(
    opponent_radii: np.ndarray, extra: np.ndarray, pool: np.ndarray, pad: float,
    bounds: np.ndarray, settings: np.ndarray, cache: np.ndarray, counts: np.ndarray,
    nodes: np.ndarray, parents: np.ndarray, path: np.ndarray, free_goal: np.ndarray,
    goal: np.ndarray, limits: np.ndarray, motion: np.ndarray, plan_info: np.ndarray,
    request: np.ndarray, wheel_matrix: np.ndarray, wheel_pinv: np.ndarray,
    max_wheel_speed: float, goal_memory: np.ndarray,
) -> FrameArrays:
    return FrameArrays(opponent_radii, extra, pool, pad, bounds, settings, cache, counts, nodes,
                       parents, path, free_goal, goal, limits, motion, plan_info, request,
                       wheel_matrix, wheel_pinv, max_wheel_speed, goal_memory)


@numba.njit(cache=True)
def agent_frame(
    land: float,
    own_row: int,
    n_commands: int,
    tracked: TrackerArrays,
    arrays: FrameArrays,
    predicted: np.ndarray,
    wheels: np.ndarray,
    executed: np.ndarray,
) -> tuple[int, int]:
    """A whole frame in one call, what the frame through the objects' methods does call by
    call: the own robot (row ``own_row`` of the tracker's arrays) predicted to ``land``; the
    opponents extrapolated to it and, with the extra circles, inflated into obstacles; the ERRT plan
    (into the navigator's buffers, ``plan_info`` = [length, nodes, reached, straight,
    escaped]) and its first leg; ruckig's inputs for it (``request``) and the xy trapezoid;
    the orientation to turn to and the turn trapezoid (both through
    :mod:`~keepout.control.ruckig_bridge`); :func:`finish_frame`; then the executed command
    recorded at row ``n_commands`` of the tracker's buffers (landing at ``land``). A robot
    that has arrived stops without an xy solve. Returns ``(0, 0)``, or which solve failed
    and ruckig's result."""
    means, times, opponent_rows = tracked.means, tracked.times, tracked.opponent_rows
    command_times, commands, response = tracked.command_times, tracked.commands, tracked.response
    opponent_radii, extra, pool, pad = arrays.opponent_radii, arrays.extra, arrays.pool, arrays.pad
    bounds, settings, cache, counts = arrays.bounds, arrays.settings, arrays.cache, arrays.counts
    nodes, parents, path, free_goal = arrays.nodes, arrays.parents, arrays.path, arrays.free_goal
    goal, limits, motion, plan_info = arrays.goal, arrays.limits, arrays.motion, arrays.plan_info
    request, wheel_matrix, wheel_pinv = arrays.request, arrays.wheel_matrix, arrays.wheel_pinv
    max_wheel_speed = arrays.max_wheel_speed
    predict_mean_into(means, times, own_row, land, command_times, commands, n_commands, response,
                      predicted)
    px, py, theta, vx, vy = predicted[0], predicted[1], predicted[2], predicted[3], predicted[4]
    if goal[GOAL_MODE] == MODE_VELOCITY:
        plan_info[:] = 0
        velocity_frame(predicted, goal, limits, motion, wheel_matrix, wheel_pinv,
                       max_wheel_speed, wheels, executed)
        command_times[n_commands] = land
        commands[n_commands] = executed
        return 0, 0
    if goal[GOAL_MODE] == MODE_STOP:
        plan_info[:] = 0
        wx, wy, tvx, tvy, final, heading = px, py, 0.0, 0.0, True, theta
    else:  # plan round the opponents, extrapolated to ``land``, and the extra circles
        n_others = opponent_rows.shape[0]
        circles = np.empty((n_others + extra.shape[0], 3))
        opponent = np.empty(6)
        for j in range(n_others):
            extrapolate_mean_into(means, times, opponent_rows[j], land, opponent)
            circles[j, 0], circles[j, 1] = opponent[0], opponent[1]
            circles[j, 2] = opponent_radii[j] + pad
        for j in range(extra.shape[0]):
            circles[n_others + j, 0] = extra[j, 0]
            circles[n_others + j, 1] = extra[j, 1]
            circles[n_others + j, 2] = extra[j, 2] + pad
        m, n, reached, straight, escaped = plan_path(
            predicted[:2], goal[GOAL_X:GOAL_Y + 1], circles, bounds, settings, cache, counts, pool,
            nodes, parents, path, free_goal, arrays.goal_memory,
        )
        plan_info[0], plan_info[1] = m, n
        plan_info[2], plan_info[3], plan_info[4] = reached, straight, escaped
        wx, wy, tvx, tvy, final = leg(path, m, reached, limits)
        if math.isnan(goal[GOAL_HOLD]):
            goal[GOAL_HOLD] = theta
        wanted = goal[GOAL_HEADING]
        if limits[4] != 0.0:
            heading = wanted if final and not math.isnan(wanted) else goal[GOAL_HOLD]
        else:
            heading = wanted if final else math.nan
    request[_WX], request[_WY] = wx, wy
    request[_LEG_HEADING], request[_FINAL] = heading, 1.0 if final else 0.0
    if limits[4] != 0.0:  # omni: the turn does not depend on the xy solve
        request[_TURN_GOAL] = turn_goal(px, py, theta, wx, wy, 0.0, 0.0, heading, final, limits,
                                        motion)
    solved = xy_request(px, py, vx, vy, wx, wy, tvx, tvy, limits, motion, request)
    velocity = np.empty(2)
    ox = oy = 0.0
    if solved:
        result = trapezoid(request, motion[0], True, velocity)
        if result != WORKING and result != FINISHED:
            return _XY_FAILED, result
        ox, oy = velocity[0], velocity[1]
    if limits[4] != 0.0:
        turn_to = request[_TURN_GOAL]
    else:
        turn_to = aim_frame(predicted, request, solved, ox, oy, limits, motion)
    # [theta, omega, goal, goal's rate, angular speed, angular acceleration]
    turn = np.array([predicted[2], min(max(predicted[5], -limits[2]), limits[2]), turn_to, 0.0,
                     limits[2], limits[3]])
    result = trapezoid(turn, motion[0], False, velocity[:1])
    if result != WORKING and result != FINISHED:
        return _TURN_FAILED, result
    finish_frame(predicted, solved, ox, oy, velocity[0], limits, motion, wheel_matrix,
                 wheel_pinv, max_wheel_speed, wheels, executed)
    command_times[n_commands] = land
    commands[n_commands] = executed
    return 0, 0


# -- the agent ---------------------------------------------------------------------------------


class UnreachableTargetWarning(UserWarning):
    """A target the robot's body cannot reach (its centre too near a wall) was clamped."""



class RobotController:
    """One robot's control stack, with its own tracker, waypoint cache and target.

    Attributes:
        tracker: this agent's view of the field (``tracker.predict_own``,
            ``tracker.extrapolate``, ``tracker.estimate``).
        navigator: ERRT planner; ``navigator.cache`` is its waypoint memory.
        plan: the last frame's :class:`Plan` (path, tree), None before the first.
        predicted: own state ``[x, y, theta, vx, vy, omega]`` when the last command lands.
        command: the last body velocity sent ``[vx, vy, omega]`` (after wheel saturation).
        wheel_matrix, wheel_pinv, max_wheel_speed: the robot's wheel map (body velocity to
            wheel speeds, rad/s), its inverse and the motors' limit, as the kernels read them.
    """

    def __init__(
        self,
        name: str,
        kind: RobotKind,
        config: WorldConfig,
        field: FieldGeometry,
        rng: np.random.Generator | int | None = None,
        *,
        radii: Mapping[str, float] | None = None,
        tracker_config: TrackerConfig | None = None,
        errt_config: ERRTConfig | None = None,
        motion_config: MotionConfig | None = None,
    ) -> None:
        """``radii`` gives other robots' radii (default: this robot's); ``rng`` (a Generator
        or a seed) drives the navigator's sampling."""
        self.name = name
        self.kind = kind
        self.field = field
        self._half_field = (field.half_length, field.half_width)  # m (the field is frozen)
        self.command_latency = float(config.command_latency)
        tc = tracker_config or TrackerConfig(
            position_noise=max(config.tracking_noise, 1e-4),
            angle_noise=max(config.angle_noise, 1e-3),
        )
        self.tracker = Tracker(name, kind, self.command_latency, tc)
        generator = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        self.navigator = Navigator(field, kind.radius, generator, errt_config)
        mc = motion_config or MotionConfig(lookahead=1.2 * config.frame_dt)
        self.motion = MotionController(MotionLimits.of(kind), mc)
        self.radii = dict(radii or {})
        self.target: np.ndarray | None = None
        self.heading: float | None = None
        self._no_obstacles = np.zeros((0, 3))  # kept across trials, so the bundle is too
        self.obstacles = self._no_obstacles
        self.predicted: np.ndarray | None = None
        self.command = np.zeros(3)
        self._plan: Plan | None = None
        self._goal = np.array([MODE_STOP, 0.0, 0.0, math.nan, math.nan, 0.0, 0.0, 0.0])  # GOAL_*
        self._request = np.empty(_TURN_GOAL + 1)
        self._plan_info = np.zeros(5, dtype=np.int64)
        self._planned = False  # the compiled frame left a plan in the navigator's buffers
        self._free_goal = np.empty(2)
        # the opponents' radii, one array per set of radii, kept across trials (so that the
        # frame's bundle is too)
        self._radii_arrays: dict[tuple[float, ...], np.ndarray] = {}
        self._opponent_radii = self._radii_array(())
        self.wheel_matrix = np.ascontiguousarray(kind.wheel_matrix)
        self.wheel_pinv = np.ascontiguousarray(kind.wheel_pinv)
        self.max_wheel_speed = float(kind.max_wheel_speed)
        self._holonomic = kind.holonomic
        self._bundle: list[tuple] | None = None  # frame_arrays(), what each was built from

    def reset(self, rng: np.random.Generator | int | None = None) -> None:
        """Start afresh (a new trial): nothing tracked, planned, sent or aimed at, no extra
        obstacles, and the navigator drawing from ``rng``. Cheaper than a new agent."""
        self.tracker.reset()
        self.navigator.reset(rng if isinstance(rng, np.random.Generator)
                             else np.random.default_rng(rng))
        self.set_target(None)
        self.obstacles = self._no_obstacles
        self.predicted = None
        self.command = np.zeros(3)
        self._plan, self._planned = None, False
        self._opponent_radii = self._radii_array(())

    # -- what the caller sets ------------------------------------------------------------

    def set_target(
        self, xy: Sequence[float] | np.ndarray | None, heading: float | None = None
    ) -> None:
        """Drive to ``xy`` (field frame, m), optionally arriving facing ``heading`` (rad);
        None stops the robot. A target outside the field, or not finite, is a ValueError.

        A target inside the field that the robot's centre cannot reach -- nearer a wall than
        its radius plus the navigator's wall clearance -- is clamped into the reachable field
        (the nearest reachable point) with an :class:`UnreachableTargetWarning`; ``target``
        is then the clamped point, the one the robot drives to and can arrive at.
        """
        if xy is None:
            goal = self._goal
            self.target, self.heading = None, None
            goal[GOAL_MODE], goal[GOAL_HEADING], goal[GOAL_HOLD] = MODE_STOP, math.nan, math.nan
            return
        target = np.asarray(xy, dtype=float)
        if target.shape != (2,):
            raise ValueError(f"target must be two finite numbers (m), got {xy!r}")
        x, y = target.tolist()
        if not math.isfinite(x + y):
            raise ValueError(f"target must be two finite numbers (m), got {xy!r}")
        self.aim(x, y, heading, target, stacklevel=3)

    def aim(self, x: float, y: float, heading: float | None = None,
            target: np.ndarray | None = None, *, stacklevel: int = 2) -> None:
        """:meth:`set_target` for a target already read as two finite floats (the engine's
        command record, whose writes are checked), so that the engine does not make an
        array of them to read them back: the same checks of the field and the reach, the
        same warning (``stacklevel``: whose line it names). ``target``: the array of ``(x, y)``
        to hold, if the caller has one."""
        half_x, half_y = self._half_field  # (FieldGeometry.contains, inline)
        if not (abs(x) <= half_x and abs(y) <= half_y):
            raise ValueError(
                f"target {[x, y]} lies outside the field "
                f"(|x| <= {self.field.half_length}, |y| <= {self.field.half_width})"
            )
        if heading is not None and not math.isfinite(heading):
            raise ValueError(f"heading must be finite, got {heading!r}")
        xmin, xmax, ymin, ymax = self.navigator.bounds.tolist()
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            reach_x, reach_y = min(max(x, xmin), xmax), min(max(y, ymin), ymax)
            warnings.warn(
                f"target {[x, y]} of {self.name!r} is nearer a wall than the robot can reach "
                f"(|x| <= {xmax:.3f}, |y| <= {ymax:.3f}: its radius plus the wall clearance "
                f"inside the walls); clamped to {[reach_x, reach_y]}",
                UnreachableTargetWarning, stacklevel=stacklevel)
            x, y = reach_x, reach_y
            target = None
        self.target = np.array([x, y]) if target is None else target
        self.heading = heading
        goal = self._goal
        goal[GOAL_MODE], goal[GOAL_X], goal[GOAL_Y] = MODE_POSE, x, y
        goal[GOAL_HEADING] = math.nan if heading is None else heading
        goal[GOAL_HOLD] = math.nan  # the heading an omni robot keeps: taken at the next frame

    def hold_velocity(self, vx: float, vy: float, omega: float = 0.0) -> None:
        """Hold the field velocity ``(vx, vy)`` (m/s) turning at ``omega`` (rad/s), reached
        at the rated accelerations and held to the rated speeds; no planning (the caller
        steers round the others). Replaces any target."""
        for value in (vx, vy, omega):
            if not math.isfinite(value):
                raise ValueError(f"velocity must be three finite numbers, got {(vx, vy, omega)!r}")
        self.target, self.heading = None, None
        goal = self._goal
        goal[GOAL_MODE], goal[GOAL_HEADING], goal[GOAL_HOLD] = MODE_VELOCITY, math.nan, math.nan
        goal[GOAL_VX], goal[GOAL_VY], goal[GOAL_OMEGA] = vx, vy, omega

    def set_obstacles(self, circles: np.ndarray | Sequence[Sequence[float]]) -> None:
        """Extra circular obstacles ``[x, y, radius]`` (m) to avoid besides the other robots."""
        c = np.asarray(circles, dtype=float).reshape(-1, 3)
        if not np.isfinite(c).all() or np.any(c[:, 2] < 0):
            raise ValueError(f"obstacles must be finite [x, y, radius>=0] rows, got {circles!r}")
        self.obstacles = np.ascontiguousarray(c)

    # -- the frame -----------------------------------------------------------------------

    def step(self, observations: Sequence[ObservationLike], time: float) -> np.ndarray:
        """Wheel speeds (rad/s) to send at ``time`` (s), given the frames that arrived."""
        if not math.isfinite(time):
            raise ValueError(f"time must be finite, got {time!r}")
        for observation in observations:
            self.tracker.observe(observation)
        if not self.tracker.has(self.name):
            return self.send(time, np.zeros(3))
        return self.frame(time)

    @property
    def plan(self) -> Plan | None:
        """The last frame's plan (None before the first, or when the robot had no target);
        a frame run outside :func:`agent_frame` sets it."""
        if self._planned:
            m, n, reached, straight, escaped = self._plan_info.tolist()
            self._plan = self.navigator.plan_made(m, n, bool(reached), bool(straight),
                                                  bool(escaped), self._free_goal.copy())
            self._planned = False
        return self._plan

    @plan.setter
    def plan(self, plan: Plan | None) -> None:
        self._plan, self._planned = plan, False

    @property
    def goal(self) -> np.ndarray:
        """What the robot is asked to do, as the kernels read it (and write ``GOAL_HOLD``):
        slots ``GOAL_MODE`` (``MODE_STOP``, ``MODE_POSE``, ``MODE_VELOCITY``), ``GOAL_X``,
        ``GOAL_Y``, ``GOAL_HEADING``, ``GOAL_HOLD``, ``GOAL_VX``, ``GOAL_VY``,
        ``GOAL_OMEGA``."""
        return self._goal

    def obstacle_circles(self, time: float) -> np.ndarray:
        """Other robots as tracked, extrapolated to ``time``, plus the extra circles."""
        others = self.tracker.opponents
        if not others:
            return self.obstacles
        circles = np.empty((len(others) + len(self.obstacles), 3))
        for row, other in enumerate(others):
            circles[row, :2] = self.tracker.extrapolated_state(other, time)[:2]
            circles[row, 2] = self.radii.get(other, self.kind.radius)
        circles[len(others):] = self.obstacles
        return circles

    def estimate(self, name: str) -> Estimate:
        """Latent estimate of any robot (the own one's filtered state, at its capture time)."""
        return self.tracker.estimate(name)

    # -- internals -----------------------------------------------------------------------

    def frame(self, time: float) -> np.ndarray:
        """The frame at ``time`` (s) for an agent that has seen its robot: one compiled call
        (:func:`agent_frame`); :meth:`step` calls it, and the tests install their oracle
        here (``tests/oracles/controller.py``)."""
        predicted, wheels, executed = np.empty(6), np.empty(len(self.wheel_matrix)), np.empty(3)
        failed, result = agent_frame(*self.frame_arguments(time, predicted, wheels, executed))
        self.frame_done(failed, result, predicted, executed)
        return wheels

    def frame_arguments(self, time: float, predicted: np.ndarray, wheels: np.ndarray,
                        executed: np.ndarray) -> tuple:
        """The arguments of :func:`agent_frame` for the frame at ``time`` (s), writing into
        ``predicted`` (6), ``wheels`` and ``executed`` (3); for callers that run the frame
        inside a compiled call of their own. Follow the call with :meth:`frame_done`."""
        tracker = self.tracker
        slot = self.prepare_frame()  # first: it may replace arrays the bundles hold
        return (time + self.command_latency, tracker.own_row, slot, tracker.arrays(),
                self.frame_arrays(), predicted, wheels, executed)

    def prepare_frame(self) -> int:
        """What a frame needs before the compiled call: the opponents' radii, a random pool
        with room for a plan, a free command slot (returned; the buffers may be replaced)."""
        tracker = self.tracker
        if len(self._opponent_radii) != len(tracker.opponent_rows):
            self._opponent_radii = self._radii_array(
                tuple(self.radii.get(other, self.kind.radius) for other in tracker.opponents))
        self.navigator.refill()
        return tracker.reserve_command()

    def _radii_array(self, radii: tuple[float, ...]) -> np.ndarray:
        """The array of ``radii`` (m), the same one each time they recur."""
        return recurring_array(self._radii_arrays, radii, float)

    def frame_arrays(self) -> FrameArrays:
        """:func:`agent_frame`'s arrays of this agent as one bundle, built again once one of
        them has been replaced (new opponents or obstacles, a refilled random pool, a new
        trial); the others never are."""
        nav = self.navigator
        sources = (self._opponent_radii, self.obstacles, nav.pool)
        bundle = held_bundle(self._bundle, *sources)
        if bundle is None:
            motion = self.motion
            bundle = frame_arrays(
                self._opponent_radii, self.obstacles, nav.pool, nav.pad, nav.bounds,
                nav.settings, nav.cache_store, nav.counts, nav.nodes, nav.parents, nav.path,
                self._free_goal, self._goal, motion.limit_numbers, motion.setting_numbers,
                self._plan_info, self._request, self.wheel_matrix, self.wheel_pinv,
                self.max_wheel_speed, nav.goal_memory)
            self._bundle = hold_bundle(self._bundle, bundle, *sources)
        return bundle

    def frame_done(self, failed: int, result: int, predicted: np.ndarray,
                   executed: np.ndarray) -> None:
        """Take in what :func:`agent_frame` returned and wrote: raise if ruckig failed, else
        count the command it recorded and keep the prediction and the executed command."""
        if failed:
            raise ValueError(self._solve_failure(failed, result, predicted))
        self.tracker.commit_command(self.tracker.n_commands)
        self.predicted, self.command = predicted, executed
        self._planned = self.target is not None
        if not self._planned:
            self._plan = None

    def _solve_failure(self, failed: int, result: int, predicted: np.ndarray) -> str:
        what = "plan the xy trapezoid" if failed == _XY_FAILED else "plan the turn"
        return (f"ruckig could not {what} for {self.name!r} from the predicted state "
                f"{predicted.tolist()} (request {self._request.tolist()}): {result_name(result)}")

    def send(self, time: float, body: np.ndarray) -> np.ndarray:
        """Wheel speeds for the body velocity ``body`` sent at ``time``, saturated; the body
        velocity they produce becomes :attr:`command`, recorded for the tracker to replay."""
        wheels, executed = np.empty(len(self.wheel_matrix)), np.empty(3)
        drive_wheels(body, self.wheel_matrix, self.wheel_pinv, self.max_wheel_speed,
                     wheels, executed)
        self.command = executed
        self.tracker.record_command(time, executed)
        return wheels


#: the name this class had before the engine (the learner is ``keepout.learning.policy.Learner``)
Agent = RobotController
