"""The diff robot under the whole stack, where its old heading-dependent drive failed.

Issue 13, item 1: facing diagonally, the diff robot accelerated and braked at half its rate
under ``implicitfast``, so under ERRT it overshot diagonal targets by tens of centimetres,
grazed walls and touched parked robots. Each scenario here drives it with the default noise
and 100 ms latency, and asks: does it arrive, without touching anything, inside the field?
"""

from __future__ import annotations

import numpy as np
import pytest

from keepout.control.agent import Agent
from keepout.sim import World, WorldConfig
from keepout.sim.config import FieldGeometry

TOLERANCE = 0.03  # m: arrived
RADIUS = 0.09  # m: the diff robot's hull
SCENARIOS = {
    # start pose, target, parked robots
    "through a gap": ((-1.0, -0.6, 0.0), (1.0, 0.6), [(0.0, 0.28, 0.0), (0.0, -0.28, 0.0)]),
    "past a robot on the diagonal": ((-1.0, -0.8, 0.7), (1.0, 0.8), [(0.0, 0.0, 0.0)]),
    "past a robot, facing away": ((-1.0, 0.5, 2.4), (1.0, -0.5), [(0.0, 0.0, 0.0)]),
    "past two robots on the line": ((1.1, 0.9, -2.4), (-1.1, -0.9),
                                    [(0.35, 0.3, 0.0), (-0.4, -0.3, 0.0)]),
    "to the east wall": ((-0.5, -0.3, 0.5), (1.26, 0.3), [(0.4, 0.0, 0.0)]),
    "to the south wall": ((0.3, 0.6, -1.0), (-0.4, -1.01), [(0.0, -0.2, 0.0)]),
    "into the north-east corner": ((-0.6, -0.5, 0.9), (1.25, 1.0), [(0.4, 0.3, 0.0)]),
    "into the south-west corner": ((0.8, 0.6, -2.0), (-1.25, -1.0), [(-0.2, -0.3, 0.0)]),
    # added with the fix (issue 13): other gaps, corners, walls and starting headings
    "north through a gap, facing east": ((-0.6, -0.8, 0.0), (0.5, 0.9),
                                         [(-0.28, 0.1, 0.0), (0.28, 0.1, 0.0)]),
    "through an off-centre gap, facing away": ((1.0, 0.7, 0.3), (-1.0, -0.7),
                                               [(0.1, 0.1, 0.0), (0.1, -0.48, 0.0)]),
    "into the south-east corner, facing away": ((-0.4, 0.5, 2.5), (1.25, -1.0),
                                                [(0.5, -0.3, 0.0)]),
    "into the north-west corner, diagonally": ((0.9, -0.8, 2.3), (-1.25, 1.0),
                                               [(-0.3, 0.2, 0.0)]),
    "along the north wall into a corner": ((-1.1, 0.95, 0.0), (1.25, 0.96), [(0.0, 0.6, 0.0)]),
    "to the west wall at a steep angle": ((0.2, -0.9, 2.0), (-1.26, 0.4), []),
}
SEEDS = (0, 1)
MORE_SEEDS = (2, 3, 4, 5, 6)  # the expensive run's


def drive(start, target, parked, seed: int) -> tuple[float, set, float, float]:
    """(final distance to the target, what the driver touched, its worst margin inside
    the field -- negative when the hull crossed a wall line -- and its hull's least gap to a
    parked hull, m)."""
    config = WorldConfig()
    robots = [("driver", "diff")] + [(f"parked{i}", "omni") for i in range(len(parked))]
    poses = {"driver": start} | {f"parked{i}": pose for i, pose in enumerate(parked)}
    world = World(robots, config, ball=False, seed=seed, poses=poses)
    field, radius = world.field, world.kind("driver").radius
    agent = Agent("driver", world.kind("driver"), config, field, seed)
    agent.set_target(target)
    observations, touched, margin, gap = world.reset(), set(), np.inf, np.inf
    hulls = np.array([pose[:2] for pose in parked]).reshape(-1, 2)
    for _ in range(round(6.0 / world.frame_dt)):
        observations = world.step_frame({"driver": agent.step(observations, world.time)})
        touched |= {pair for pair in world.contacts() if "driver" in pair}
        x, y, _ = world.true_pose("driver")
        margin = min(margin, field.half_length - radius - abs(x),
                     field.half_width - radius - abs(y))
        gap = min([gap, *(np.hypot(*(hulls - (x, y)).T) - 2 * radius)])
    error = float(np.hypot(*(world.true_pose("driver")[:2] - np.asarray(target))))
    return error, touched, margin, gap


@pytest.mark.parametrize("seeds", [
    pytest.param(SEEDS, id="seeds 0-1"),
    pytest.param(MORE_SEEDS, id="seeds 2-6", marks=pytest.mark.expensive)])
@pytest.mark.parametrize("name", SCENARIOS)
def test_the_diff_robot_arrives_without_contact_inside_the_field(name, seeds):
    """Through a 0.38 m gap (0.1 m to spare each side) and into the north-east corner this
    failed before the diff's path following was fixed (issue 13): it aimed along the
    velocity it had, so its heading lagged the way to go; it drove at full speed while far
    off it, sliding sideways into the parked hulls and the walls; it was asked to pass
    waypoints at speeds it could only reach by backing off first; and it planned to brake
    harder than it does, overshooting targets near walls."""
    start, target, parked = SCENARIOS[name]
    field = FieldGeometry()
    # the target's own margin to the walls: the robot may come no more than 1 cm nearer
    # (it brakes in time), and keeps at least half ERRT's 2 cm clearance to parked hulls
    own = min(field.half_length - RADIUS - abs(target[0]),
              field.half_width - RADIUS - abs(target[1]))
    for seed in seeds:
        error, touched, margin, gap = drive(start, target, parked, seed)
        assert error < TOLERANCE, (name, seed, error)
        assert not touched, (name, seed, touched)
        assert margin > -1e-3, (name, seed, margin)  # the hull's own width, no more
        assert margin > min(own, 0.3) - 0.01, (name, seed, margin, own)
        assert gap > 0.01, (name, seed, gap)
