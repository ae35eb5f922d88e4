"""``keepout challenge``: a saved policy's worst-case value, measured by a challenger (§6.3)."""

from __future__ import annotations

import argparse

from keepout.cli import numbers
from keepout.cli.train import add_task_options, keepout_config

SIDES = ("attacker", "defender")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "challenge", help="train a challenger against a saved policy",
        description="Freeze a saved keepout policy, train a GraWoLF challenger against it at "
                    "the fixed rate delta_l, evaluate the pair and print the frozen policy's "
                    "worst-case value (the attacker's expected discounted reward) with a 95% "
                    "confidence interval. The challenger is saved beside the policy, in "
                    "<policy>-challenger/ (resumable with --resume).")
    parser.add_argument("policy", metavar="POLICY", help="a saved policy (.npz)")
    parser.add_argument("--side", choices=SIDES, required=True,
                        help="the side POLICY plays; the challenger plays the other")
    parser.add_argument("--trials", type=numbers.count, default=4000,
                        help="challenger training trials")
    parser.add_argument("--eval-trials", type=numbers.count, default=1000)
    parser.add_argument("--checkpoint-every", type=numbers.count, default=500, metavar="N")
    parser.add_argument("--out", default=None,
                        help="challenger folder (default: beside POLICY)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the challenger in the folder from its checkpoint")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_task_options(parser)
    parser.set_defaults(func=run_challenge)


def run_challenge(args: argparse.Namespace) -> int:
    from pathlib import Path

    from keepout.task.players import load_policy
    from keepout.task.training import Run, TrainConfig

    policy = Path(args.policy)
    config = keepout_config(args)
    load_policy(policy, args.side, config)  # fail early on a wrong side or tile coding
    other = SIDES[1 - SIDES.index(args.side)]
    folder = Path(args.out) if args.out else policy.with_name(f"{policy.stem}-challenger")
    players = {args.side: str(policy.resolve()), other: "challenger"}
    train = TrainConfig(attacker=players["attacker"], defender=players["defender"],
                        trials=args.trials, seed=args.seed,
                        checkpoint_every=args.checkpoint_every, keepout=config,
                        latency=args.latency)
    with Run(train, folder, resume=args.resume) as run:
        result, challenger = train_and_evaluate(run, args, policy, other)
    better = "lower" if args.side == "defender" else "higher"
    print(f"{policy} ({args.side}, frozen) v its challenger ({other}, {args.trials} trials "
          f"at the fixed rate delta_l), {args.eval_trials} evaluation trials:")
    print(f"worst-case value (attacker's expected discounted reward; {better} is better for "
          f"the {args.side}): {result.value}")
    print(f"attacker success rate: {result.success}")
    print(f"challenger: {challenger}")
    return 0


def train_and_evaluate(run, args: argparse.Namespace, policy, other: str):
    """Train the (locked) challenger run, then evaluate it against the frozen policy."""
    from tqdm import tqdm

    from keepout.task.evaluate import evaluate
    from keepout.task.players import make_player
    from keepout.task.trial import KeepoutMatch

    config = run.config.keepout
    total = args.trials + args.eval_trials
    with tqdm(total=total, initial=run.done, unit="trial", disable=args.quiet,
              desc="challenge") as bar:
        summary = run.train(lambda _k, _record: bar.update(1))
        challenger = summary.policies[other]
        match = KeepoutMatch(config, run.config.world_config())
        pair = {args.side: make_player(str(policy), args.side, config),
                other: make_player(str(challenger), other, config)}
        result = evaluate(match, pair, args.eval_trials, args.seed + 1,
                          lambda _r: bar.update(1))
    return result, challenger
