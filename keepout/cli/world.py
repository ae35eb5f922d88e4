"""``keepout world``: build a world, list its bodies, drive it open-loop and report."""

from __future__ import annotations

import argparse

from keepout.cli import numbers


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "world",
        help="build a world, run it under wheel commands and print what happened",
        description=(
            "Build a world from robot descriptions, print its bodies, run it for a given "
            "simulated time under given or random wheel commands, and print speeds reached, "
            "contacts and simulated seconds per wall second."
        ),
    )
    parser.add_argument("--robot", action="append", metavar="NAME:KIND", default=None,
                        help="a robot (repeatable); KIND is omni or diff "
                             "(default: attacker:omni defender:diff)")
    parser.add_argument("--teams", type=numbers.count, metavar="N",
                        help="N v N (blue omni, yellow diff)")
    parser.add_argument("--no-ball", action="store_true", help="leave the ball off the field")
    parser.add_argument("--seconds", type=numbers.positive, default=5.0, help="simulated time, s")
    parser.add_argument("--wheels", action="append", metavar="NAME=W0,W1[,W2]", default=[],
                        help="hold these wheel speeds (rad/s) for NAME; others get random ones")
    parser.add_argument("--hold", type=numbers.positive, default=0.5,
                        help="how long each random command is held, s")
    from keepout.realism import world_options

    world_options(parser)
    parser.add_argument("--seed", type=numbers.seed, default=0)
    parser.add_argument("--quiet", action="store_true", help="no compile message")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from keepout.cli.warmup import announce
    from keepout.realism import world_from_options
    from keepout.sim import World
    from keepout.sim.scenarios import parse_robot, teams

    if args.teams is not None:
        robots = teams(args.teams)
    else:
        robots = [parse_robot(r) for r in (args.robot or ["attacker:omni", "defender:diff"])]
    config = world_from_options(args)
    announce(args.quiet)
    world = World(robots, config=config, ball=not args.no_ball, seed=args.seed)
    held = {}
    for text in args.wheels:
        name, sep, values = text.partition("=")
        if not sep:
            raise ValueError(f"--wheels must look like NAME=W0,W1,W2, got {text!r}")
        world.kind(name)  # names the robot if it does not exist
        held[name] = wheel_speeds(text, values)

    print(f"world: {len(robots)} robots, ball {'on' if world.has_ball else 'off'}, "
          f"physics dt {config.physics_dt * 1e3:.3f} ms, camera {config.camera_rate:g} Hz, "
          f"latency {config.observation_latency * 1e3:.0f} + {config.command_latency * 1e3:.0f} ms")
    print("bodies:", ", ".join(world.model.body(i).name for i in range(1, world.model.nbody)))

    rng = np.random.default_rng(args.seed + 1)
    hold_frames = max(1, round(args.hold / world.frame_dt))
    frames = round(args.seconds / world.frame_dt)
    top_speed = dict.fromkeys(world.robot_names, 0.0)
    contacts: dict[frozenset[str], int] = {}
    received = 0
    start = time.perf_counter()
    for frame in range(frames):
        commands = dict(held) if frame == 0 else {}
        if frame % hold_frames == 0:
            for name in world.robot_names:
                if name not in held:
                    kind = world.kind(name)
                    commands[name] = rng.uniform(-1, 1, kind.n_wheels) * kind.max_wheel_speed
        received += len(world.step_frame(commands))
        speeds = np.hypot(*world.true_velocities()[:, :2].T)
        for name, speed in zip(world.robot_names, speeds, strict=True):
            top_speed[name] = max(top_speed[name], float(speed))
        for pair in world.contacts():
            contacts[pair] = contacts.get(pair, 0) + 1
    wall = time.perf_counter() - start

    print(f"ran {world.time:.2f} simulated s in {wall:.2f} wall s "
          f"({world.time / wall:.1f} simulated s per wall s)")
    print(f"observations received: {received} of {frames} frames")
    for name, pose in zip(world.robot_names, world.true_poses(), strict=True):
        print(f"  {name:>10} ({world.kind(name).name}): top speed {top_speed[name]:.2f} m/s, "
              f"final pose x={pose[0]:+.3f} m y={pose[1]:+.3f} m θ={np.degrees(pose[2]):+.1f}°")
    if contacts:
        print("contacts (frames in contact):")
        for pair, count in sorted(contacts.items(), key=lambda item: -item[1]):
            print(f"  {' – '.join(sorted(pair))}: {count}")
    else:
        print("contacts: none")
    return 0


def wheel_speeds(option: str, text: str):
    """The finite wheel speeds of one ``--wheels`` value, or an error naming it."""
    import math

    import numpy as np

    try:
        speeds = [float(v) for v in text.split(",")]
    except ValueError:
        speeds = [math.nan]
    if not all(math.isfinite(v) for v in speeds):
        raise ValueError(f"--wheels {option!r}: wheel speeds must be finite numbers (rad/s)")
    return np.array(speeds)
