"""``keepout drive``: the full control stack driving robots around a parked one."""

from __future__ import annotations

import argparse

from keepout.cli import numbers


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "drive",
        help="drive an omni and a diff robot around a parked robot with the full stack",
        description=(
            "For each robot kind, start a robot at rest, send it to a target 2 m away beyond "
            "a parked robot, and run tracker -> ERRT -> motion control every frame through "
            "camera noise and latency. Prints arrival error, arrival time, minimum clearance "
            "to the parked robot, contact, and simulated seconds per wall second."
        ),
    )
    parser.add_argument(
        "--kind",
        action="append",
        choices=["omni", "diff"],
        default=None,
        help="robot kind to drive (repeatable; default both)",
    )
    parser.add_argument("--seconds", type=numbers.positive, default=6.0,
                        help="simulated time per drive, s")
    parser.add_argument("--noise", type=numbers.non_negative, default=0.002,
                        help="camera position noise σ, m")
    parser.add_argument(
        "--latency", type=numbers.non_negative, default=0.1,
        help="total latency, s (2/3 observation, 1/3 command)"
    )
    parser.add_argument("--drop", type=numbers.probability, default=0.0,
                        help="frame-drop probability")
    parser.add_argument("--seed", type=numbers.seed, default=0)
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar, no compile message")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np
    from tqdm import tqdm

    from keepout.cli.warmup import warm_up
    from keepout.control.drive import drive_around
    from keepout.sim import WorldConfig

    config = WorldConfig(
        position_noise=args.noise,
        angle_noise=float(np.deg2rad(1.0)) if args.noise > 0 else 0.0,
        drop_probability=args.drop,
        observation_latency=args.latency * 2 / 3,
        command_latency=args.latency / 3,
    )
    print(
        f"noise {args.noise * 1000:.1f} mm, latency {args.latency * 1000:.0f} ms, "
        f"drop {args.drop:.2f}; from (-1, 0) to (1, 0) past a robot parked at (0, 0)"
    )
    print(
        f"{'kind':<6}{'arrival error':>15}{'arrival time':>14}{'min clearance':>15}"
        f"{'touched':>9}{'sim s / wall s':>16}"
    )
    warm_up(lambda: drive_around("omni", duration=0.2, config=config), args.quiet)
    ok = True
    kinds = args.kind or ["omni", "diff"]
    bar = tqdm(total=len(kinds), unit="drive", desc="drive", disable=args.quiet, leave=False)
    for kind in kinds:
        r = drive_around(kind, seed=args.seed, duration=args.seconds, config=config)
        bar.update(1)
        tqdm.write(
            f"{kind:<6}{r.arrival_error * 1000:>12.1f} mm{r.arrival_time:>12.2f} s"
            f"{r.min_clearance * 1000:>12.1f} mm{'yes' if r.touched else 'no':>9}"
            f"{r.speed_ratio:>16.1f}"
        )
        ok = ok and r.arrival_error < 0.03 and not r.touched
    bar.close()
    return 0 if ok else 1
