#!/usr/bin/env python3
"""Benchmark the control stack: per-call costs and the 1 v 1 full agent loop, on one core.

Measures, in one process:
  * tracker: one agent's ``observe`` of a frame (two robots) -- median and 99th percentile;
  * own prediction through the latency (``predict_own``);
  * motion control: one ``MotionController.command`` call (omni and diff);
  * ERRT: one ``Navigator.plan`` with the straight line clear and with a robot in the way;
  * 1 v 1 (omni v diff, 100 ms latency, noise): simulated seconds per wall second of the
    full loop (both robots run ``Agent.step`` every frame, targets switching sides every
    2 s) and of raw physics (``mj_step`` only) replaying the same motions, paired every 2
    simulated seconds so that both see the same machine load, then of the world layer
    (``step_frame``) replaying the loop's commands; then a profile of where the loop's time
    goes.
Usage: ``python scripts/bench_control.py [--seconds 30] [--repeats 3]``.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import time

import numpy as np
from paired import paired

from keepout.control.agent import Agent
from keepout.control.errt import Navigator
from keepout.control.motion import MotionController, MotionLimits
from keepout.control.tracker import Tracker
from keepout.sim import World, WorldConfig
from keepout.sim.config import FieldGeometry
from keepout.sim.robots import robot_kind

POSES = {"attacker": (-1.0, 0.3, 0.0), "defender": (1.0, -0.3, np.pi)}
TARGETS = {"attacker": [(1.0, 0.3), (-1.0, 0.3)], "defender": [(-1.0, -0.3), (1.0, -0.3)]}


def timed(fn, n: int) -> tuple[float, float]:
    """Median and 99th percentile of ``fn()``, microseconds."""
    for _ in range(min(n, 50)):
        fn()
    samples = np.empty(n)
    for i in range(n):
        start = time.perf_counter()
        fn()
        samples[i] = time.perf_counter() - start
    return float(np.median(samples) * 1e6), float(np.percentile(samples, 99) * 1e6)


def component_costs(n: int) -> list[tuple[str, float, float]]:
    omni, diff = robot_kind("omni"), robot_kind("diff")
    rng = np.random.default_rng(0)

    class Frame:
        names = ("attacker", "defender")
        ball = None

        def __init__(self, t: float) -> None:
            self.time = t
            self.poses = np.array([[0.01 * t, 0.0, 0.0], [0.5, -0.01 * t, 3.0]])
            self.poses += rng.normal(scale=0.002, size=(2, 3))

    tracker = Tracker("attacker", omni, 0.1 / 3)
    frames = iter(Frame(k / 30) for k in range(10 * n + 200))

    def observe() -> None:
        tracker.observe(next(frames))
        tracker.record_command(tracker.last_observation_time, np.array([0.5, 0.0, 0.0]))

    rows = [("tracker observe (2 robots)", *timed(observe, n))]
    rows.append(
        (
            "tracker predict_own",
            *timed(lambda: tracker.predict_own(tracker.last_observation_time + 0.1), n),
        )
    )
    state = np.array([0.0, 0.0, 0.3, 0.5, 0.1, 0.2])
    for kind in (omni, diff):
        control = MotionController(MotionLimits.of(kind))
        rows.append(
            (
                f"motion command ({kind.name})",
                *timed(lambda c=control: c.command(state, np.array([1.0, 0.5])), n),
            )
        )
    nav = Navigator(FieldGeometry(), 0.09, np.random.default_rng(1))
    clear = np.array([[0.0, 0.8, 0.09]])
    blocked = np.array([[0.0, 0.0, 0.09]])
    start, goal = np.array([-1.0, 0.0]), np.array([1.0, 0.0])
    rows.append(("ERRT plan, line clear", *timed(lambda: nav.plan(start, goal, clear), n)))
    rows.append(("ERRT plan, robot in the way", *timed(lambda: nav.plan(start, goal, blocked), n)))
    return rows


def make_world() -> World:
    return World(
        [("attacker", "omni"), ("defender", "diff")],
        config=WorldConfig(),
        ball=False,
        seed=0,
        poses=POSES,
    )


def agent_loop(
    world: World, frames: int, seed: int, chunk: int = 60
) -> tuple[float, float, list[dict[str, np.ndarray]]]:
    """Both robots run the full agent loop for ``frames`` frames; after every ``chunk``
    frames raw MuJoCo replays those frames' motions from the chunk's starting state, so
    that each pair of timings sees the same machine load. Returns the loop's wall time, the
    raw replays' wall time and the wheel commands sent each frame."""
    agents = {
        n: Agent(n, world.kind(n), world.config, world.field, np.random.default_rng(seed + i))
        for i, n in enumerate(world.robot_names)
    }
    observations = world.reset(poses=POSES)
    switch = round(2.0 / world.frame_dt)
    sent = []

    def run_frame(frame: int) -> None:
        nonlocal observations
        if frame % switch == 0:
            for n, a in agents.items():
                a.set_target(TARGETS[n][(frame // switch) % 2])
        commands = {n: a.step(observations, world.time) for n, a in agents.items()}
        observations = world.step_frame(commands)
        sent.append(commands)

    loop_wall, raw_wall = paired(world, frames, run_frame, chunk)
    return loop_wall, raw_wall, sent


def world_only(world: World, sent: list[dict[str, np.ndarray]]) -> float:
    """The world layer (delay lines, camera) replaying the loop's wheel commands."""
    world.reset(poses=POSES)
    start = time.perf_counter()
    for commands in sent:
        world.step_frame(commands)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated s per measurement")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--calls", type=int, default=3000, help="calls per component timing")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    print(f"{'component':<30}{'median us':>12}{'p99 us':>12}")
    for name, median, p99 in component_costs(args.calls):
        print(f"{name:<30}{median:>12.1f}{p99:>12.1f}")
    world = make_world()
    frames = round(args.seconds / world.frame_dt)
    agent_loop(world, 60, 0)  # load the compiled kernels
    raw, full, loop = [], [], []
    for r in range(args.repeats):
        loop_wall, raw_wall, sent = agent_loop(world, frames, r)
        loop.append(args.seconds / loop_wall)
        raw.append(args.seconds / raw_wall)
        full.append(args.seconds / world_only(world, sent))
    raw_s, world_s, loop_s = (float(np.median(x)) for x in (raw, full, loop))
    ratios = np.array(loop) / np.array(raw)  # each repeat against its own paired replays
    print(f"\n1 v 1, {args.seconds:.0f} simulated s, median of {args.repeats} (sim s per wall s):")
    print(
        f"  raw physics {raw_s:8.1f}   world {world_s:8.1f}   full agent loop {loop_s:8.1f}"
        f"   loop / raw {np.median(ratios):.2f} (repeats {ratios.min():.2f}-{ratios.max():.2f})"
    )
    profile = cProfile.Profile()
    profile.runcall(agent_loop, world, frames, 99)
    out = io.StringIO()
    pstats.Stats(profile, stream=out).sort_stats("tottime").print_stats(12)
    print("\nwhere the full loop's time goes (cProfile, tottime):")
    print("\n".join(line for line in out.getvalue().splitlines()[6:] if line.strip()))


if __name__ == "__main__":
    main()
