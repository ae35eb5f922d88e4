"""The robot's frame through the objects' public methods (the tracker's prediction, the
navigator's :meth:`~keepout.control.errt.Navigator.plan`, the motion controller's
:meth:`~keepout.control.motion.MotionController.command` on ruckig's Python binding): the
oracle for :func:`keepout.control.agent.agent_frame`."""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from keepout.control.agent import (
    _HAS_TARGET,
    _HOLD,
    _VELOCITY,
    RobotController,
    leg,
    velocity_frame,
)
from oracles import tracker as oracle_tracker


def frame(controller: RobotController, time: float) -> np.ndarray:
    """Wheel speeds for the frame at ``time`` (s): what the compiled frame fuses, step by step."""
    c = controller
    land = time + c.command_latency
    own = c.tracker.predict_own(land).state
    c.predicted = own
    goal, motion = c._goal, c.motion
    if goal[_HAS_TARGET] == _VELOCITY:
        c._plan = None
        wheels, executed = np.empty(len(c._wheel_matrix)), np.empty(3)
        velocity_frame(own, goal, motion.limit_numbers, motion.setting_numbers,
                       c._wheel_matrix, c._wheel_pinv, c._max_wheel_speed, wheels, executed)
        c.command = executed
        c.tracker.record_command(time, executed)
        return wheels
    if c.target is None:
        c._plan = None
        return c._send(time, motion.command(own, own[:2], heading=own[2]))
    plan = c.navigator.plan(own[:2], c.target, c.obstacle_circles(land))
    c._plan = plan
    wx, wy, tvx, tvy, final = leg.py_func(plan.path, len(plan.path), plan.reached,
                                          motion.limit_numbers)
    if math.isnan(goal[_HOLD]):
        goal[_HOLD] = float(own[2])
    hold = float(goal[_HOLD])
    heading = c.heading if final and c.heading is not None else hold
    if not motion.limits.holonomic:
        heading = c.heading if final else None
    body = motion.command(own, np.array([wx, wy]), np.array([tvx, tvy]), heading=heading,
                          final=final)
    return c._send(time, body)


def install(controller: RobotController, tracker: bool = True) -> RobotController:
    """Make ``controller`` run every frame through the oracles, and its tracker too unless
    ``tracker`` is False (then the two frames fold the same bits in); returns it."""
    controller._frame = partial(frame, controller)
    if tracker:
        oracle_tracker.install(controller.tracker)
    return controller
