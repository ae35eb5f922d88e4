#!/usr/bin/env python3
"""Benchmark keepout training on one core: trials per minute and simulated seconds per wall
second with both learners on, beside raw physics of the same world in the same run, and a
profile of where the time goes.

Usage: ``python scripts/bench_keepout.py [--trials 200] [--attacker wolf --defender wolf]``.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import mujoco
import numpy as np

from keepout.task.training import Run, TrainConfig, read_log
from keepout.task.trial import start_poses

CATEGORIES = (  # first match wins: (label, substring of the function's file or name)
    ("physics (mj_step)", "mj_step"),
    ("world: camera, delay lines, contacts", "keepout/sim/"),
    ("tracker", "keepout/control/tracker"),
    ("tracker", "keepout/control/response"),
    ("motion control (ruckig)", "keepout/control/motion"),
    ("motion control (ruckig)", "ruckig"),
    ("ERRT navigator", "keepout/control/errt"),
    ("agent glue", "keepout/control/"),
    ("tile coding", "keepout/learning/tiles"),
    ("GraWoLF", "keepout/learning/"),
    ("keepout task glue", "keepout/task/"),
)


def record_motions(run: Run, trials: int) -> list[tuple[dict, list[np.ndarray]]]:
    """Start poses and the motors' set-points each frame of some trials."""
    motions = []

    def on_frame(trial) -> None:
        motions[-1][1].append(trial.world.data.ctrl.copy())

    for k in range(trials):
        bearing_trial = run.match.begin([123, k])
        motions.append((start_poses(bearing_trial.bearing, run.config.keepout), []))
        run.match.run_trial(run.players, [123, k], on_frame=on_frame)
    return motions


def raw_physics_speed(run: Run, motions: list[tuple[dict, list[np.ndarray]]]) -> float:
    """The same motions with nothing but MuJoCo: set-points written straight to ``ctrl``."""
    world = run.match.world
    model, data, steps = world.model, world.data, world.config.steps_per_frame
    simulated, wall = 0.0, 0.0
    for poses, controls in motions:
        world.reset(poses)
        start = time.perf_counter()
        for ctrl in controls:
            data.ctrl[:] = ctrl
            mujoco.mj_step(model, data, nstep=steps)
        wall += time.perf_counter() - start
        simulated += len(controls) * world.frame_dt
    return simulated / wall


def categorise(stats: pstats.Stats) -> dict[str, float]:
    totals: dict[str, float] = defaultdict(float)
    for (filename, _, name), (_, _, tottime, _, _) in stats.stats.items():
        where = f"{filename}:{name}"
        label = next((lab for lab, key in CATEGORIES if key in where), "numpy, filterpy, other")
        totals[label] += tottime
    return dict(totals)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--attacker", default="wolf")
    parser.add_argument("--defender", default="wolf")
    parser.add_argument("--profile-trials", type=int, default=40)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    with tempfile.TemporaryDirectory() as folder:
        config = TrainConfig(attacker=args.attacker, defender=args.defender,
                             trials=args.trials, checkpoint_every=10**9)
        run = Run(config, Path(folder) / "run")
        run.match.run_trial(  # warm-up: numba compilation, caches
            {"attacker": run.players["attacker"], "defender": run.players["defender"]}, [99, 0])
        run = Run(config, Path(folder) / "timed")
        start = time.perf_counter()
        summary = run.train()
        wall = time.perf_counter() - start
        simulated = sum(r["time"] for r in read_log(run.log_path))
        raw = raw_physics_speed(run, record_motions(run, 40))

        profiled = Run(TrainConfig(attacker=args.attacker, defender=args.defender,
                                   trials=args.profile_trials, checkpoint_every=10**9, seed=7),
                       Path(folder) / "profiled")
        profiler = cProfile.Profile()
        profiler.enable()
        profiled.train()
        profiler.disable()
    speed = simulated / wall
    print(f"{args.attacker} v {args.defender}: {summary.trials} trials in {wall:.1f} s "
          f"({summary.trials / wall * 60:.0f} trials/min), {simulated:.0f} simulated s, "
          f"mean trial {simulated / summary.trials:.2f} s")
    print(f"training: {speed:.1f} simulated s per wall s; raw physics of the same world and "
          f"motions: {raw:.1f}; ratio {speed / raw:.2f}")
    print(f"4,000 trials of this length would take {4000 * wall / summary.trials / 60:.1f} min")
    totals = categorise(pstats.Stats(profiler))
    whole = sum(totals.values())
    print("where the time goes (cProfile, own time):")
    for label, seconds in sorted(totals.items(), key=lambda item: -item[1]):
        print(f"  {label:<40} {seconds / whole:6.1%}")


if __name__ == "__main__":
    main()
