#!/usr/bin/env python3
"""Measure how the full stack copes with a target inside a parked robot.

For each robot kind and each approach direction (every 45°), a robot starts 0.8 m from a
parked omni robot, facing it, and is sent to a random point inside it (up to 0.19 m from
its centre); five simulated seconds with camera noise and 100 ms latency. A run fails when
the robots ever touch, the parked robot is pushed more than 1 mm, the driver still moves
faster than 0.02 m/s at the end, or it ends more than 3 cm from its last planned goal.
Prints each failure and the count per kind. Usage:
``python scripts/measure_goal_in_obstacle.py --seeds 3``.
"""

from __future__ import annotations

import argparse

import numpy as np

import keepout
from keepout.control.agent import Agent
from keepout.sim import World, WorldConfig


def run(kind: str, target: np.ndarray, start: tuple[float, float, float], seed: int,
        seconds: float = 5.0) -> tuple[bool, float, float, float, float]:
    """(touched, parked robot's displacement, final speed, final distance from the last
    goal, smallest hull gap), m and m/s."""
    config = WorldConfig()
    poses = {"driver": start, "parked": (0.0, 0.0, 0.0)}
    world = World([("driver", kind), ("parked", "omni")], config=config, ball=False, seed=seed,
                  poses=poses)
    observations = world.reset(poses=poses)
    agent = Agent("driver", world.kind("driver"), config, world.field,
                  np.random.default_rng(seed))
    agent.set_target(target)
    touched, gap = False, np.inf
    radii = world.kind("driver").radius + world.kind("parked").radius
    for _ in range(round(seconds / world.frame_dt)):
        observations = world.step_frame({"driver": agent.step(observations, world.time)})
        touched = touched or frozenset(("driver", "parked")) in world.contacts()
        pose, parked = world.true_pose("driver"), world.true_pose("parked")
        gap = min(gap, float(np.hypot(*(pose[:2] - parked[:2]))) - radii)
    goal = agent.plan.goal if agent.plan is not None else target
    return (touched, float(np.hypot(*world.true_pose("parked")[:2])),
            float(np.hypot(*world.true_velocity("driver")[:2])),
            float(np.hypot(*(world.true_pose("driver")[:2] - goal))), gap)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="runs per kind and direction")
    args = parser.parse_args()
    print(f"keepout from {keepout.__file__}")
    rng = np.random.default_rng(1)
    for kind in ("omni", "diff"):
        failed = runs = 0
        for bearing in range(0, 360, 45):
            angle = np.radians(bearing)
            for seed in range(args.seeds):
                a, d = rng.uniform(-np.pi, np.pi), rng.uniform(0.0, 0.19)
                target = np.array([d * np.cos(a), d * np.sin(a)])
                start = (0.8 * np.cos(angle), 0.8 * np.sin(angle), angle + np.pi)
                touched, pushed, speed, error, gap = run(kind, target, start, seed)
                runs += 1
                if touched or pushed > 1e-3 or speed > 0.02 or error > 0.03:
                    failed += 1
                    print(f"  {kind} from {bearing:3d} deg, seed {seed}, target "
                          f"{np.round(target, 3).tolist()}: touched {touched}, pushed "
                          f"{pushed:.4f} m, speed {speed:.3f} m/s, {error:.3f} m from its goal, "
                          f"closest gap {gap:.3f} m")
        print(f"{kind}: {failed} of {runs} runs failed")


if __name__ == "__main__":
    main()
