"""Drive a robot around a parked one with the full stack: the check the CLI and tests share.

A robot of a given kind starts at rest, is sent to a target 2 m away on the far side of a
parked robot, and runs tracker -> ERRT -> motion control every frame through the world's
noise and latency. The result reports how close it came to the target and to the parked
robot, whether they touched, and how fast the loop ran.
"""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from keepout.control.agent import RobotController

if TYPE_CHECKING:
    from keepout.sim.config import WorldConfig


@dataclass(frozen=True)
class DriveResult:
    """Outcome of one drive (SI units).

    Attributes:
        kind: robot kind driven.
        arrival_error: distance from the target at the end, m (the target as the agent
            took it: clamped into the reachable field when nearer a wall).
        arrival_time: first time (since the first command could act) the robot was within
            ``tolerance`` of the target and stayed there, s; NaN if never.
        min_clearance: smallest gap between the two hulls, m.
        touched: the robots were ever in contact.
        overshoot: farthest the robot went past the target along the start-target line, m.
        max_speed: largest true speed, m/s.
        max_wheel: largest wheel command sent, rad/s.
        sim_seconds, wall_seconds: simulated and elapsed time of the loop.
        reached: the last plan reached the goal.
    """

    kind: str
    arrival_error: float
    arrival_time: float
    min_clearance: float
    touched: bool
    overshoot: float
    max_speed: float
    max_wheel: float
    sim_seconds: float
    wall_seconds: float
    reached: bool

    @property
    def speed_ratio(self) -> float:
        """Simulated seconds per wall second."""
        return self.sim_seconds / self.wall_seconds


def drive_around(
    kind: str,
    *,
    seed: int = 0,
    duration: float = 4.0,
    start: tuple[float, float, float] = (-1.0, 0.0, 0.0),
    target: tuple[float, float] = (1.0, 0.0),
    parked: tuple[float, float, float] = (0.0, 0.0, 0.0),
    tolerance: float = 0.03,
    config: WorldConfig | None = None,
) -> DriveResult:
    """Drive ``kind`` from ``start`` to ``target`` past a robot parked at ``parked``.

    ``config`` is a ``WorldConfig`` (default: the world's defaults, noise and 100 ms
    latency).
    """
    from keepout.sim import World, WorldConfig

    cfg = config if config is not None else WorldConfig()
    poses = {"driver": start, "parked": parked}
    world = World(
        [("driver", kind), ("parked", "omni")], config=cfg, ball=False, seed=seed, poses=poses
    )
    observations = world.reset(poses=poses)
    agent = RobotController("driver", world.kind("driver"), cfg, world.field,
                            np.random.default_rng(seed))
    agent.set_target(target)
    goal = agent.target  # (clamped into the reachable field, with a warning, if need be)
    radii = world.kind("driver").radius + world.kind("parked").radius
    act_from = cfg.observation_latency + cfg.command_latency
    min_clearance, touched, max_speed, max_wheel = np.inf, False, 0.0, 0.0
    inside_since, overshoot = np.nan, 0.0
    axis = goal - np.asarray(start[:2], dtype=float)
    axis /= np.hypot(*axis)
    frames = int(round(duration / world.frame_dt))
    began = wallclock.perf_counter()
    for _ in range(frames):
        wheels = agent.step(observations, world.time)
        max_wheel = max(max_wheel, float(np.max(np.abs(wheels))))
        observations = world.step_frame({"driver": wheels})
        pose = world.true_pose("driver")
        gap = float(np.hypot(*(pose[:2] - world.true_pose("parked")[:2]))) - radii
        min_clearance = min(min_clearance, gap)
        touched = touched or frozenset(("driver", "parked")) in world.contacts()
        max_speed = max(max_speed, float(np.hypot(*world.true_velocity("driver")[:2])))
        overshoot = max(overshoot, float(np.dot(pose[:2] - goal, axis)))
        near = float(np.hypot(*(pose[:2] - goal))) <= tolerance
        if near and np.isnan(inside_since):
            inside_since = world.time - act_from
        elif not near:
            inside_since = np.nan
    wall = wallclock.perf_counter() - began
    error = float(np.hypot(*(world.true_pose("driver")[:2] - goal)))
    reached = agent.plan is not None and agent.plan.reached
    return DriveResult(
        kind,
        error,
        float(inside_since),
        min_clearance,
        touched,
        overshoot,
        max_speed,
        max_wheel,
        world.time,
        wall,
        reached,
    )
