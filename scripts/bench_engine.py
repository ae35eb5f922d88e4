#!/usr/bin/env python3
"""Benchmark the engine: N robots with the ball, every robot running its whole stack every
frame (tracker, ERRT round every other robot, ruckig, wheels), a tactic sending each robot
to a new random point every second and deciding every 3 frames; beside raw MuJoCo replaying
the same motor set-points, paired chunk by chunk in one run (:mod:`paired`).

A twin engine (the same seeds) plays each chunk first, untimed, one frame per call, to
record the set-points every frame ran under; the engine is deterministic, so they are the
timed engine's (many frames per call).

Usage: ``python scripts/bench_engine.py [--seconds 10] [--robots 1 2 6 10]``. Prints, per
team size, the engine's speed as a multiple of raw physics and microseconds per robot per
frame (all of it, and beyond the physics).
"""

from __future__ import annotations

import argparse
import os
import time

import mujoco
import numpy as np
from paired import replay_raw

from keepout.engine import Engine, controllers_for
from keepout.sim import World

FRAMES_PER_DECISION = 3
CHUNK = 30  # frames timed between raw replays


def scenario(n_robots: int, seed: int = 1) -> tuple[Engine, np.random.Generator]:
    """``n_robots`` robots (two teams, omni and diff mixed) and the ball."""
    robots = [(f"{'home' if i % 2 == 0 else 'away'}{i // 2}", "omni" if i % 4 < 2 else "diff")
              for i in range(n_robots)]
    world = World(robots, ball=True, seed=seed)
    return Engine(world, controllers_for(world, seed)), np.random.default_rng(seed)


def decide(engine: Engine, rng: np.random.Generator, frame: int) -> None:
    """Every second, every robot to a new random point of the field."""
    if frame % round(1 / engine.world.frame_dt):
        return
    field = engine.world.field
    for i in range(len(engine.controllers)):
        engine.record.go_to(i, rng.uniform(-1, 1) * (field.half_length - 0.3),
                            rng.uniform(-1, 1) * (field.half_width - 0.3))


def play(engine: Engine, rng: np.random.Generator, first: int, frames: int,
         controls: list | None = None) -> None:
    """Frames ``first`` to ``first + frames``, deciding every 3 frames; one frame per call
    when recording ``controls`` (the set-points each frame's steps start under)."""
    for frame in range(first, first + frames, FRAMES_PER_DECISION):
        decide(engine, rng, frame)
        engine.sense()
        if controls is None:
            engine.advance(FRAMES_PER_DECISION)
            continue
        for _ in range(FRAMES_PER_DECISION):
            controls.append(engine.world.data.ctrl.copy())
            engine.advance(1)
            engine.sense()


def measure(n_robots: int, frames: int) -> tuple[float, float]:
    """(engine wall s, raw physics wall s) for ``frames`` frames of ``n_robots``."""
    (engine, rng), (twin, twin_rng) = scenario(n_robots), scenario(n_robots)
    world = engine.world
    model, data = world.model, world.data
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    start_state = np.empty(mujoco.mj_stateSize(model, spec))
    end_state = np.empty_like(start_state)
    engine_wall = raw_wall = 0.0
    for first in range(0, frames, CHUNK):
        controls: list[np.ndarray] = []
        play(twin, twin_rng, first, CHUNK, controls)
        mujoco.mj_getState(model, data, start_state, spec)
        start = time.perf_counter()
        play(engine, rng, first, CHUNK)
        engine_wall += time.perf_counter() - start
        if not np.array_equal(world.qpos, twin.world.qpos):
            raise AssertionError("the twin played another match than the timed engine")
        mujoco.mj_getState(model, data, end_state, spec)
        mujoco.mj_setState(model, data, start_state, spec)
        raw_wall += replay_raw(world, controls)
        mujoco.mj_setState(model, data, end_state, spec)
    return engine_wall, raw_wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated per size")
    parser.add_argument("--robots", type=int, nargs="+", default=[1, 2, 6, 10])
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    measure(2, CHUNK)  # numba's kernels, caches
    print(f"load average {os.getloadavg()[0]:.2f}")
    for n in args.robots:
        world_frames = int(round(args.seconds * 30 / CHUNK)) * CHUNK
        engine_wall, raw_wall = measure(n, world_frames)
        per_robot = 1e6 * engine_wall / (world_frames * n)
        beyond = 1e6 * (engine_wall - raw_wall) / (world_frames * n)
        print(f"{n:2d} robots + ball: {raw_wall / engine_wall:.2f} x raw physics; "
              f"{per_robot:.0f} us/robot/frame in all, {beyond:.0f} beyond the physics "
              f"({world_frames} frames, engine {engine_wall:.2f} s, raw {raw_wall:.2f} s)")
    print(f"load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
