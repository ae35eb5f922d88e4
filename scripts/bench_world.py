#!/usr/bin/env python3
"""Benchmark the world layer: simulated seconds per wall second, on one core.

For 1 v 1 and 5 v 5 (with ball), measures in the same process:
  * raw physics: ``mujoco.mj_step`` for one frame's steps at a time, nothing else;
  * the world: ``World.step_frame`` with camera noise, 100 ms latency and a new wheel
    command for every robot every frame (the worst case for the command path).
The ratio world / raw says what the camera, delay lines and command path cost on top of
MuJoCo. Usage: ``python scripts/bench_world.py [--seconds 60] [--repeats 3]``.
"""

from __future__ import annotations

import argparse
import os
import time

import mujoco
import numpy as np

from keepout.sim import World, WorldConfig
from keepout.sim.scenarios import teams


def raw_physics(world: World, frames: int, commands: list[np.ndarray]) -> float:
    """The same wheel commands written straight into ``ctrl``: no delay, no camera."""
    model, data, steps = world.model, world.data, world.config.steps_per_frame
    start = time.perf_counter()
    for frame in range(frames):
        data.ctrl[:] = commands[frame % len(commands)]
        mujoco.mj_step(model, data, nstep=steps)
    return time.perf_counter() - start


def full_world(world: World, frames: int, commands: list[dict[str, np.ndarray]]) -> float:
    start = time.perf_counter()
    for frame in range(frames):
        world.step_frame(commands[frame % len(commands)])
    return time.perf_counter() - start


def bench(per_side: int, seconds: float, repeats: int) -> tuple[float, float]:
    robots = teams(per_side, "omni", "diff")
    rng = np.random.default_rng(0)
    world = World(robots, config=WorldConfig(), ball=True, seed=0)
    commands = [
        {n: rng.uniform(-0.3, 0.3, world.kind(n).n_wheels) * world.kind(n).max_wheel_speed
         for n in world.robot_names}
        for _ in range(64)
    ]
    frames = round(seconds / world.frame_dt)
    ctrl = []
    for command in commands:  # the same commands as a full ctrl vector (zero for "grip")
        world.reset()
        world.send(command)
        world.advance(world.config.steps(world.config.command_latency))
        ctrl.append(world.data.ctrl.copy())
    raw, full = [], []
    for _ in range(repeats):  # interleave so both see the same machine load
        world.reset()
        full.append(seconds / full_world(world, frames, commands))
        world.reset()
        raw.append(seconds / raw_physics(world, frames, ctrl))
    return float(np.median(raw)), float(np.median(full))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated s per measurement")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    print(f"{'scenario':<10} {'raw physics':>14} {'world':>14} {'world/raw':>10}")
    for per_side in (1, 5):
        raw, full = bench(per_side, args.seconds, args.repeats)
        print(f"{per_side} v {per_side:<6} {raw:>10.1f} s/s {full:>10.1f} s/s {full / raw:>10.2f}")


if __name__ == "__main__":
    main()
