#!/usr/bin/env python3
"""Benchmark the world layer: simulated seconds per wall second, on one core.

For 1 v 1 and 5 v 5 (with ball), measures in the same process:
  * raw physics: ``mujoco.mj_step`` for one frame's steps at a time, nothing else;
  * the world: ``World.step_frame`` with camera noise, 100 ms latency and a new wheel
    command for every robot every frame (the worst case for the command path).
The ratio world / raw (the median over repeats of each repeat's paired ratio: raw MuJoCo
replays the world's own motor set-points every 2 simulated s) says what the camera, delay
lines and command path cost on top of MuJoCo.
Usage: ``python scripts/bench_world.py [--seconds 60] [--repeats 3]``.
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from paired import paired

from keepout.sim import World, WorldConfig
from keepout.sim.scenarios import teams


def bench(per_side: int, seconds: float, repeats: int) -> tuple[float, float, float]:
    """Median raw and world simulated s per wall s, and the median paired ratio."""
    robots = teams(per_side, "omni", "diff")
    rng = np.random.default_rng(0)
    world = World(robots, config=WorldConfig(), ball=True, seed=0)
    commands = [
        {n: rng.uniform(-0.3, 0.3, world.kind(n).n_wheels) * world.kind(n).max_wheel_speed
         for n in world.robot_names}
        for _ in range(64)
    ]
    frames = round(seconds / world.frame_dt)
    raw, full = [], []
    for _ in range(repeats):
        world.reset()
        world_wall, raw_wall = paired(
            world, frames, lambda k: world.step_frame(commands[k % len(commands)]))
        full.append(seconds / world_wall)
        raw.append(seconds / raw_wall)
    ratios = np.array(full) / np.array(raw)
    return float(np.median(raw)), float(np.median(full)), float(np.median(ratios))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated s per measurement")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    print(f"{'scenario':<10} {'raw physics':>14} {'world':>14} {'world/raw':>10}")
    for per_side in (1, 5):
        raw, full, ratio = bench(per_side, args.seconds, args.repeats)
        print(f"{per_side} v {per_side:<6} {raw:>10.1f} s/s {full:>10.1f} s/s {ratio:>10.2f}")


if __name__ == "__main__":
    main()
