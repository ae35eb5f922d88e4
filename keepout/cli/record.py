"""``keepout record``: play keepout trials and write them to a rerun ``.rrd`` file."""

from __future__ import annotations

import argparse

from keepout.cli import numbers


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "record",
        help="play keepout trials and write a rerun recording (.rrd)",
        description=(
            "Play N keepout trials between two players and write them to a rerun .rrd file: "
            "true poses, each agent's own view (its robot predicted, the opponent latent), "
            "ERRT trees and paths, action points, chosen actions, action probabilities and "
            "each trial's outcome. Open it with `rerun FILE.rrd`."
        ),
    )
    parser.add_argument("--attacker", default="random", metavar="POLICY",
                        help="random, a scripted player (straight, zigzag, faker), a learner "
                             "(wolf, fast, slow: learns while recorded) or a saved policy .npz")
    parser.add_argument("--defender", default="random", metavar="POLICY",
                        help="as --attacker (scripted: midpoint)")
    parser.add_argument("--trials", type=numbers.count, default=3, help="trials to record")
    parser.add_argument("--seed", type=numbers.seed, default=0,
                        help="trial k is seeded by [SEED, k]")
    parser.add_argument("--out", default="keepout.rrd", metavar="FILE.rrd",
                        help="recording to write (its folder must exist)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from keepout.task.config import KeepoutConfig
    from keepout.task.players import make_player
    from keepout.task.recording import check_output_path, record
    from keepout.task.rules import Outcome
    from keepout.task.trial import SIDES, KeepoutMatch

    if args.trials < 1:
        raise ValueError(f"--trials must be at least 1, got {args.trials}")
    out = check_output_path(args.out)
    config = KeepoutConfig()
    specs = {"attacker": args.attacker, "defender": args.defender}
    players = {side: make_player(specs[side], side, config) for side in SIDES}
    match = KeepoutMatch(config)
    results = record(match, players, args.trials, args.seed, out)
    for k, result in enumerate(results):
        print(f"trial {k}: {result.outcome.value} after {result.duration:.2f} s "
              f"(attacker discounted reward {result.attacker_return:.3f})")
    scored = sum(r.outcome is Outcome.SCORED for r in results)
    print(f"attacker scored {scored} of {len(results)}; recording written to {out}")
    return 0
