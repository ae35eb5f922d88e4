"""A keepout trial's frame in two compiled calls, for the trainer's loop.

Through the objects' methods (:meth:`Trial.sense`, :meth:`Agent.step`,
:meth:`World.step_frame`) one frame makes some twenty calls from Python into compiled code,
and Python's cost around them exceeds the arithmetic. Once both trackers have seen both
robots, :class:`FusedFrames` runs the same frame as two calls of the same kernels on the
same arrays:

* :func:`command_frame`: both agents' frames (:func:`agent_frame`) and their wheel commands
  into the world's command delay line; then the physics (:meth:`World.advance`) and the
  referee's contact test, in Python;
* :func:`sense_frame`: the true poses for the referee, the camera's frame into the
  observation delay line (:func:`capture_frame`), and every frame that has arrived folded
  into both trackers (:func:`observe_robots`). That fold starts the next frame in the
  reference; here it closes this one, which changes nothing the trial computes.

The decisions stay in Python between frames, as in the reference. A test holds trials run
this way to the reference (outcomes, durations, the learners' tables) bit for bit.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np

from keepout.control.agent import agent_frame
from keepout.control.tracker import observe_robots
from keepout.sim.camera import capture_frame
from keepout.sim.latency import pop_due_row, push_row
from keepout.sim.world import gather_poses, push_command
from keepout.task.rules import Outcome, judge

if TYPE_CHECKING:
    from keepout.control.agent import Agent
    from keepout.task.trial import Trial

_FRAME_ARGUMENTS = 32  # of agent_frame


@numba.njit(cache=True)
def command_frame(due: np.ndarray, rows: np.ndarray, state: np.ndarray, at: int,
                  first_robot: int, second_robot: int, *frames) -> tuple[int, int, int]:
    """Both agents' :func:`agent_frame` (``frames`` is the first's arguments, then the
    second's), their wheel speeds into the command delay line, due at step ``at`` (the line
    has room for both). Returns ``(agent, failed, result)``: which agent (1, 2) failed and
    how, ``(agent, 0, 0)`` for wheel speeds that are not finite (the earlier agent's stay
    queued, as with :meth:`World.send`), else ``(0, 0, 0)``."""
    first, second = frames[:_FRAME_ARGUMENTS], frames[_FRAME_ARGUMENTS:]
    failed, result = agent_frame(*first)
    if failed:
        return 1, failed, result
    failed, result = agent_frame(*second)
    if failed:
        return 2, failed, result
    first_wheels, second_wheels = first[12], second[12]
    if push_command(due, rows, state, at, first_robot, first_wheels) < 0:
        return 1, 0, 0
    if push_command(due, rows, state, at, second_robot, second_wheels) < 0:
        return 2, 0, 0
    return 0, 0, 0


@numba.njit(cache=True)
def sense_frame(
    qpos: np.ndarray, qpos_index: np.ndarray, noise: np.ndarray, drops: np.ndarray,
    cursor: np.ndarray, sigma: np.ndarray, drop_probability: float, time: float,
    frame: np.ndarray, due: np.ndarray, rows: np.ndarray, state: np.ndarray, at: int,
    step: int, true_poses: np.ndarray,
    a_means: np.ndarray, a_covariances: np.ndarray, a_times: np.ndarray, a_sigmas: np.ndarray,
    a_pose_cov: np.ndarray, a_rows: np.ndarray, a_own_row: int, a_command_times: np.ndarray,
    a_commands: np.ndarray, a_n_commands: int, a_response: np.ndarray, a_last: float,
    b_means: np.ndarray, b_covariances: np.ndarray, b_times: np.ndarray, b_sigmas: np.ndarray,
    b_pose_cov: np.ndarray, b_rows: np.ndarray, b_own_row: int, b_command_times: np.ndarray,
    b_commands: np.ndarray, b_n_commands: int, b_response: np.ndarray, b_last: float,
) -> tuple[int, int, float, float]:
    """After the physics: the true poses into ``true_poses``; the camera's frame (no ball)
    into the observation delay line at step ``at`` (it has room); then each frame due by
    ``step``, oldest first, folded into trackers a and b as :meth:`Tracker.observe` does
    (frames no newer than a tracker's last are skipped). Returns both trackers' commands in
    flight and last capture times."""
    true_poses[:, :] = gather_poses(qpos, qpos_index)
    if capture_frame(qpos, qpos_index, -1, noise, drops, cursor, sigma, 0.0, drop_probability,
                     time, frame):
        push_row(due, rows, state, at, frame)
    n = qpos_index.shape[0]
    slot = pop_due_row(due, state, step)
    while slot >= 0:
        t = rows[slot, 0]
        poses = rows[slot, 1:1 + 3 * n].copy().reshape((n, 3))
        if t > a_last:
            a_n_commands = observe_robots(a_means, a_covariances, a_times, a_sigmas, a_pose_cov,
                                          poses, a_rows, t, a_own_row, a_command_times,
                                          a_commands, a_n_commands, a_response)
            a_last = t
        if t > b_last:
            b_n_commands = observe_robots(b_means, b_covariances, b_times, b_sigmas, b_pose_cov,
                                          poses, b_rows, t, b_own_row, b_command_times,
                                          b_commands, b_n_commands, b_response)
            b_last = t
        slot = pop_due_row(due, state, step)
    return a_n_commands, b_n_commands, a_last, b_last


class FusedFrames:
    """Runs a trial's frames through :func:`command_frame` and :func:`sense_frame`.

    Build it once both trackers have seen both robots (:meth:`Trial.ready`), right after
    :meth:`Trial.sense`; from then on :meth:`advance` replaces :meth:`Trial.advance` followed
    by the next frame's :meth:`Trial.sense`. Needs compiled agents and trackers, and a world
    without a ball.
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
        self._buffers = [(np.empty(6), np.empty(len(agent.kind.wheel_matrix)), np.empty(3))
                         for agent in self.agents]
        self._true_poses = np.empty((len(names), 3))
        self._frame = np.empty(world.observations.rows.shape[1])  # the camera's, scratch
        self._pair = frozenset(agent.name for agent in self.agents)

    def advance(self) -> Outcome | None:
        """One frame: both agents command, the physics runs, the referee judges (the outcome
        is returned, not stored), and the camera frames that arrive by its end go into both
        trackers."""
        world, (first, second) = self.world, self.agents
        (p1, w1, e1), (p2, w2, e2) = self._buffers
        time, line = world.time, world.commands
        if len(line) + 2 > len(line.due):
            line.grow()
        agent, failed, result = command_frame(
            line.due, line.rows, line.state, world.step_count + line.delay_steps,
            self._robots[0], self._robots[1],
            *first.frame_arguments(time, p1, w1, e1), *second.frame_arguments(time, p2, w2, e2))
        if agent:
            self._fail(agent, failed, result)
        first.frame_done(0, 0, p1, e1)
        second.frame_done(0, 0, p2, e2)
        world.advance(world.steps_per_frame)
        touching = self._pair in world.contacts()
        camera, arrivals = world.camera, world.observations
        camera.ready()
        if len(arrivals) == len(arrivals.due):
            arrivals.grow()
        a, b = first.tracker, second.tracker
        a_last, b_last = a.last_observation_time, b.last_observation_time
        a_n, b_n, a_last, b_last = sense_frame(
            world.qpos, world.qpos_index, camera.noise, camera.drops, camera.cursor,
            camera.sigma, camera.drop_probability, world.time, self._frame,
            arrivals.due, arrivals.rows, arrivals.state,
            world.step_count + arrivals.delay_steps, world.step_count, self._true_poses,
            a.means, a.covariances, a.times, a.process_sigmas, a.pose_covariance,
            self._layouts[0], a.own_row, a.command_times, a.commands, a.n_commands,
            a.response_numbers, -math.inf if a_last is None else a_last,
            b.means, b.covariances, b.times, b.process_sigmas, b.pose_covariance,
            self._layouts[1], b.own_row, b.command_times, b.commands, b.n_commands,
            b.response_numbers, -math.inf if b_last is None else b_last)
        a.folded(None if a_last == -math.inf else a_last, a_n)
        b.folded(None if b_last == -math.inf else b_last, b_n)
        poses = self._true_poses.tolist()
        return judge(poses[0], poses[1], touching, world.time, self.trial.config)

    def _fail(self, agent: int, failed: int, result: int) -> None:
        """Raise what the reference frame raises for the failure :func:`command_frame`
        reported."""
        culprit, (predicted, wheels, _) = self.agents[agent - 1], self._buffers[agent - 1]
        if failed:
            culprit.frame_done(failed, result, predicted, wheels)
        self.world.send({culprit.name: wheels})
        raise AssertionError("the reference accepted a command the fused frame refused")
