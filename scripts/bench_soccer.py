"""Benchmark: a 5 v 5 soccer match on the engine against raw MuJoCo replaying its set-points.

The match runs with the ball, every robot running a tactic (the default line-up) and its
whole stack (tracker, ERRT, trapezoids, kicker and dribbler, referee). Each frame's wheel
set-points are recorded (the command latency is exactly one frame, so the set-points change
only at frame boundaries), then a fresh copy of the same MuJoCo model replays them with
``mj_step`` alone: raw physics, the ball's contacts included. The ratio is raw time over
match time (1.0: the match costs nothing over physics).

The two are paired finely: the run is cut into chunks of ``--chunk`` simulated seconds, and
each chunk of the match is followed at once by the raw replay of that chunk's set-points
(the replay carries on from where the last chunk's left off, so all chunks together are
the same work as one long replay). A burst of load from elsewhere on the machine then lands
on both sides of one chunk, or on one chunk only, not on a whole side: the median of the
chunks' ratios (with a distribution-free 95 % interval) says how steady the figure is, and
the total (summed times, as before) is the figure itself. Both are given for wall time and
for the process's CPU time (which a machine shared with other work inflates less).

    python scripts/bench_soccer.py [--seconds 20] [--decision-frames 1] [--seed 0] [--chunk 2]
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np
from scipy.stats import binom

from keepout.cli.soccer import team_tactics
from keepout.soccer.match import Match


def median_interval(values: list[float], level: float = 0.95) -> tuple[float, float, float]:
    """The median of ``values`` and a distribution-free ``level`` interval for it (the
    order statistics a binomial(n, 1/2) count puts the median between)."""
    x = np.sort(np.asarray(values, dtype=float))
    n = len(x)
    lo = int(binom.ppf((1 - level) / 2, n, 0.5))  # 0-based: the lo-th smallest
    lo = min(max(lo - 1, 0), n - 1)
    return float(np.median(x)), float(x[lo]), float(x[n - 1 - lo])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--decision-frames", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--warmup", type=float, default=2.0, help="untimed seconds first")
    parser.add_argument("--chunk", type=float, default=2.0,
                        help="simulated seconds per paired chunk (match, then its replay)")
    args = parser.parse_args()
    if args.seconds <= 0 or args.chunk <= 0:
        parser.error(f"--seconds and --chunk must be > 0, got {args.seconds}, {args.chunk}")

    match = Match(team_tactics("5"), team_tactics("5"), seed=args.seed,
                  seconds=args.warmup + args.seconds + 10, decision_frames=args.decision_frames)
    world = match.world
    while world.time < args.warmup:  # compile and settle, untimed
        match.step()
    data = mujoco.MjData(world.model)
    data.qpos[:], data.qvel[:] = world.data.qpos, world.data.qvel
    mujoco.mj_forward(world.model, data)
    frames = round(args.seconds * world.config.camera_rate)
    chunk_frames = max(1, round(args.chunk * world.config.camera_rate))
    steps = world.steps_per_frame * match.decision_frames
    wall, cpu = {"match": [], "raw": []}, {"match": [], "raw": []}
    done = 0
    while done < frames:
        setpoints = []
        w0, c0 = time.perf_counter(), time.process_time()
        in_chunk = 0
        while in_chunk < chunk_frames and done < frames:
            match.step()
            in_chunk += match.decision_frames
            done += match.decision_frames
            setpoints.append(world.data.ctrl.copy())
        w1, c1 = time.perf_counter(), time.process_time()
        for ctrl in setpoints:
            data.ctrl[:] = ctrl
            mujoco.mj_step(world.model, data, nstep=steps)
        w2, c2 = time.perf_counter(), time.process_time()
        wall["match"].append(w1 - w0)
        wall["raw"].append(w2 - w1)
        cpu["match"].append(c1 - c0)
        cpu["raw"].append(c2 - c1)
    match_time, raw_time = sum(wall["match"]), sum(wall["raw"])

    simulated = done / world.config.camera_rate
    print(f"5 v 5, ball, {len(match.tactics)} tactics, decisions every "
          f"{args.decision_frames} frame(s), {simulated:.1f} simulated s")
    print(f"match on the engine: {match_time:.2f} s wall "
          f"({simulated / match_time:.1f}x real time)")
    print(f"raw MuJoCo replay:   {raw_time:.2f} s wall ({simulated / raw_time:.1f}x real time)")
    score = f"{match.result.home}-{match.result.away}"
    print(f"ratio (raw / match): {raw_time / match_time:.2f}; score {score}; "
          f"contacts now {world.data.ncon}, kicks {int(np.sum(world.kicks))}")
    n = len(wall["match"])
    per_frame = {side: 1e3 * sum(cpu[side]) / (done / match.decision_frames) for side in cpu}
    print(f"CPU per decision: match {per_frame['match']:.3f} ms, raw {per_frame['raw']:.3f} ms")
    for name, times in (("wall", wall), ("CPU ", cpu)):
        ratios = [r / m for r, m in zip(times["raw"], times["match"], strict=True) if m > 0]
        mid, lo, hi = median_interval(ratios)
        total = sum(times["raw"]) / sum(times["match"])
        print(f"{name} ratio over {n} paired chunks of {args.chunk:g} s: total {total:.3f}, "
              f"chunk median {mid:.3f} (95% interval {lo:.3f}-{hi:.3f})")


if __name__ == "__main__":
    main()
