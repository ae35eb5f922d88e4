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
import time

import mujoco
import numpy as np

from keepout.sim import World, WorldConfig
from keepout.sim.scenarios import teams


def paired(world: World, frames: int, commands: list[dict[str, np.ndarray]],
           chunk: int = 60) -> tuple[float, float]:
    """The world for ``frames`` frames; after every ``chunk`` frames raw MuJoCo replays
    those frames' motor set-points from the chunk's starting state, so that each pair of
    timings sees the same motions and the same machine load. Returns (world, raw) wall s."""
    model, data, steps = world.model, world.data, world.config.steps_per_frame
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    start_state = np.empty(mujoco.mj_stateSize(model, spec))
    end_state = np.empty_like(start_state)
    world_wall = raw_wall = 0.0
    for first in range(0, frames, chunk):
        mujoco.mj_getState(model, data, start_state, spec)
        controls = []
        start = time.perf_counter()
        for frame in range(first, min(first + chunk, frames)):
            controls.append(data.ctrl.copy())  # what this frame's steps run under
            world.step_frame(commands[frame % len(commands)])
        world_wall += time.perf_counter() - start
        mujoco.mj_getState(model, data, end_state, spec)
        mujoco.mj_setState(model, data, start_state, spec)
        start = time.perf_counter()
        for ctrl in controls:
            data.ctrl[:] = ctrl
            mujoco.mj_step(model, data, nstep=steps)
        raw_wall += time.perf_counter() - start
        mujoco.mj_setState(model, data, end_state, spec)
    return world_wall, raw_wall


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
        world_wall, raw_wall = paired(world, frames, commands)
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
