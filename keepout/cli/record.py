"""``keepout record``: play keepout trials and write them to a rerun ``.rrd`` file."""

from __future__ import annotations

import argparse
from pathlib import Path

from keepout.cli import numbers
from keepout.cli.task_options import add_task_options, task_settings

RECORDING = "recording.rrd"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "record",
        help="play keepout trials and write a rerun recording (.rrd)",
        description=(
            "Play N keepout trials between two players and write them to a rerun .rrd file: "
            "true poses, each agent's own view (its robot predicted, the opponent latent), "
            "ERRT trees and paths, action points, chosen actions, action probabilities and "
            "each trial's outcome. Open it with `rerun OUT/recording.rrd`. Takes train's task "
            "options; a saved policy plays under its own task unless told otherwise."
        ),
    )
    parser.add_argument("--attacker", default="random", metavar="POLICY",
                        help="random, a scripted player (straight, zigzag, faker), a learner "
                             "(wolf, fast, slow: learns while recorded) or a saved policy .npz")
    parser.add_argument("--defender", default="random", metavar="POLICY",
                        help="as --attacker (scripted: midpoint)")
    parser.add_argument("--trials", type=numbers.count, default=3, help="trials to record")
    add_destination(parser, "runs/recording")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_task_options(parser)
    parser.set_defaults(func=run)


def add_destination(parser: argparse.ArgumentParser, default: str) -> None:
    """``--out FOLDER`` (the recording is ``FOLDER/recording.rrd``) or ``--file FILE.rrd``:
    where every recording command writes, as every other command's ``--out`` is a folder."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--out", default=default, metavar="FOLDER",
                       help=f"folder to write {RECORDING} into (made if missing)")
    where.add_argument("--file", metavar="FILE.rrd", default=None,
                       help="write the recording to this file instead (its folder must exist)")


def destination(args: argparse.Namespace) -> Path:
    """The recording's path from :func:`add_destination`'s options, checked before anything
    is written (the folder itself is made by the caller once the inputs are good)."""
    from keepout.task.recording import check_output_path

    if args.file is not None:
        return check_output_path(args.file)
    folder = Path(args.out)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"{folder} is a file, not a folder")
    return folder / RECORDING


def run(args: argparse.Namespace) -> int:

    from tqdm import tqdm

    from keepout.cli.warmup import announce, warm_up_keepout
    from keepout.task.players import make_player
    from keepout.task.recording import record
    from keepout.task.rules import Outcome
    from keepout.task.trial import SIDES, KeepoutMatch

    specs = {"attacker": args.attacker, "defender": args.defender}
    task = task_settings(args, list(specs.values()))
    announce(args.quiet)
    players = {side: make_player(specs[side], side, task.keepout) for side in SIDES}
    out = destination(args)
    match = KeepoutMatch(task.keepout, task.world_config())
    warm_up_keepout(task, args.quiet)
    out.parent.mkdir(parents=True, exist_ok=True)
    lines = []
    with tqdm(total=args.trials, unit="trial", disable=args.quiet, desc="record") as bar:
        def on_trial(k, result):
            lines.append(f"trial {k}: {result.outcome.value} after {result.duration:.2f} s "
                         f"(attacker discounted reward {result.attacker_return:.3f})")
            bar.update(1)

        results = record(match, players, args.trials, args.seed, out, on_trial)
    print("\n".join(lines))
    scored = sum(r.outcome is Outcome.SCORED for r in results)
    print(f"attacker scored {scored} of {len(results)}; recording written to {out} "
          f"(view with `rerun {out}`)")
    return 0
