#!/usr/bin/env python3
"""Measure the end-to-end latency of the world, command -> motion seen, for several splits.

For each split of the latency into observation and command parts, a robot at rest is sent
a step command at the start of a frame. Two noise-free twin worlds, one sent nothing, tell
motion from rest exactly: the command's onset is the first physics step whose state
differs (stepped one step at a time), and the first observation that differs gives its
capture time and the step it arrived at (the end of the frame that returned it). Printed
per split, in ms: the configured latencies, command -> onset, capture -> arrival, command
-> seen, how far command -> seen exceeds the configured total (the camera's sampling, at
most one frame, when both delays are exact), and capture -> response: from the capture of a
change to a command sent on its arrival acting (capture -> arrival + command -> onset; the
agents run at frame ends, where frames arrive). Usage: ``python scripts/measure_latency.py``
(``--splits 10,90 45,55``: observation,command in ms).
"""

from __future__ import annotations

import argparse

import numpy as np

import keepout
from keepout.sim import World, WorldConfig

DEFAULT_SPLITS = ["10,90", "45,55", "90,10", "10,10", "45,30", "1.667,1.667", "25,50",
                  "66.667,33.333"]


def twins(observation: float, command: float) -> tuple[World, World]:
    config = WorldConfig(position_noise=0.0, angle_noise=0.0, observation_latency=observation,
                         command_latency=command)
    return tuple(World([("robot", "omni")], config=config, ball=False,
                       poses={"robot": (0.0, 0.0, 0.0)}) for _ in range(2))


def onset_steps(observation: float, command: float) -> int:
    """Steps from sending (at a frame's start) to the first step the command acts in."""
    moved, still = twins(observation, command)
    for world in (moved, still):
        for _ in range(4):
            world.step_frame()
    sent = moved.step_count
    moved.send({"robot": moved.kind("robot").body_to_wheels([1.0, 0.0, 0.0])})
    still.send({"robot": np.zeros(3)})
    while np.array_equal(moved.data.qpos, still.data.qpos):
        moved.advance(1)
        still.advance(1)
    return moved.step_count - 1 - sent


def seen_steps(observation: float, command: float) -> tuple[int, int]:
    """(steps from sending to the first frame showing the motion, that frame's steps from
    capture to arrival)."""
    moved, still = twins(observation, command)
    for world in (moved, still):
        for _ in range(4):
            world.step_frame()
    sent, dt = moved.step_count, moved.config.physics_dt
    wheels = {"robot": moved.kind("robot").body_to_wheels([1.0, 0.0, 0.0])}
    for k in range(40):
        a = moved.step_frame(wheels if k == 0 else None)
        b = still.step_frame()
        for x, y in zip(a, b, strict=True):
            if not np.array_equal(x.poses, y.poses):
                return moved.step_count - sent, moved.step_count - round(x.time / dt)
    raise RuntimeError("the motion was never seen")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--splits", nargs="+", default=DEFAULT_SPLITS,
                        help="observation,command latency pairs, ms")
    args = parser.parse_args()
    ms = 1000 * WorldConfig().physics_dt
    print(f"keepout from {keepout.__file__}; a physics step is {ms:.3f} ms, a frame 33.333 ms")
    print(f"{'obs':>7} {'cmd':>7} {'total':>7} | {'cmd->onset':>10} {'capt->arr':>9} "
          f"{'cmd->seen':>9} {'over total':>10} {'capt->resp':>10}")
    for split in args.splits:
        observation, command = (float(v) / 1000 for v in split.split(","))
        config = WorldConfig(observation_latency=observation, command_latency=command)
        o, c = config.steps(observation), config.steps(command)
        onset = onset_steps(observation, command)
        seen, transit = seen_steps(observation, command)
        print(f"{o * ms:7.2f} {c * ms:7.2f} {(o + c) * ms:7.2f} | {onset * ms:10.2f} "
              f"{transit * ms:9.2f} {seen * ms:9.2f} {(seen - o - c) * ms:10.2f} "
              f"{(transit + onset) * ms:10.2f}")


if __name__ == "__main__":
    main()
