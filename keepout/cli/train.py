"""``keepout train`` and ``keepout eval``: headless keepout training and evaluation."""

from __future__ import annotations

import argparse

from keepout.cli import numbers
from keepout.cli.report import add_json_option
from keepout.cli.task_options import add_task_options, task_settings

PLAYER_HELP = ("wolf, fast, slow, challenger, random, straight, midpoint, zigzag, faker, "
               "or a saved policy (.npz, frozen)")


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
    add_json_option(train)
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
    add_json_option(evaluate)
    add_task_options(evaluate)
    evaluate.set_defaults(func=run_eval)


def run_train(args: argparse.Namespace) -> int:
    from keepout.cli.warmup import announce
    from keepout.task.training import Run, TrainConfig

    task = task_settings(args, [args.attacker, args.defender])
    announce(args.quiet)
    config = TrainConfig(attacker=args.attacker, defender=args.defender, trials=args.trials,
                         seed=args.seed, checkpoint_every=args.checkpoint_every,
                         keepout=task.keepout, latency=task.latency,
                         position_noise=task.position_noise, realism=task.realism,
                         sensing=task.sensing)
    if args.out is None and args.resume:
        raise ValueError("--resume needs --out, the folder of the run to continue")
    with Run(config, args.out or next_free_folder("runs/keepout"), resume=args.resume) as run:
        train_and_report(run, args)
    return 0


def train_and_report(run, args: argparse.Namespace) -> None:
    """Train the (locked) run with a progress bar, print where everything is, record."""
    from tqdm import tqdm

    from keepout.cli.report import emit, success, success_line
    from keepout.cli.warmup import warm_up_keepout
    from keepout.task.training import RunningRate

    config = run.config
    warm_up_keepout(config.task, args.quiet)
    rate = RunningRate(100)
    bar = tqdm(total=config.trials, initial=run.done, unit="trial",
               disable=args.quiet or args.json, desc="keepout")

    def on_trial(k: int, record: dict) -> None:
        rate_now = rate.add(record["outcome"] == "scored")
        bar.set_postfix_str(f"attacker success {rate_now:.0%} (last 100)", refresh=False)
        bar.update(1)

    summary = run.train(on_trial)
    bar.close()
    scored = round(summary.success_rate * summary.trials)
    recent = min(500, summary.trials)
    lines = [f"trained {summary.trials} trials of {config.attacker} (attacker) v "
             f"{config.defender} (defender), seed {config.seed}",
             success_line(scored, summary.trials),
             f"attacker success over the last {recent} trials: "
             f"{summary.recent_success_rate:.1%}; mean discounted reward "
             f"{summary.mean_return:.4f}",
             f"log:        {run.log_path}",
             f"checkpoint: {run.checkpoint_dir}"]
    lines += [f"{side} policy: {path}" for side, path in summary.policies.items()]
    data = {"command": "train", "trials": summary.trials, "seed": config.seed,
            "attacker": config.attacker, "defender": config.defender,
            "success": success(scored, summary.trials),
            "recent_success_rate": summary.recent_success_rate,
            "mean_return": summary.mean_return, "log": run.log_path,
            "checkpoint": run.checkpoint_dir, "policies": summary.policies,
            "settings": config.task.to_dict()}
    if args.record > 0:
        from keepout.task.players import make_player
        from keepout.task.recording import record

        players = {side: make_player(str(summary.policies.get(side, getattr(config, side))),
                                     side, config.keepout) for side in ("attacker", "defender")}
        path = run.folder / "final.rrd"
        results = record(run.match, players, args.record, seed=config.seed + 1, path=path)
        scored = sum(r.outcome.value == "scored" for r in results)
        lines.append(f"recording:  {path} ({args.record} trials of the final players, "
                     f"attacker scored {scored}; view with `rerun {path}`)")
        data["recording"] = path
    emit(args, lines, data)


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

    from keepout.cli.report import emit, estimate, success, success_line
    from keepout.cli.warmup import announce, warm_up_keepout
    from keepout.task.evaluate import evaluate
    from keepout.task.players import make_player
    from keepout.task.rules import Outcome
    from keepout.task.trial import KeepoutMatch

    task = task_settings(args, [args.attacker, args.defender])
    announce(args.quiet)
    config = task.keepout
    players = {side: make_player(getattr(args, side), side, config)
               for side in ("attacker", "defender")}
    match = KeepoutMatch(config, task.world_config())
    warm_up_keepout(task, args.quiet)
    with tqdm(total=args.trials, unit="trial", disable=args.quiet or args.json,
              desc="eval") as bar:
        result = evaluate(match, players, args.trials, args.seed, lambda _: bar.update(1))
    scored = sum(r.outcome is Outcome.SCORED for r in result.results)
    emit(args, [
        f"{args.attacker} (attacker) v {args.defender} (defender), {args.trials} trials, "
        f"circle radius {config.circle_radius} m",
        f"attacker expected discounted reward: {result.value}",
        success_line(scored, args.trials),
        "outcomes: " + ", ".join(f"{o.value} {result.fraction(o):.1%}" for o in Outcome),
    ], {"command": "eval", "attacker": args.attacker, "defender": args.defender,
        "trials": args.trials, "seed": args.seed, "value": estimate(result.value),
        "success": success(scored, args.trials),
        "outcomes": {o.value: result.fraction(o) for o in Outcome},
        "settings": task.to_dict()})
    return 0
