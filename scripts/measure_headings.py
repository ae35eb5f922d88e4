#!/usr/bin/env python3
"""Measure each robot kind's acceleration, braking and turning at headings round the field.

A robot's motors do not know which way it faces on the field, so none of these may depend
on the heading (issue 13: under MuJoCo's ``implicitfast`` integrator a diff robot facing
45 degrees accelerated at about half its rate). For each heading, from rest, no latency, no
noise, through the world's public API only:

* ``accel``: a step to full speed straight ahead (the rated speed, wheels within their
  limit); the mean acceleration over the first 0.2 s, m/s^2;
* ``brake``: after 0.7 s at that command, a step to zero; the mean deceleration over the
  next 0.2 s, m/s^2;
* ``spin``: a step to the rated turn rate on the spot; the mean angular acceleration over
  the first 0.05 s, rad/s^2;
* ``turn``: the largest heading change while accelerating straight (the first 0.7 s), deg.

Usage: ``python scripts/measure_headings.py`` (``--integrator implicitfast`` overrides the
field's integrator, to show what it does). The script uses only the public API, so it also
measures older code: run it with that code importable.
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from keepout.sim import World, WorldConfig
from keepout.sim.robots import ROBOT_KINDS

WINDOW, SPIN_WINDOW, CRUISE = 0.2, 0.05, 0.7  # s


def frames(world: World, seconds: float) -> int:
    return round(seconds / world.frame_dt)


def measure(world: World, heading: float) -> tuple[float, float, float, float]:
    """(accel, brake, spin, turn) of the world's robot ``r`` facing ``heading`` (rad)."""
    kind = world.kind("r")
    ahead = np.array([np.cos(heading), np.sin(heading)])
    straight = kind.body_to_wheels([kind.rated_speed, 0.0, 0.0])
    world.reset(poses={"r": (*(-0.8 * ahead), heading)})
    world.send({"r": straight})
    turn, speeds = 0.0, []
    for _ in range(frames(world, CRUISE)):
        world.step_frame()
        speeds.append(float(world.true_velocity("r")[:2] @ ahead))
        turn = max(turn, abs(float(np.angle(np.exp(1j * (world.true_pose("r")[2] - heading))))))
    accel = speeds[frames(world, WINDOW) - 1] / WINDOW
    cruise = float(world.true_velocity("r")[:2] @ ahead)
    world.send({"r": np.zeros(kind.n_wheels)})
    for _ in range(frames(world, WINDOW)):
        world.step_frame()
    brake = (cruise - float(world.true_velocity("r")[:2] @ ahead)) / WINDOW
    world.reset(poses={"r": (0.0, 0.0, heading)})
    world.send({"r": kind.body_to_wheels([0.0, 0.0, kind.rated_angular_speed])})
    world.advance(round(SPIN_WINDOW / world.config.physics_dt))
    spin = float(world.true_velocity("r")[2]) / SPIN_WINDOW
    return accel, brake, spin, float(np.rad2deg(turn))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=15.0, help="heading step, deg")
    parser.add_argument("--integrator", choices=["euler", "rk4", "implicit", "implicitfast"],
                        help="override the field's integrator")
    args = parser.parse_args()
    if not 0 < args.step <= 180:
        raise SystemExit(f"--step must be in (0, 180] degrees, got {args.step}")
    config = WorldConfig(position_noise=0.0, angle_noise=0.0, observation_latency=0.0,
                         command_latency=0.0)
    worlds = {kind: World([("r", kind)], config, ball=False) for kind in ROBOT_KINDS}
    for world in worlds.values():
        if args.integrator:
            world.model.opt.integrator = getattr(mujoco.mjtIntegrator,
                                                 f"mjINT_{args.integrator.upper()}")
    integrator = mujoco.mjtIntegrator(worlds["omni"].model.opt.integrator).name
    print(f"integrator {integrator}; accel, brake m/s^2; spin rad/s^2; turn deg")
    header = " | ".join(f"{k} {q}" for k in ROBOT_KINDS for q in ("accel", "brake", "spin",
                                                                      "turn"))
    print(f"| heading | {header} |")
    print("|---" * (1 + 4 * len(ROBOT_KINDS)) + "|")
    for degrees in np.arange(0.0, 180.0 + 1e-9, args.step):
        cells = []
        for kind in ROBOT_KINDS:
            accel, brake, spin, turn = measure(worlds[kind], float(np.deg2rad(degrees)))
            cells += [f"{accel:.2f}", f"{brake:.2f}", f"{spin:.1f}", f"{turn:.1f}"]
        print(f"| {degrees:.0f} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
