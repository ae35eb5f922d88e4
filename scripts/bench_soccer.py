"""Benchmark: a 5 v 5 soccer match on the engine against raw MuJoCo replaying its set-points.

The match runs with the ball, every robot running a tactic (the default line-up) and its
whole stack (tracker, ERRT, trapezoids, kicker and dribbler, referee). Each frame's wheel
set-points are recorded (the command latency is exactly one frame, so the set-points change
only at frame boundaries), then a fresh copy of the same MuJoCo model replays them with
``mj_step`` alone: raw physics, the ball's contacts included. Both are timed in this one
run; the ratio is raw time over match time (1.0: the match costs nothing over physics).

    python scripts/bench_soccer.py [--seconds 20] [--decision-frames 1] [--seed 0]
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from keepout.cli.soccer import team_tactics
from keepout.soccer.match import Match


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--decision-frames", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--warmup", type=float, default=2.0, help="untimed seconds first")
    args = parser.parse_args()

    match = Match(team_tactics("5"), team_tactics("5"), seed=args.seed,
                  seconds=args.warmup + args.seconds + 10, decision_frames=args.decision_frames)
    world = match.world
    while world.time < args.warmup:  # compile and settle, untimed
        match.step()
    start_qpos, start_qvel = world.data.qpos.copy(), world.data.qvel.copy()
    frames = round(args.seconds * world.config.camera_rate)
    setpoints = []
    t0 = time.perf_counter()
    done = 0
    while done < frames:
        match.step()
        done += match.decision_frames
        setpoints.append(world.data.ctrl.copy())
    match_time = time.perf_counter() - t0

    data = mujoco.MjData(world.model)
    data.qpos[:], data.qvel[:] = start_qpos, start_qvel
    mujoco.mj_forward(world.model, data)
    steps = world.steps_per_frame * match.decision_frames
    t0 = time.perf_counter()
    for ctrl in setpoints:
        data.ctrl[:] = ctrl
        mujoco.mj_step(world.model, data, nstep=steps)
    raw_time = time.perf_counter() - t0

    simulated = done / world.config.camera_rate
    print(f"5 v 5, ball, {len(match.tactics)} tactics, decisions every "
          f"{args.decision_frames} frame(s), {simulated:.1f} simulated s")
    print(f"match on the engine: {match_time:.2f} s wall "
          f"({simulated / match_time:.1f}x real time)")
    print(f"raw MuJoCo replay:   {raw_time:.2f} s wall ({simulated / raw_time:.1f}x real time)")
    score = f"{match.result.home}-{match.result.away}"
    print(f"ratio (raw / match): {raw_time / match_time:.2f}; score {score}; "
          f"contacts now {world.data.ncon}, kicks {int(np.sum(world.kicks))}")


if __name__ == "__main__":
    main()
