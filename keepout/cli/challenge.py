"""``keepout challenge``: a saved policy's worst-case value, measured by a challenger (§6.3)."""

from __future__ import annotations

import argparse

from keepout.cli import numbers
from keepout.cli.report import add_json_option
from keepout.cli.task_options import add_task_options, task_settings

SIDES = ("attacker", "defender")
GAMES = ("keepout", "goofspiel", "gridsoccer")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "challenge", help="train a challenger against a saved policy",
        description="Freeze a saved policy, train each challenger kind asked for against it "
                    "(keepout: a GraWoLF challenger at the fixed rate delta_l, and/or a PPO "
                    "one with --challenger deep), evaluate each pair and print the frozen "
                    "policy's value against each kind (keepout: the attacker's expected "
                    "discounted reward with a 95% confidence interval) and which kind found "
                    "the worst case. The GraWoLF challenger is saved beside the policy, in "
                    "<policy>-challenger/ (resumable with --resume).")
    parser.add_argument("policy", metavar="POLICY", help="a saved policy (.npz)")
    parser.add_argument("--game", choices=GAMES, default="keepout",
                        help="keepout (default); goofspiel (POLICY a GraWoLF checkpoint, "
                             "player one) or gridsoccer (a PHC checkpoint, player A)")
    parser.add_argument("--challenger", action="append", choices=["grawolf", "exact", "deep"],
                        help="challenger kind(s), repeatable: grawolf, the thesis's learned "
                             "challenger (GraWoLF at delta_l; Q-learning in grid soccer); "
                             "exact, the exact best response (goofspiel up to 6 cards, grid "
                             "soccer); deep, a PPO challenger through the game's Gymnasium "
                             "environment (needs the deep extra: torch). Default: every kind "
                             "the game offers except deep (keepout: grawolf)")
    parser.add_argument("--deep-steps", type=numbers.count, default=None,
                        help="deep challenger's training steps (defaults: goofspiel 100000, "
                             "grid soccer 200000, keepout 393216 decisions; README)")
    parser.add_argument("--deep-tries", type=numbers.count, default=1,
                        help="grid soccer: PPO seeds the deep challenger trains, keeping the "
                             "one that finds the lowest value (default 1; README)")
    parser.add_argument("--cards", type=numbers.at_least(2), default=4, help="goofspiel's n")
    parser.add_argument("--side", choices=SIDES,
                        help="keepout: the side POLICY plays; the challenger plays the other")
    parser.add_argument("--trials", type=numbers.count, default=None,
                        help="challenger training trials (keepout, 48000), games (goofspiel) "
                             "or steps (grid soccer); defaults: the converged sizes (README)")
    parser.add_argument("--eval-trials", type=numbers.count, default=None,
                        help="evaluation trials, games or steps (1000, 1000, 100000)")
    parser.add_argument("--checkpoint-every", type=numbers.count, default=500, metavar="N")
    parser.add_argument("--out", default=None,
                        help="challenger folder (default: beside POLICY)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the challenger in the folder from its checkpoint")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_json_option(parser)
    add_task_options(parser)
    parser.set_defaults(func=run_challenge)


def run_challenge(args: argparse.Namespace) -> int:
    if args.game != "keepout":
        return _small_game(args)
    from keepout.learning.challengers import KEEPOUT_CHALLENGER_TRIALS, check_kinds

    args.challenger = args.challenger or ["grawolf"]
    check_kinds(args.challenger, False, "keepout")
    if args.side is None:
        raise ValueError("--side is required for a keepout policy")
    for name in ("trials", "eval_trials", "deep_steps"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            raise ValueError(f"--{name.replace('_', '-')} must be at least 1")
    args.trials = KEEPOUT_CHALLENGER_TRIALS if args.trials is None else args.trials
    args.eval_trials = 1000 if args.eval_trials is None else args.eval_trials
    return _keepout(args)


def _small_game(args: argparse.Namespace) -> int:
    """Goofspiel and grid soccer: every requested kind, then which found the worst case."""
    from keepout.learning.challengers import (
        check_kinds,
        format_results,
        goofspiel_challenges,
        gridsoccer_challenges,
    )

    for name in ("trials", "eval_trials", "deep_steps"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            raise ValueError(f"--{name.replace('_', '-')} must be at least 1")
    if args.game == "goofspiel":
        from keepout.learning.games.goofspiel import CHALLENGER_GAMES, goofspiel_coder
        from keepout.learning.games.goofspiel_exact import MAX_CARDS
        from keepout.learning.grawolf import GraWoLF

        if args.cards < 2:
            raise ValueError("--cards must be at least 2")
        kinds = args.challenger or (["grawolf", "exact"] if args.cards <= MAX_CARDS
                                    else ["grawolf"])
        check_kinds(kinds, args.cards <= MAX_CARDS, f"goofspiel with {args.cards} cards")
        learner = GraWoLF.load(args.policy)
        coder = goofspiel_coder(args.cards, learner.config.table_size)
        results = goofspiel_challenges(args.cards, learner.frozen(), coder, kinds,
                                       args.trials or CHALLENGER_GAMES,
                                       args.eval_trials or 1000, args.seed, args.deep_steps)
        unit = "of the points"
    else:
        from keepout.learning.games.gridsoccer import CHALLENGER_STEPS, N_ACTIONS, N_STATES
        from keepout.learning.phc import PolicyHillClimber

        check_kinds(args.challenger or [], True, "grid soccer")
        learner = PolicyHillClimber.load(args.policy)
        if (learner.config.n_states, learner.config.n_actions) != (N_STATES, N_ACTIONS):
            raise ValueError(f"{args.policy}: not a grid soccer policy ({N_STATES} states, "
                             f"{N_ACTIONS} actions)")
        results = gridsoccer_challenges(learner, args.challenger or ["grawolf", "exact"],
                                        args.trials or CHALLENGER_STEPS,
                                        args.eval_trials or 100_000, args.seed,
                                        args.deep_steps, args.deep_tries)
        unit = "% of goals"
    import dataclasses

    from keepout.cli.report import emit
    from keepout.learning.challengers import worst_case

    emit(args, [f"{args.policy} ({args.game}, frozen, player one) against each challenger:",
                format_results(results, unit)],
         {"command": "challenge", "game": args.game, "policy": args.policy, "unit": unit,
          "challengers": [dataclasses.asdict(r) for r in results],
          "worst_case_found_by": worst_case(results).kind})
    return 0


def _keepout(args: argparse.Namespace) -> int:
    from pathlib import Path

    from keepout.learning.challengers import (
        DEEP_STEPS,
        ChallengeResult,
        format_results,
        worst_case,
    )
    from keepout.task.players import load_policy
    from keepout.task.training import TrainConfig

    policy = Path(args.policy)
    from keepout.cli.warmup import announce

    task = task_settings(args, [args.policy])
    announce(args.quiet)
    config = task.keepout
    load_policy(policy, args.side, config)  # fail early on a wrong side or tile coding
    other = SIDES[1 - SIDES.index(args.side)]
    players = {args.side: str(policy.resolve()), other: "challenger"}
    train = TrainConfig(attacker=players["attacker"], defender=players["defender"],
                        trials=args.trials, seed=args.seed,
                        checkpoint_every=args.checkpoint_every, keepout=config,
                        latency=task.latency, position_noise=task.position_noise,
                        realism=task.realism, sensing=task.sensing)
    from keepout.cli.report import emit, estimate, success, success_line
    from keepout.task.evaluate import Estimate
    from keepout.task.rules import Outcome

    better = "lower" if args.side == "defender" else "higher"
    results, lines, records = [], [], []
    for kind in dict.fromkeys(args.challenger):
        if kind == "grawolf":
            result, challenger = _grawolf_keepout(args, train, policy, other)
            value = result.value
            scored = sum(r.outcome is Outcome.SCORED for r in result.results)
            how = f"GraWoLF at delta_l, {args.trials} trials"
            record = {"challenger": challenger}
        else:
            from keepout.learning.deep import keepout_challenger

            steps = args.deep_steps or DEEP_STEPS["keepout"]
            verdict = keepout_challenger(str(policy.resolve()), args.side, steps,
                                         args.eval_trials, args.seed, config,
                                         train.world_config())
            value, scored = Estimate.of(verdict.returns), int(round(sum(verdict.scored)))
            how = f"PPO, {steps} decisions"
            record = {"deep_steps": steps}
        lines += [
            f"{policy} ({args.side}, frozen) v its {kind} challenger ({other}), "
            f"{args.eval_trials} evaluation trials:",
            f"worst-case value (attacker's expected discounted reward; {better} is better "
            f"for the {args.side}): {value}",
            success_line(scored, args.eval_trials),
        ]
        if kind == "grawolf":
            lines.append(f"challenger: {record['challenger']}")
        records.append({"kind": kind, "worst_case_value": estimate(value),
                        "success": success(scored, args.eval_trials), **record})
        results.append(ChallengeResult(kind, value.mean, value.half_width,
                                       f"{how}; success {scored / args.eval_trials:.3f}"))
    worst = worst_case(results, args.side == "defender")
    lines += [f"{policy} ({args.side}) against each challenger:",
              format_results(results, "attacker's reward", args.side == "defender")]
    emit(args, lines,
         {"command": "challenge", "policy": policy, "side": args.side,
          "trials": args.trials, "eval_trials": args.eval_trials, "seed": args.seed,
          "challengers": records, "worst_case_found_by": worst.kind,
          "settings": task.to_dict()})
    return 0


def _grawolf_keepout(args: argparse.Namespace, train, policy, other: str):
    """The thesis's challenger, trained in a locked, resumable run beside the policy:
    its evaluation against the frozen policy and the challenger's saved policy."""
    from pathlib import Path

    from keepout.task.training import Run

    folder = Path(args.out) if args.out else policy.with_name(f"{policy.stem}-challenger")
    with Run(train, folder, resume=args.resume) as run:
        return train_and_evaluate(run, args, policy, other)


def train_and_evaluate(run, args: argparse.Namespace, policy, other: str):
    """Train the (locked) challenger run, then evaluate it against the frozen policy."""
    from tqdm import tqdm

    from keepout.cli.warmup import warm_up_keepout
    from keepout.task.evaluate import evaluate
    from keepout.task.players import make_player
    from keepout.task.trial import KeepoutMatch

    config = run.config.keepout
    warm_up_keepout(run.config.task, args.quiet)
    total = args.trials + args.eval_trials
    with tqdm(total=total, initial=run.done, unit="trial", disable=args.quiet or args.json,
              desc="challenge") as bar:
        summary = run.train(lambda _k, _record: bar.update(1))
        challenger = summary.policies[other]
        match = KeepoutMatch(config, run.config.world_config())
        pair = {args.side: make_player(str(policy), args.side, config),
                other: make_player(str(challenger), other, config)}
        result = evaluate(match, pair, args.eval_trials, args.seed + 1,
                          lambda _r: bar.update(1))
    return result, challenger
