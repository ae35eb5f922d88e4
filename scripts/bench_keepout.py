#!/usr/bin/env python3
"""Benchmark keepout training on one core: trials per minute and simulated seconds per wall
second with both learners on, beside raw physics replaying the same motions (interleaved a
chunk of trials at a time, so both see the same machine load), and a profile of where the
time goes.

Usage: ``python scripts/bench_keepout.py [--trials 200] [--chunk 25] [--attacker wolf
--defender wolf] [--split]``.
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

import numpy as np
from paired import replay_raw

from keepout.task.training import Run, TrainConfig
from keepout.task.trial import start_poses

CATEGORIES = (  # first match wins: (label, substring of the function's file or name)
    ("decision loop, compiled: decisions, frames, physics", "decision_loop/run_decisions"),
    ("physics (mj_step)", "mj_step"),
    ("engine frames: every robot's stack, trackers, camera", "keepout/engine/"),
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


def interleaved(run: Run, twin: Run, trials: int, chunk: int) -> tuple[float, float, float]:
    """Train ``trials`` trials (both players as configured), ``chunk`` at a time, replaying
    each chunk's motions on raw MuJoCo straight after it, so that both see the same machine
    load. ``twin`` (the same configuration) plays each chunk first, untimed, recording the
    motors' set-points every frame: a recording hook would make the timed run stop after
    every frame, and training is deterministic, so the twin's motions are the timed run's.
    A chunk of one trial would put raw MuJoCo between every two trials, cooling the caches
    that training alone keeps warm; chunks of a few dozen (a fraction of a second) keep the
    pairing and time training as it runs.

    Returns (simulated s, wall s training, wall s raw physics). Raw physics writes the
    motors' set-points of each frame straight to ``ctrl`` and steps, nothing else.
    """
    match, config = run.match, run.config
    world = match.world
    simulated = train_wall = raw_wall = 0.0
    for first in range(0, trials, chunk):
        chunk_trials = range(first, min(first + chunk, trials))
        motions = []  # (trial, duration, the set-points each frame's steps ran under)
        for k in chunk_trials:
            controls = [np.zeros(world.model.nu)]

            def record(trial, out: list[np.ndarray] = controls) -> None:
                out.append(trial.world.data.ctrl.copy())

            played = twin.match.run_trial(twin.players, [config.seed, k], on_frame=record)
            motions.append((k, played.duration, controls))
        start = time.perf_counter()
        durations = [match.run_trial(run.players, [config.seed, k]).duration
                     for k in chunk_trials]
        train_wall += time.perf_counter() - start
        if durations != [duration for _, duration, _ in motions]:
            raise AssertionError("the twin run played other trials than the timed run")
        simulated += sum(durations)
        for k, _, controls in motions:
            world.reset(start_poses(match.begin([config.seed, k]).bearing, config.keepout))
            raw_wall += replay_raw(world, controls[:-1])  # the last come after the last frame
    return simulated, train_wall, raw_wall


def frame_split(run: Run, twin: Run, trials: int, chunk: int) -> None:
    """:func:`interleaved` with explicit timers round the timed run's compiled decision-loop
    calls and its first frames through the objects (not profiled, so the Python is not
    slowed): prints each part's microseconds per frame and the rest (a trial's set-up, the
    loop's loads, stops and stores, the result) per trial."""
    spent = {"loop": 0.0, "loop frames": 0, "objects": 0.0, "object frames": 0}
    loop, engine = run.match._loop, run.match.engine
    entry, advance = loop._entry, engine.advance

    def timed_entry(*arguments):  # noqa: ANN002, ANN202
        call = entry(*arguments)

        def timed(*values):  # noqa: ANN002, ANN202
            start = time.perf_counter()
            stop = call(*values)
            spent["loop"] += time.perf_counter() - start
            spent["loop frames"] += stop.frames
            return stop
        return timed

    def timed_advance(frames: int = 1):  # noqa: ANN202
        start = time.perf_counter()
        done = advance(frames)
        spent["objects"] += time.perf_counter() - start
        spent["object frames"] += done.frames
        return done

    loop._entry, engine.advance = timed_entry, timed_advance
    simulated, wall, raw_wall = interleaved(run, twin, trials, chunk)
    frames = spent["loop frames"] + spent["object frames"]
    rest = wall - spent["loop"] - spent["objects"]
    print(f"{frames} frames ({frames / trials:.1f} a trial), ratio {raw_wall / wall:.2f}; "
          f"microseconds per frame: all {wall / frames * 1e6:.1f}, raw physics "
          f"{raw_wall / frames * 1e6:.1f}")
    print(f"  decision loop, compiled: {spent['loop'] / frames * 1e6:.1f}")
    print(f"  first frames through the objects: {spent['objects'] / frames * 1e6:.1f} "
          f"({spent['object frames'] / trials:.1f} a trial)")
    print(f"  the rest: {rest / frames * 1e6:.1f} ({rest / trials * 1e6:.0f} a trial, "
          f"{rest / wall:.1%} of the time)")


def categorise(stats: pstats.Stats) -> dict[str, float]:
    totals: dict[str, float] = defaultdict(float)
    for (filename, _, name), (_, _, tottime, _, _) in stats.stats.items():
        # a kernel called through its entry point (keepout.compiled.entry_point) is a
        # built-in, named by its module: "<built-in method keepout.engine.frame.run_frames>"
        where = f"{filename}:{name}".replace("keepout.", "keepout/").replace(".", "/")
        label = next((lab for lab, key in CATEGORIES if key in where), "numpy, filterpy, other")
        totals[label] += tottime
    return dict(totals)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--attacker", default="wolf")
    parser.add_argument("--defender", default="wolf")
    parser.add_argument("--profile-trials", type=int, default=40)
    parser.add_argument("--chunk", type=int, default=25,
                        help="trials trained between raw replays (see interleaved)")
    parser.add_argument("--split", action="store_true",
                        help="time the parts of a frame instead (see frame_split)")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    with tempfile.TemporaryDirectory() as folder:
        config = TrainConfig(attacker=args.attacker, defender=args.defender,
                             trials=args.trials, checkpoint_every=10**9)
        interleaved(Run(config, Path(folder) / "warm-up"), Run(config, Path(folder) / "twin-0"),
                    3, 3)  # numba kernels, caches
        run, twin = Run(config, Path(folder) / "timed"), Run(config, Path(folder) / "twin")
        if args.split:
            frame_split(run, twin, args.trials, args.chunk)
            return
        simulated, wall, raw_wall = interleaved(run, twin, args.trials, args.chunk)
        profiled = Run(TrainConfig(attacker=args.attacker, defender=args.defender,
                                   trials=args.profile_trials, checkpoint_every=10**9, seed=7),
                       Path(folder) / "profiled")
        profiler = cProfile.Profile()
        profiler.enable()
        profiled.train()
        profiler.disable()
    speed, raw = simulated / wall, simulated / raw_wall
    print(f"{args.attacker} v {args.defender}: {args.trials} trials in {wall:.1f} s "
          f"({args.trials / wall * 60:.0f} trials/min), {simulated:.0f} simulated s, "
          f"mean trial {simulated / args.trials:.2f} s")
    print(f"training: {speed:.1f} simulated s per wall s; raw physics of the same motions, "
          f"interleaved {args.chunk} trials at a time: {raw:.1f}; ratio {speed / raw:.2f}")
    print(f"4,000 trials of this length would take {4000 * wall / args.trials / 60:.1f} min")
    totals = categorise(pstats.Stats(profiler))
    whole = sum(totals.values())
    print("where the time goes (cProfile, own time):")
    for label, seconds in sorted(totals.items(), key=lambda item: -item[1]):
        print(f"  {label:<40} {seconds / whole:6.1%}")


if __name__ == "__main__":
    main()
