"""A keepout trial's frames as compiled calls, for the trainer's loop.

Through the objects' methods (:meth:`Trial.sense`, :meth:`Agent.step`,
:meth:`World.step_frame`) one frame makes some twenty calls from Python into compiled code,
and Python's cost around them exceeds the arithmetic. Once both trackers have seen both
robots, :class:`FusedFrames` runs the same frames in one compiled call, :func:`run_frames`,
on the same arrays, handed over as one bundle (:class:`FusedArrays`, :mod:`keepout.compiled`).
Each frame there is what the reference does:

* both agents' frames (:func:`agent_frame`) and their wheel commands into the world's
  command delay line;
* the physics (:func:`~keepout.sim.world.advance_steps`, MuJoCo's own ``mj_step``), with
  the camera's frame into the observation delay line (:func:`capture_into`) at the world's
  ``capture_offset`` steps before the frame's end, and the pair's contact sensor;
* :func:`sense_frame`: the true poses and the referee's ruling on them
  (:func:`~keepout.task.rules.referee`), and every frame that has arrived folded into both
  trackers (:func:`observe_robots`). That fold starts the next frame in the reference; here it
  closes this one, which changes nothing the trial computes.

One call runs frames until the trial ends, the frames asked for are done (the next decision
is due) or something needs Python first: a navigator's random pool or the camera's noise to
refill, a buffer to grow. The decisions stay between calls (:meth:`Trial.decide`). A test
holds trials run this way to the reference (outcomes, durations, the learners' tables) bit
for bit.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np
from numba.experimental import structref

from keepout.compiled import BundleType
from keepout.control.agent import FrameArrays, agent_frame
from keepout.control.tracker import TrackerArrays, observe_robots
from keepout.sim.camera import Camera, capture_frame
from keepout.sim.latency import pop_due_row, push_row
from keepout.sim.motors import Motors
from keepout.sim.native import MJ_STEP1, MJ_STEP2
from keepout.sim.world import advance_steps, gather_poses, push_command
from keepout.task.rules import OUTCOMES, Outcome, referee

if TYPE_CHECKING:
    from keepout.control.agent import Agent
    from keepout.task.trial import Trial


@structref.register
class FusedArraysType(BundleType):
    """numba's type of :class:`FusedArrays`."""


class FusedArrays(structref.StructRefProxy):
    """Everything :func:`run_frames` reads and writes, as one argument
    (:mod:`keepout.compiled`): each agent's bundles (:meth:`Tracker.arrays`,
    :meth:`Agent.frame_arrays`), its output buffers and its tracker's rows for the camera's
    robots; the world's poses, motors, sensors, camera noise and both delay lines."""


structref.define_proxy(FusedArrays, FusedArraysType, (
    "tracked_1", "arrays_1", "predicted_1", "wheels_1", "executed_1", "rows_1",
    "tracked_2", "arrays_2", "predicted_2", "wheels_2", "executed_2", "rows_2",
    "commands_due", "commands_rows", "commands_state", "qpos", "qpos_index", "motors",
    "sensordata", "noise", "drops", "cursor", "sigma", "frame", "arrivals_due",
    "arrivals_rows", "arrivals_state",
))


@numba.njit(cache=True)
def fused_arrays(
    tracked_1: TrackerArrays, arrays_1: FrameArrays, predicted_1: np.ndarray,
    wheels_1: np.ndarray, executed_1: np.ndarray, rows_1: np.ndarray,
    tracked_2: TrackerArrays, arrays_2: FrameArrays, predicted_2: np.ndarray,
    wheels_2: np.ndarray, executed_2: np.ndarray, rows_2: np.ndarray,
    commands_due: np.ndarray, commands_rows: np.ndarray, commands_state: np.ndarray,
    qpos: np.ndarray, qpos_index: np.ndarray, motors: Motors, sensordata: np.ndarray,
    noise: np.ndarray, drops: np.ndarray, cursor: np.ndarray, sigma: np.ndarray,
    frame: np.ndarray, arrivals_due: np.ndarray, arrivals_rows: np.ndarray,
    arrivals_state: np.ndarray,
) -> FusedArrays:
    return FusedArrays(tracked_1, arrays_1, predicted_1, wheels_1, executed_1, rows_1,
                       tracked_2, arrays_2, predicted_2, wheels_2, executed_2, rows_2,
                       commands_due, commands_rows, commands_state, qpos, qpos_index, motors,
                       sensordata, noise, drops, cursor, sigma, frame, arrivals_due,
                       arrivals_rows, arrivals_state)


@numba.njit(cache=True)
def needs_python(fused: FusedArrays, n_commands_1: int, n_commands_2: int,
                 refill_after_1: int, refill_after_2: int, block: int) -> bool:
    """Whether the next frame needs Python first (what :meth:`FusedFrames._prepare` does):
    a navigator's pool past its refill point, a full command buffer, no room in a delay
    line, or the camera's block of noise used up."""
    return (fused.arrays_1.counts[1] > refill_after_1
            or fused.arrays_2.counts[1] > refill_after_2
            or n_commands_1 == fused.tracked_1.command_times.shape[0]
            or n_commands_2 == fused.tracked_2.command_times.shape[0]
            or fused.commands_state[1] + 2 > fused.commands_due.shape[0]
            or fused.arrivals_state[1] == fused.arrivals_due.shape[0]
            or fused.cursor[0] == block)


@numba.njit(cache=True)
def run_frames(
    fused: FusedArrays, mj_step1: int, mj_step2: int, model: int, data: int,
    steps_per_frame: int, physics_dt: float, command_delay: int, observation_delay: int,
    capture_offset: int,
    robot_1: int, latency_1: float, own_row_1: int, robot_2: int, latency_2: float,
    own_row_2: int, block: int, touch_sensor: int, drop_probability: float,
    circle_radius: float, collision_rule: bool, time_limit: float,
    frames: int, step: int, n_commands_1: int, last_1: float, refill_after_1: int,
    n_commands_2: int, last_2: float, refill_after_2: int,
) -> tuple[int, int, int, int, int, int, int, int, float, float]:
    """Up to ``frames`` frames from physics step ``step``. The arguments before ``frames``
    hold for the whole trial: the stepping (and the camera's offset before a frame's end,
    :attr:`World.capture_offset`), each robot's row in the world, its agent's
    command latency (s) and its tracker's own row, the camera's block, the robots' contact
    sensor, the camera's drop rate and the rules. After it: each agent's commands in
    flight, last capture time and navigator's refill point. Stops after a frame the referee
    ends, before one that needs Python (:func:`needs_python`, the first included), or when
    an agent fails.

    Returns ``(frames run, step, ruling, agent, failed, result, n_commands_1,
    n_commands_2, last_1, last_2)``: ``agent`` (1, 2) failed in its last frame, ``failed``
    and ``result`` as :func:`agent_frame` reports them (0, 0: its wheel speeds were not
    finite), else ``agent`` is 0.
    """
    for k in range(frames):
        if needs_python(fused, n_commands_1, n_commands_2, refill_after_1, refill_after_2,
                        block):
            return k, step, 0, 0, 0, 0, n_commands_1, n_commands_2, last_1, last_2
        time = step * physics_dt
        failed, result = agent_frame(time + latency_1, own_row_1, n_commands_1, fused.tracked_1,
                                     fused.arrays_1, fused.predicted_1, fused.wheels_1,
                                     fused.executed_1)
        if failed:
            return k + 1, step, 0, 1, failed, result, n_commands_1, n_commands_2, last_1, last_2
        failed, result = agent_frame(time + latency_2, own_row_2, n_commands_2, fused.tracked_2,
                                     fused.arrays_2, fused.predicted_2, fused.wheels_2,
                                     fused.executed_2)
        if failed:
            return k + 1, step, 0, 2, failed, result, n_commands_1, n_commands_2, last_1, last_2
        n_commands_1, n_commands_2 = n_commands_1 + 1, n_commands_2 + 1
        due, rows, state = fused.commands_due, fused.commands_rows, fused.commands_state
        if push_command(due, rows, state, step + command_delay, robot_1, fused.wheels_1) < 0:
            return k + 1, step, 0, 1, 0, 0, n_commands_1, n_commands_2, last_1, last_2
        if push_command(due, rows, state, step + command_delay, robot_2, fused.wheels_2) < 0:
            return k + 1, step, 0, 2, 0, 0, n_commands_1, n_commands_2, last_1, last_2
        step = advance_steps(mj_step1, mj_step2, model, data, due, rows, state, step,
                             steps_per_frame - capture_offset, fused.motors)
        capture_into(fused, drop_probability, step * physics_dt, step + observation_delay)
        if capture_offset:
            step = advance_steps(mj_step1, mj_step2, model, data, due, rows, state, step,
                                 capture_offset, fused.motors)
        ruling, n_commands_1, n_commands_2, last_1, last_2 = sense_frame(
            fused, step * physics_dt, step, own_row_1, n_commands_1, last_1, own_row_2,
            n_commands_2, last_2,
            fused.sensordata[touch_sensor] > 0, circle_radius, collision_rule, time_limit)
        if ruling:
            return k + 1, step, ruling, 0, 0, 0, n_commands_1, n_commands_2, last_1, last_2
    return frames, step, 0, 0, 0, 0, n_commands_1, n_commands_2, last_1, last_2


@numba.njit(cache=True)
def capture_into(fused: FusedArrays, drop_probability: float, time: float, at: int) -> None:
    """The camera's frame of the true state at ``time`` (no ball) into the observation
    delay line, due at step ``at`` (it has room), unless the frame is lost."""
    if capture_frame(fused.qpos, fused.qpos_index, -1, fused.noise, fused.drops, fused.cursor,
                     fused.sigma, 0.0, drop_probability, time, fused.frame):
        push_row(fused.arrivals_due, fused.arrivals_rows, fused.arrivals_state, at, fused.frame)


@numba.njit(cache=True)
def sense_frame(
    fused: FusedArrays, time: float, step: int, own_row_1: int, n_commands_1: int, last_1: float,
    own_row_2: int, n_commands_2: int, last_2: float,
    touching: bool, circle_radius: float, collision_rule: bool, time_limit: float,
) -> tuple[int, int, int, float, float]:
    """After the physics: the referee's ruling on the true poses (:func:`referee`: the
    world's first robot is the attacker); then each camera frame due by ``step``, oldest first,
    folded into both agents' trackers as :meth:`Tracker.observe` does (frames no newer than
    a tracker's last are skipped). Returns the ruling, then both trackers' commands in
    flight and last capture times."""
    qpos_index = fused.qpos_index
    due, rows, state = fused.arrivals_due, fused.arrivals_rows, fused.arrivals_state
    poses = gather_poses(fused.qpos, qpos_index)
    ruling = referee(poses[0, 0], poses[0, 1], poses[1, 0], poses[1, 1], touching, time,
                     circle_radius, collision_rule, time_limit)
    n = qpos_index.shape[0]
    a, b = fused.tracked_1, fused.tracked_2
    slot = pop_due_row(due, state, step)
    while slot >= 0:
        t = rows[slot, 0]
        seen = rows[slot, 1:1 + 3 * n].copy().reshape((n, 3))
        if t > last_1:
            n_commands_1 = observe_robots(a.means, a.covariances, a.times, a.process_sigmas,
                                          a.pose_covariance, seen, fused.rows_1, t, own_row_1,
                                          a.command_times, a.commands, n_commands_1, a.response)
            last_1 = t
        if t > last_2:
            n_commands_2 = observe_robots(b.means, b.covariances, b.times, b.process_sigmas,
                                          b.pose_covariance, seen, fused.rows_2, t, own_row_2,
                                          b.command_times, b.commands, n_commands_2, b.response)
            last_2 = t
        slot = pop_due_row(due, state, step)
    return ruling, n_commands_1, n_commands_2, last_1, last_2


class FusedFrames:
    """Runs a trial's frames through :func:`run_frames`.

    Build it once both trackers have seen both robots (:meth:`Trial.ready`), right after
    :meth:`Trial.sense`; from then on :meth:`advance` replaces :meth:`Trial.advance` followed
    by the next frame's :meth:`Trial.sense`. Needs compiled agents and trackers, and a world
    without a ball that has a touch sensor for the two robots.
    """

    def __init__(self, trial: Trial) -> None:
        world = trial.world
        if world.has_ball:
            raise ValueError("fused frames model a keepout world, which has no ball")
        self.trial = trial
        self.world = world
        self.agents: tuple[Agent, Agent] = tuple(trial.agents.values())
        for agent in self.agents:
            if not (agent.fast and agent.tracker.fast):
                raise ValueError("fused frames need compiled agents and trackers")
        names = world.robot_names
        self._robots = tuple(names.index(agent.name) for agent in self.agents)
        self._layouts = []
        for agent in self.agents:
            layout = agent.tracker.layout(names)
            if layout is None:
                raise ValueError(f"{agent.name!r}'s tracker has not seen every robot yet")
            self._layouts.append(layout)
        pair = frozenset(agent.name for agent in self.agents)
        if pair not in world.touch_sensors:
            raise ValueError(f"fused frames need a touch sensor for {sorted(pair)}")
        self._buffers = [(np.empty(6), np.empty(len(agent.kind.wheel_matrix)), np.empty(3))
                         for agent in self.agents]
        self._frame = np.empty(world.observations.rows.shape[1])  # the camera's, scratch
        config, stepping = trial.config, world.config
        first, second = self.agents
        self._trial_arguments = (  # run_frames's arguments that hold for the trial
            MJ_STEP1, MJ_STEP2, world.model_address, world.data_address, world.steps_per_frame,
            stepping.physics_dt, world.commands.delay_steps, world.observations.delay_steps,
            world.capture_offset,
            self._robots[0], first.command_latency, first.tracker.own_row,
            self._robots[1], second.command_latency, second.tracker.own_row,
            Camera.BLOCK, world.touch_sensors[pair], world.camera.drop_probability,
            config.circle_radius, config.collision_rule, config.time_limit,
        )
        self._bundle: tuple | None = None  # _fused_arrays(), and what it was built from
        self._prepare()

    def advance(self, frames: int = 1) -> tuple[int, Outcome | None]:
        """Up to ``frames`` frames, each: both agents command, the physics runs, the referee
        judges, and the camera frames that arrive by its end go into both trackers. Returns
        how many ran and the outcome (not stored) of the last, which ends the trial unless
        None."""
        world, (first, second) = self.world, self.agents
        a, b = first.tracker, second.tracker
        done, prepared = 0, False
        while done < frames:
            ran, world.step_count, ruling, agent, failed, result, a_n, b_n, a_last, b_last = (
                run_frames(
                    self._bundle[0], *self._trial_arguments, frames - done, world.step_count,
                    a.n_commands,
                    -math.inf if a.last_observation_time is None else a.last_observation_time,
                    first.navigator.refill_after, b.n_commands,
                    -math.inf if b.last_observation_time is None else b.last_observation_time,
                    second.navigator.refill_after))
            if not ran:  # the next frame needs Python first
                if prepared:
                    raise AssertionError("run_frames still needs Python after _prepare")
                self._prepare()
                prepared = True
                continue
            prepared = False
            done += ran
            if agent:
                self._fail(agent, failed, result)
            for agent_, (predicted, _, executed) in zip(self.agents, self._buffers, strict=True):
                agent_.frame_done(0, 0, predicted, executed)
            a.folded(None if a_last == -math.inf else a_last, a_n)
            b.folded(None if b_last == -math.inf else b_last, b_n)
            if ruling:
                return done, OUTCOMES[ruling]
        return done, None

    def _prepare(self) -> None:
        """What the next frame needs of Python (:func:`needs_python` says when): room in both
        delay lines, each agent's command slot and random pool, the camera's noise, as the
        reference frame sees to them at every frame; then the bundle, built again if any
        array in it has been replaced."""
        world = self.world
        line, arrivals = world.commands, world.observations
        if len(line) + 2 > len(line.due):
            line.grow()
        if len(arrivals) == len(arrivals.due):
            arrivals.grow()
        world.camera.ready()
        one, two = self.agents
        one.prepare_frame()
        two.prepare_frame()
        self._fused_arrays(one.tracker.arrays(), one.frame_arrays(), two.tracker.arrays(),
                           two.frame_arrays())

    def _fused_arrays(self, tracked_1: TrackerArrays, arrays_1: FrameArrays,
                      tracked_2: TrackerArrays, arrays_2: FrameArrays) -> None:
        """The bundle (``_bundle[0]``) around the agents' own bundles; built again when one
        of those is new, the camera has drawn new noise (``noise`` and ``drops`` are
        replaced together) or a delay line has grown (``due`` and ``rows`` are)."""
        world, held = self.world, self._bundle
        camera, line, arrivals = world.camera, world.commands, world.observations
        if (held is None or tracked_1 is not held[1] or arrays_1 is not held[2]
                or tracked_2 is not held[3] or arrays_2 is not held[4]
                or camera.noise is not held[5] or line.due is not held[6]
                or arrivals.due is not held[7]):
            (p1, w1, e1), (p2, w2, e2) = self._buffers
            bundle = fused_arrays(
                tracked_1, arrays_1, p1, w1, e1, self._layouts[0],
                tracked_2, arrays_2, p2, w2, e2, self._layouts[1],
                line.due, line.rows, line.state, world.qpos, world.qpos_index, world.motors,
                world.sensordata, camera.noise, camera.drops, camera.cursor,
                camera.sigma, self._frame, arrivals.due, arrivals.rows, arrivals.state)
            self._bundle = (bundle, tracked_1, arrays_1, tracked_2, arrays_2, camera.noise,
                            line.due, arrivals.due)

    def _fail(self, agent: int, failed: int, result: int) -> None:
        """Raise what the reference frame raises for the failure :func:`run_frames`
        reported."""
        culprit, (predicted, wheels, _) = self.agents[agent - 1], self._buffers[agent - 1]
        if failed:
            culprit.frame_done(failed, result, predicted, wheels)
        self.world.send({culprit.name: wheels})
        raise AssertionError("the reference accepted a command the fused frame refused")
