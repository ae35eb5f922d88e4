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
    from keepout.realism import world_options

    world_options(parser)
    parser.add_argument("--seed", type=numbers.seed, default=0)
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar, no compile message")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import dataclasses

    from tqdm import tqdm

    from keepout.cli.warmup import warm_up
    from keepout.control.drive import drive_around
    from keepout.realism import world_from_options

    config = world_from_options(args)
    if args.noise == 0:  # no noise asked: none in the angle either
        config = dataclasses.replace(config, angle_noise=0.0)
    print(
        f"noise {config.position_noise * 1000:.1f} mm, latency "
        f"{config.total_latency * 1000:.0f} ms, drop {config.drop_probability:.2f}; from "
        f"(-1, 0) to (1, 0) past a robot parked at (0, 0)"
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
