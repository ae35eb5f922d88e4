"""``keepout train`` and ``keepout eval``: headless keepout training and evaluation."""

from __future__ import annotations

import argparse

from keepout.cli import numbers

PLAYER_HELP = ("wolf, fast, slow, challenger, random, straight, midpoint, zigzag, faker, "
               "or a saved policy (.npz, frozen)")


def add_task_options(parser: argparse.ArgumentParser) -> None:
    """Options shared by every command that plays keepout."""
    parser.add_argument("--radius", type=numbers.positive, default=None,
                        help="keepout circle radius, m (default: the measured default)")
    parser.add_argument("--attacker-kind", default="omni", help="omni or diff")
    parser.add_argument("--defender-kind", default="omni", help="omni or diff")
    parser.add_argument("--no-collision-rule", action="store_true",
                        help="let collisions happen without ending the trial")
    parser.add_argument("--critic-start", choices=("lowest", "zero"), default="lowest",
                        help="learners' critics start at their side's lowest reward (default) "
                             "or at zero, as in the thesis (optimistic for the defender)")
    parser.add_argument("--latency", type=numbers.non_negative, default=0.1,
                        help="total latency, s")
    parser.add_argument("--seed", type=numbers.seed, default=0)


def keepout_config(args: argparse.Namespace):
    from keepout.task.config import KeepoutConfig

    spec = {"attacker_kind": args.attacker_kind, "defender_kind": args.defender_kind,
            "collision_rule": not args.no_collision_rule, "critic_start": args.critic_start}
    if args.radius is not None:
        spec["circle_radius"] = args.radius
    return KeepoutConfig(**spec)


def register(subparsers: argparse._SubParsersAction) -> None:
    train = subparsers.add_parser(
        "train", help="train keepout players headless",
        description="Train an attacker and a defender against each other on the full stack "
                    "(MuJoCo, camera noise, latency, tracking, ERRT), logging every trial "
                    "and checkpointing atomically.")
    train.add_argument("--attacker", default="wolf", help=PLAYER_HELP)
    train.add_argument("--defender", default="wolf", help=PLAYER_HELP)
    train.add_argument("--trials", type=numbers.count, default=300)
    train.add_argument("--out", default=None,
                       help="output folder (default: the first free runs/keepout, "
                            "runs/keepout-2, ...)")
    train.add_argument("--checkpoint-every", type=numbers.count, default=100, metavar="N")
    train.add_argument("--resume", action="store_true",
                       help="continue the run in --out from its last checkpoint")
    train.add_argument("--record", type=numbers.count0, default=3, metavar="N",
                       help="trials of the final players to record to <out>/final.rrd "
                            "(0: none)")
    train.add_argument("--quiet", action="store_true", help="no progress bar")
    add_task_options(train)
    train.set_defaults(func=run_train)

    evaluate = subparsers.add_parser(
        "eval", help="evaluate an attacker against a defender",
        description="Play N trials of fixed players and print the attacker's expected "
                    "discounted reward with a 95% confidence interval.")
    evaluate.add_argument("--attacker", default="random", help=PLAYER_HELP)
    evaluate.add_argument("--defender", default="random", help=PLAYER_HELP)
    evaluate.add_argument("--trials", type=numbers.count, default=200)
    evaluate.add_argument("--quiet", action="store_true", help="no progress bar")
    add_task_options(evaluate)
    evaluate.set_defaults(func=run_eval)


def run_train(args: argparse.Namespace) -> int:
    from keepout.task.training import Run, TrainConfig

    config = TrainConfig(attacker=args.attacker, defender=args.defender, trials=args.trials,
                         seed=args.seed, checkpoint_every=args.checkpoint_every,
                         keepout=keepout_config(args), latency=args.latency)
    if args.out is None and args.resume:
        raise ValueError("--resume needs --out, the folder of the run to continue")
    with Run(config, args.out or next_free_folder("runs/keepout"), resume=args.resume) as run:
        train_and_report(run, args)
    return 0


def train_and_report(run, args: argparse.Namespace) -> None:
    """Train the (locked) run with a progress bar, print where everything is, record."""
    from tqdm import tqdm

    from keepout.task.training import RunningRate

    config = run.config
    rate = RunningRate(100)
    bar = tqdm(total=config.trials, initial=run.done, unit="trial", disable=args.quiet,
               desc="keepout")

    def on_trial(k: int, record: dict) -> None:
        success = rate.add(record["outcome"] == "scored")
        bar.set_postfix_str(f"attacker success {success:.0%} (last 100)", refresh=False)
        bar.update(1)

    summary = run.train(on_trial)
    bar.close()
    print(f"trained {summary.trials} trials of {config.attacker} (attacker) v "
          f"{config.defender} (defender), seed {config.seed}")
    print(f"attacker success: {summary.success_rate:.1%} overall, "
          f"{summary.recent_success_rate:.1%} over the last {min(500, summary.trials)} trials; "
          f"mean discounted reward {summary.mean_return:.4f}")
    print(f"log:        {run.log_path}")
    print(f"checkpoint: {run.checkpoint_dir}")
    for side, path in summary.policies.items():
        print(f"{side} policy: {path}")
    if args.record > 0:
        from keepout.task.players import make_player
        from keepout.task.recording import record

        players = {side: make_player(str(summary.policies.get(side, getattr(config, side))),
                                     side, config.keepout) for side in ("attacker", "defender")}
        path = run.folder / "final.rrd"
        results = record(run.match, players, args.record, seed=config.seed + 1, path=path)
        scored = sum(r.outcome.value == "scored" for r in results)
        print(f"recording:  {path} ({args.record} trials of the final players, attacker "
              f"scored {scored}; view with `rerun {path}`)")


def next_free_folder(base: str) -> str:
    """``base``, or ``base-2``, ``base-3``, ... : the first that does not exist yet."""
    from pathlib import Path

    candidate, n = Path(base), 1
    while candidate.exists():
        n += 1
        candidate = Path(f"{base}-{n}")
    return str(candidate)


def run_eval(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from keepout.task.evaluate import evaluate
    from keepout.task.players import make_player
    from keepout.task.rules import Outcome
    from keepout.task.trial import KeepoutMatch

    config = keepout_config(args)
    players = {side: make_player(getattr(args, side), side, config)
               for side in ("attacker", "defender")}
    from keepout.sim import WorldConfig

    world_config = WorldConfig(observation_latency=args.latency * 2 / 3,
                               command_latency=args.latency / 3)
    match = KeepoutMatch(config, world_config)
    with tqdm(total=args.trials, unit="trial", disable=args.quiet, desc="eval") as bar:
        result = evaluate(match, players, args.trials, args.seed, lambda _: bar.update(1))
    print(f"{args.attacker} (attacker) v {args.defender} (defender), {args.trials} trials, "
          f"circle radius {config.circle_radius} m")
    print(f"attacker expected discounted reward: {result.value}")
    print(f"attacker success rate: {result.success}")
    print("outcomes: " + ", ".join(f"{o.value} {result.fraction(o):.1%}" for o in Outcome))
    return 0
