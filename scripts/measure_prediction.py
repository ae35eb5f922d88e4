#!/usr/bin/env python3
"""Measure the own-robot prediction against the truth through a reversal.

For each kind and starting heading, the whole stack (default noise and 100 ms latency)
drives a robot from (-1, 0) towards (1, 0) and, after 1.5 s, back to (-1, 0). Printed:

* ``model``: the response model alone, replayed over 100 ms windows from the true state
  with the commands actually sent: its worst velocity error, m/s;
* ``turn-round``: when the tracker's prediction (for when each command lands) of the
  velocity along x turns round, minus when the true velocity does, ms (negative: early).

Usage: ``python scripts/measure_prediction.py`` (public API only, so it measures older code
too: run it with that code importable).
"""

from __future__ import annotations

import numpy as np

from keepout.control.agent import Agent
from keepout.control.response import ResponseModel
from keepout.sim import World, WorldConfig
from keepout.sim.robots import ROBOT_KINDS

SWITCH = 45  # frame at which the target moves behind the robot


def run(kind: str, heading: float) -> tuple[float, float]:
    config = WorldConfig()
    world = World([("r", kind)], config, ball=False, seed=5, poses={"r": (-1.0, 0.0, heading)})
    observations = world.reset()
    agent = Agent("r", world.kind("r"), config, world.field, 0)
    agent.set_target((1.0, 0.0))
    times, commands, states, predicted = [], [], [], {}
    for frame in range(120):
        if frame == SWITCH:
            agent.set_target((-1.0, 0.0))
        wheels = agent.step(observations, world.time)
        land = world.step_count + world.commands.delay_steps
        if agent.predicted is not None:
            predicted[land] = agent.predicted[3]
        times.append(land * config.physics_dt)
        commands.append(agent.command.copy())
        world.send({"r": wheels})
        for _ in range(world.steps_per_frame):
            world.advance(1)
            states.append(np.concatenate([world.true_pose("r"), world.true_velocity("r")]))
        world.capture()
        observations = [world.observation(row)
                        for row in world.observations.pop_due(world.step_count)]
    model = ResponseModel.of(world.kind("r"))
    window = round(0.1 / config.physics_dt)
    worst = 0.0
    for i in range(0, len(states) - window, 5):
        start, end = (i + 1) * config.physics_dt, (i + 1 + window) * config.physics_dt
        replayed = model.replay(states[i], start, end, np.array(times), np.array(commands))
        worst = max(worst, float(np.hypot(*(replayed[3:5] - states[i + window][3:5]))))
    steps = sorted(s for s in predicted if s <= len(states))
    t = np.array(steps) * config.physics_dt
    true_vx = np.array([states[s - 1][3] for s in steps])
    predicted_vx = np.array([predicted[s] for s in steps])
    after = SWITCH * config.frame_dt
    return worst, 1e3 * (crossing(t, predicted_vx, after) - crossing(t, true_vx, after))


def crossing(times: np.ndarray, speeds: np.ndarray, after: float) -> float:
    """First time after ``after`` the speed goes from positive to non-positive."""
    for i in range(len(times) - 1):
        if times[i] >= after and speeds[i] > 0 >= speeds[i + 1]:
            return float(times[i] + (times[i + 1] - times[i]) * speeds[i]
                         / (speeds[i] - speeds[i + 1]))
    return float("nan")


def main() -> None:
    print("| kind | heading (deg) | model: worst velocity error (m/s) | turn-round (ms) |")
    print("|---|---|---|---|")
    for kind in ROBOT_KINDS:
        for degrees in (0, 45, 70, 135, 180):
            worst, lead = run(kind, float(np.deg2rad(degrees)))
            print(f"| {kind} | {degrees} | {worst:.4f} | {lead:+.1f} |", flush=True)


if __name__ == "__main__":
    main()
