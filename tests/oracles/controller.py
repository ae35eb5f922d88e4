"""The robot's frame through the objects' public methods (the tracker's prediction, the
navigator's :meth:`~keepout.control.errt.Navigator.plan`, the motion controller's
:meth:`~keepout.control.motion.MotionController.command` on ruckig's Python binding,
:class:`BindingMotion`): the oracle for :func:`keepout.control.agent.agent_frame`."""

from __future__ import annotations

import math
from functools import partial

import numpy as np
from ruckig import InputParameter, OutputParameter, Result, Ruckig, Synchronization

from keepout.control.agent import (
    GOAL_HOLD,
    GOAL_MODE,
    MODE_VELOCITY,
    RobotController,
    leg,
    velocity_frame,
)
from keepout.control.motion import MotionConfig, MotionController, MotionLimits
from oracles import tracker as oracle_tracker


class BindingMotion(MotionController):
    """:class:`MotionController` solving its trapezoids through ruckig's own Python binding
    (the oracle of the compiled bridge, :func:`keepout.control.ruckig_bridge.trapezoid`)."""

    def __init__(self, limits: MotionLimits, config: MotionConfig | None = None) -> None:
        super().__init__(limits, config)
        # ruckig's control cycle is the lookahead: ``update`` solves and samples there
        self.otg_xy = Ruckig(2, self.config.lookahead)
        self.in_xy = InputParameter(2)
        self.in_xy.synchronization = Synchronization.Phase
        self.in_xy.current_acceleration = [0.0, 0.0]
        self.in_xy.target_acceleration = [0.0, 0.0]
        self.out_xy = OutputParameter(2)
        self.otg_th = Ruckig(1, self.config.lookahead)
        self.in_th = InputParameter(1)
        self.in_th.max_velocity = [limits.angular_speed]
        self.in_th.max_acceleration = [limits.angular_acceleration]
        self.in_th.current_acceleration = [0.0]
        self.in_th.target_velocity = [0.0]
        self.in_th.target_acceleration = [0.0]
        self.out_th = OutputParameter(1)

    def solve_xy(self, request: np.ndarray) -> tuple[float, float]:
        px, py, vx, vy, gx, gy, tvx, tvy, cx, cy, ax, ay = request[:12].tolist()
        inp = self.in_xy
        inp.current_position = [px, py]
        inp.current_velocity = [vx, vy]
        inp.target_position = [gx, gy]
        inp.target_velocity = [tvx, tvy]
        inp.max_velocity = [cx, cy]
        inp.max_acceleration = [ax, ay]
        self.otg_xy.reset()  # solve afresh: an unchanged input would step on along the last
        result = self.otg_xy.update(inp, self.out_xy)
        if result is not Result.Working and result is not Result.Finished:
            raise ValueError(
                f"ruckig could not plan from {[px, py]} {[vx, vy]} to {[gx, gy]}: {result}")
        velocity = self.out_xy.new_velocity
        return velocity[0], velocity[1]

    def solve_turn(self, theta: float, omega: float, goal: float) -> float:
        most = self.limits.angular_speed
        inp = self.in_th
        inp.current_position = [theta]
        inp.current_velocity = [min(max(omega, -most), most)]
        inp.target_position = [goal]
        self.otg_th.reset()
        result = self.otg_th.update(inp, self.out_th)
        if result is not Result.Working and result is not Result.Finished:
            raise ValueError(f"ruckig could not turn from {theta} to {goal}: {result}")
        return self.out_th.new_velocity[0]


def frame(controller: RobotController, motion: BindingMotion, time: float) -> np.ndarray:
    """Wheel speeds for the frame at ``time`` (s): what the compiled frame fuses, step by step."""
    c = controller
    land = time + c.command_latency
    own = c.tracker.predict_own(land).mean
    c.predicted = own
    goal = c.goal
    if goal[GOAL_MODE] == MODE_VELOCITY:
        c.plan = None
        wheels, executed = np.empty(len(c.wheel_matrix)), np.empty(3)
        velocity_frame(own, goal, motion.limit_numbers, motion.setting_numbers,
                       c.wheel_matrix, c.wheel_pinv, c.max_wheel_speed, wheels, executed)
        c.command = executed
        c.tracker.record_command(time, executed)
        return wheels
    if c.target is None:
        c.plan = None
        return c.send(time, motion.command(own, own[:2], heading=own[2]))
    plan = c.navigator.plan(own[:2], c.target, c.obstacle_circles(land))
    c.plan = plan
    wx, wy, tvx, tvy, final = leg.py_func(plan.path, len(plan.path), plan.reached,
                                          motion.limit_numbers)
    if math.isnan(goal[GOAL_HOLD]):
        goal[GOAL_HOLD] = float(own[2])
    hold = float(goal[GOAL_HOLD])
    heading = c.heading if final and c.heading is not None else hold
    if not motion.limits.holonomic:
        heading = c.heading if final else None
    body = motion.command(own, np.array([wx, wy]), np.array([tvx, tvy]), heading=heading,
                          final=final)
    return c.send(time, body)


def install(controller: RobotController, tracker: bool = True) -> RobotController:
    """Make ``controller`` run every frame through the oracles, and its tracker too unless
    ``tracker`` is False (then the two frames fold the same bits in); returns it."""
    controller.frame = partial(frame, controller,
                                BindingMotion(controller.motion.limits, controller.motion.config))
    if tracker:
        oracle_tracker.install(controller.tracker)
    return controller
