"""The engine's compiled frames: every robot's whole stack, the physics, the camera, the
referee and every robot's tracker, for many frames in one compiled call.

One frame (:func:`run_frames`), for N robots in the world's order:

1. each robot's :func:`~keepout.control.agent.agent_frame`: its own robot predicted through
   the command latency from the commands it has sent (its tracker's arrays), every other
   robot extrapolated and planned round with ERRT, ruckig's trapezoids, wheel speeds (or,
   for a held velocity, the velocity ramped by the motion limits; for a stop, a brake);
2. the wheel speeds into the command delay line (:func:`~keepout.sim.world.push_command`);
3. the physics, :func:`engine_steps` (the one physics loop,
   :func:`~keepout.sim.world.advance_steps`): per step the due commands into the motors,
   ``mj_step1``, the motor firmware (:func:`~keepout.sim.motors.share_torque`), the ball
   hook (:func:`~keepout.sim.ball_handling.handle_ball_in_task`, only with a ball),
   ``mj_step2``; the
   camera's frame (:func:`~keepout.sim.camera.capture_frame`) into the observation delay
   line ``capture_offset`` steps before the frame's end;
4. the task's referee on the true state and the sensors (:mod:`keepout.engine.referee`);
5. every camera frame that has arrived folded into every robot's tracker
   (:func:`~keepout.control.tracker.observe_robots`) and its ball filter
   (:func:`~keepout.engine.ball.ball_observe`).

Everything a frame reads and writes is one bundle, :class:`EngineArrays` (the objects' own
arrays, not copies): per-robot values on a leading robot axis (``n_commands[i]``,
``ball_means[i]`` ...) and each robot's own bundles in ``robots[i]`` (:class:`RobotArrays`,
its tracker's and controller's arrays, whose shapes differ between kinds).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from numba.experimental import structref

from keepout.compiled import BundleType, define_bundle
from keepout.control.agent import FrameArrays, agent_frame
from keepout.control.tracker import TrackerArrays, observe_robots
from keepout.engine.ball import ball_observe
from keepout.engine.referee import call_referee
from keepout.sim.camera import capture_frame
from keepout.sim.latency import pop_due_row, push_row
from keepout.sim.world import advance_steps, gather_poses, push_command


class Stepping(NamedTuple):
    """What holds for a whole run of frames: MuJoCo's step functions and the model's and
    data's addresses (ints), the steps per frame and their length (s), both delays and the
    camera's offset (steps), the camera's noise block and drop rate, and the referee's
    address (:mod:`keepout.engine.referee`)."""

    mj_step1: int
    mj_step2: int
    model: int
    data: int
    steps_per_frame: int
    physics_dt: float
    command_delay: int
    observation_delay: int
    capture_offset: int
    block: int
    drop_probability: float
    referee: int
    has_ball: bool


class FrameRun(NamedTuple):
    """What :func:`run_frames` did: frames run, the physics step it stopped at, the
    referee's ruling (0: none), and a robot that failed (-1: none) with which solve
    (``failed``, 0: its wheel speeds were not finite) and ruckig's ``result``."""

    frames: int
    step: int
    ruling: int
    robot: int
    failed: int
    result: int


@structref.register
class RobotArraysType(BundleType):
    """numba's type of :class:`RobotArrays`."""


class RobotArrays(structref.StructRefProxy):
    """One robot's own bundles and buffers: its tracker's arrays (``tracked``), its
    controller's (``arrays``), the state it predicted, its wheel speeds and the body velocity
    they execute, and ``layout``: the tracker's row of each of the world's robots."""


define_bundle(RobotArrays, RobotArraysType, (
    "tracked", "arrays", "predicted", "wheels", "executed", "layout",
))


@numba.njit(cache=True)
def robot_arrays(tracked: TrackerArrays, arrays: FrameArrays, predicted: np.ndarray,
                 wheels: np.ndarray, executed: np.ndarray, layout: np.ndarray) -> RobotArrays:
    return RobotArrays(tracked, arrays, predicted, wheels, executed, layout)


@numba.njit(cache=True)
def put_robot(robots, i: int, tracked: TrackerArrays, arrays: FrameArrays,  # noqa: ANN001
              predicted: np.ndarray, wheels: np.ndarray, executed: np.ndarray,
              layout: np.ndarray) -> None:
    """``robots[i]`` (a typed list) a new :class:`RobotArrays` of these, in one compiled
    call through its entry point: from Python a typed list's item set and a new bundle's
    typing cost some 40 us each, and each robot's is new at every episode."""
    robots[i] = RobotArrays(tracked, arrays, predicted, wheels, executed, layout)


@structref.register
class EngineArraysType(BundleType):
    """numba's type of :class:`EngineArrays`."""


class EngineArrays(structref.StructRefProxy):
    """Everything :func:`run_frames` reads and writes, as one argument
    (:mod:`keepout.compiled`).

    Per robot, on a leading robot axis: ``robots`` (:class:`RobotArrays`), ``n_commands``
    (commands in flight), ``last_seen`` (capture time of the last frame folded in, -inf
    before one), ``refill_after`` (its navigator's pool cursor past which Python refills),
    ``latency`` (command latency, s), ``own_row`` (its own row in its tracker),
    ``world_row`` (its row in the world), ``ball_means`` / ``ball_covariances`` /
    ``ball_status`` (its ball filter, :mod:`keepout.engine.ball`). The world's: the command
    delay line (``commands_*``), MuJoCo's ``qpos``, ``qvel``, ``xfrc_applied`` and
    ``sensordata``, the robots' and the ball's qpos addresses, the motors, the camera's noise,
    its cameras (``strips``, ``seen``: :mod:`keepout.sim.camera`) and scratch frame, the
    observation delay line (``arrivals_*``). The task's: the command ``record`` and the
    referee's ``referee_params``."""


_FIELDS = (
    "robots", "n_commands", "last_seen", "refill_after", "latency", "own_row", "world_row",
    "ball_means", "ball_covariances", "ball_status", "ball_numbers",
    "commands_due", "commands_rows", "commands_ring", "qpos", "qvel", "xfrc_applied",
    "qpos_index", "ball_qpos", "motors", "sensordata", "noise", "drops", "cursor", "sigma",
    "ball_sigma", "strips", "seen", "frame", "arrivals_due", "arrivals_rows", "arrivals_ring",
    "record", "referee_params",
)
define_bundle(EngineArrays, EngineArraysType, _FIELDS)


@numba.njit(cache=True)
def engine_arrays(robots, n_commands, last_seen, refill_after, latency, own_row, world_row,  # noqa: ANN001, PLR0913
                  ball_means, ball_covariances, ball_status, ball_numbers, commands_due,
                  commands_rows, commands_ring, qpos, qvel, xfrc_applied, qpos_index,
                  ball_qpos, motors, sensordata, noise, drops, cursor, sigma, ball_sigma, strips,
                  seen, frame, arrivals_due, arrivals_rows, arrivals_ring, record,
                  referee_params) -> EngineArrays:
    return EngineArrays(robots, n_commands, last_seen, refill_after, latency, own_row,
                        world_row, ball_means, ball_covariances, ball_status, ball_numbers,
                        commands_due, commands_rows, commands_ring, qpos, qvel, xfrc_applied,
                        qpos_index, ball_qpos, motors, sensordata, noise, drops, cursor, sigma,
                        ball_sigma, strips, seen, frame, arrivals_due, arrivals_rows,
                        arrivals_ring, record, referee_params)


@numba.njit(cache=True)
def needs_python(e: EngineArrays, block: int) -> bool:
    """Whether the next frame needs Python first (:meth:`Engine._prepare`): a navigator's
    pool past its refill point, a full command buffer, no room in a delay line, or the
    camera's block of noise used up."""
    robots = e.robots
    for i in range(len(robots)):
        robot = robots[i]
        if (robot.arrays.counts[1] > e.refill_after[i]
                or e.n_commands[i] == robot.tracked.command_times.shape[0]):
            return True
    return (e.commands_ring[1] + len(robots) > e.commands_due.shape[0]
            or e.arrivals_ring[1] == e.arrivals_due.shape[0]
            or e.cursor[0] == block)


@numba.njit(cache=True)
def engine_steps(s: Stepping, e: EngineArrays, step: int, n_steps: int) -> int:
    """``n_steps`` physics steps from ``step`` through the one physics loop,
    :func:`~keepout.sim.world.advance_steps`, on the engine's arrays, with the ball hook
    when the world has a ball; returns the step it ends at."""
    if s.has_ball:
        return advance_steps(s.mj_step1, s.mj_step2, s.model, s.data, e.commands_due,
                             e.commands_rows, e.commands_ring, step, n_steps, e.motors,
                             (e.qpos, e.qvel, e.xfrc_applied, e.qpos_index, e.ball_qpos,
                              e.record, e.referee_params))
    return advance_steps(s.mj_step1, s.mj_step2, s.model, s.data, e.commands_due,
                         e.commands_rows, e.commands_ring, step, n_steps, e.motors, None)


@numba.njit(cache=True)
def capture_into(s: Stepping, e: EngineArrays, time: float, at: int) -> None:
    """The camera's frame of the true state at ``time`` into the observation delay line,
    due at step ``at`` (it has room), unless the frame is lost."""
    if capture_frame(e.qpos, e.qpos_index, e.ball_qpos, e.noise, e.drops, e.cursor, e.sigma,
                     e.ball_sigma, s.drop_probability, time, e.frame, e.strips, e.seen):
        push_row(e.arrivals_due, e.arrivals_rows, e.arrivals_ring, at, e.frame)


@numba.njit(cache=True)
def rule(referee: int, time: float, qpos: np.ndarray, qpos_index: np.ndarray, ball_qpos: int,
         sensordata: np.ndarray, params: np.ndarray) -> int:
    """The task's referee (its address) on the true poses, the ball and the sensors now."""
    ball = np.full(2, math.nan)
    if ball_qpos >= 0:
        ball[0], ball[1] = qpos[ball_qpos], qpos[ball_qpos + 1]
    return call_referee(referee, time, gather_poses(qpos, qpos_index), ball, sensordata,
                        params)


@numba.njit(cache=True)
def fold_arrivals(e: EngineArrays, step: int) -> None:
    """Every camera frame due by ``step``, oldest first, folded into every robot's tracker
    as :meth:`Tracker.observe` does (frames no newer than a tracker's last are skipped), and
    the ball into every robot's ball filter."""
    due, rows, ring = e.arrivals_due, e.arrivals_rows, e.arrivals_ring
    n = e.qpos_index.shape[0]
    robots = e.robots
    slot = pop_due_row(due, ring, step)
    while slot >= 0:
        t = rows[slot, 0]
        seen = rows[slot, 1:1 + 3 * n].copy().reshape((n, 3))
        ball = rows[slot, 1 + 3 * n:3 + 3 * n].copy()
        for i in range(len(robots)):
            if t > e.last_seen[i]:
                a = robots[i].tracked
                e.n_commands[i] = observe_robots(
                    a.means, a.covariances, a.times, a.process_sigmas, a.pose_covariance, seen,
                    robots[i].layout, t, e.own_row[i], a.command_times, a.commands,
                    e.n_commands[i], a.response)
                e.last_seen[i] = t
                if e.ball_qpos >= 0:
                    ball_observe(e.ball_means[i], e.ball_covariances[i], e.ball_status[i], t,
                                 ball, e.ball_numbers)
        slot = pop_due_row(due, ring, step)


@numba.njit(cache=True)
def run_frames(s: Stepping, e: EngineArrays, frames: int, step: int) -> FrameRun:
    """Up to ``frames`` frames from physics step ``step`` (the module's sequence). Stops
    after a frame the referee ends, before one that needs Python (:func:`needs_python`, the
    first included), or when a robot's frame fails."""
    robots = e.robots
    n = len(robots)
    for k in range(frames):
        if needs_python(e, s.block):
            return FrameRun(k, step, 0, -1, 0, 0)
        time = step * s.physics_dt
        for i in range(n):
            robot = robots[i]
            failed, result = agent_frame(time + e.latency[i], e.own_row[i], e.n_commands[i],
                                         robot.tracked, robot.arrays, robot.predicted,
                                         robot.wheels, robot.executed)
            if failed:
                return FrameRun(k + 1, step, 0, i, failed, result)
        for i in range(n):
            e.n_commands[i] += 1
        for i in range(n):
            if push_command(e.commands_due, e.commands_rows, e.commands_ring,
                            step + s.command_delay, e.world_row[i], robots[i].wheels) < 0:
                return FrameRun(k + 1, step, 0, i, 0, 0)
        step = engine_steps(s, e, step, s.steps_per_frame - s.capture_offset)
        capture_into(s, e, step * s.physics_dt, step + s.observation_delay)
        if s.capture_offset:
            step = engine_steps(s, e, step, s.capture_offset)
        ruling = rule(s.referee, step * s.physics_dt, e.qpos, e.qpos_index, e.ball_qpos,
                      e.sensordata, e.referee_params)
        fold_arrivals(e, step)
        if ruling:
            return FrameRun(k + 1, step, ruling, -1, 0, 0)
    return FrameRun(frames, step, 0, -1, 0, 0)
