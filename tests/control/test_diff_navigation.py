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

TOLERANCE = 0.03  # m: arrived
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
}


def drive(start, target, parked, seed: int) -> tuple[float, set, float]:
    """(final distance to the target, what the driver touched, its worst margin inside
    the field: negative when the hull crossed a wall line)."""
    config = WorldConfig()
    robots = [("driver", "diff")] + [(f"parked{i}", "omni") for i in range(len(parked))]
    poses = {"driver": start} | {f"parked{i}": pose for i, pose in enumerate(parked)}
    world = World(robots, config, ball=False, seed=seed, poses=poses)
    field, radius = world.field, world.kind("driver").radius
    agent = Agent("driver", world.kind("driver"), config, field, seed)
    agent.set_target(target)
    observations, touched, margin = world.reset(), set(), np.inf
    for _ in range(round(6.0 / world.frame_dt)):
        observations = world.step_frame({"driver": agent.step(observations, world.time)})
        touched |= {pair for pair in world.contacts() if "driver" in pair}
        x, y, _ = world.true_pose("driver")
        margin = min(margin, field.half_length - radius - abs(x),
                     field.half_width - radius - abs(y))
    error = float(np.hypot(*(world.true_pose("driver")[:2] - np.asarray(target))))
    return error, touched, margin


#: still failing on the fixed physics: the diff's path following, not its drive. Through a
#: 0.38 m gap between two parked hulls (0.1 m to spare each side) it enters at an angle and
#: touches one; heading fast into a corner it swings 6 cm wide of the straight plan and touches the
#: east wall. Both failed on the old physics too (with four more of these scenarios).
KNOWN_FAILURES = {"through a gap", "into the north-east corner"}


@pytest.mark.parametrize("name", [
    pytest.param(name, marks=pytest.mark.xfail(strict=True, reason="diff path following"))
    if name in KNOWN_FAILURES else name for name in SCENARIOS])
def test_the_diff_robot_arrives_without_contact_inside_the_field(name):
    start, target, parked = SCENARIOS[name]
    for seed in (0, 1):
        error, touched, margin = drive(start, target, parked, seed)
        assert error < TOLERANCE, (name, seed, error)
        assert not touched, (name, seed, touched)
        assert margin > -1e-3, (name, seed, margin)  # the hull's own width, no more
