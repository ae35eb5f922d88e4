"""``keepout games ...``: run the learners on the thesis's small games.

Subcommands: ``matrix`` (Table 2.1 games with PHC-family learners), ``goofspiel`` (GraWoLF),
``gridsoccer`` (the challenger protocol of §4.4.3), ``gridnav`` (Hu's grid navigation in
self-play, §4.4.2) and ``validate`` (the table beside the
thesis's figures; reduced sizes unless ``--full``).
"""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    games = subparsers.add_parser("games", help="learners on the thesis's small games")
    sub = games.add_subparsers(dest="game", metavar="GAME", required=True)

    matrix = sub.add_parser("matrix", help="repeated matrix game in self-play (Table 2.1)")
    matrix.add_argument("--game", default="rps",
                        choices=["matching-pennies", "rps", "coordination", "bach-stravinsky",
                                 "blotto", "three-pennies"])
    matrix.add_argument("--learner", default="wolf-phc", choices=["wolf-phc", "phc", "q"])
    matrix.add_argument("--steps", type=int, default=1_000_000)
    matrix.add_argument("--ratio", type=float, default=2.0, help="delta_l / delta_w")
    matrix.add_argument("--seed", type=int, default=0)
    matrix.set_defaults(func=_matrix)

    goof = sub.add_parser("goofspiel", help="GraWoLF self-play, then v. random and challenger")
    goof.add_argument("--cards", type=int, default=4)
    goof.add_argument("--variant", default="wolf", choices=["wolf", "fast", "slow"])
    goof.add_argument("--games", type=int, default=40_000)
    goof.add_argument("--challenger-games", type=int, default=None,
                      help="challenger's training games (default: the converged size)")
    goof.add_argument("--eval-games", type=int, default=1_000)
    goof.add_argument("--seed", type=int, default=0)
    goof.set_defaults(func=_goofspiel)

    soccer = sub.add_parser("gridsoccer", help="self-play then Q-learning challengers")
    soccer.add_argument("--learner", default="WoLF", choices=["WoLF", "PHC(L)", "PHC(W)"])
    soccer.add_argument("--steps", type=int, default=1_000_000)
    soccer.add_argument("--extra-steps", type=int, default=250_000)
    soccer.add_argument("--every", type=int, default=50_000)
    soccer.add_argument("--challenger-steps", type=int, default=None,
                        help="Q challenger's training steps (default: the converged size)")
    soccer.add_argument("--eval-steps", type=int, default=100_000)
    soccer.add_argument("--seed", type=int, default=0)
    soccer.set_defaults(func=_gridsoccer)

    nav = sub.add_parser("gridnav", help="Hu's grid navigation in self-play (§4.4.2)")
    nav.add_argument("--learner", default="wolf-phc", choices=["wolf-phc", "phc", "q"])
    nav.add_argument("--steps", type=int, default=100_000)
    nav.add_argument("--seed", type=int, default=0)
    nav.set_defaults(func=_gridnav)

    validate = sub.add_parser("validate", help="table of our results beside the thesis's")
    validate.add_argument("--full", action="store_true", help="thesis-sized runs (long)")
    validate.add_argument("--seeds", type=int, default=1, help="runs per experiment")
    validate.add_argument("--only", choices=["matrix", "gridnav", "goofspiel", "gridsoccer"],
                          action="append", help="restrict to these families")
    validate.set_defaults(func=_validate)


def _matrix(args: argparse.Namespace) -> int:
    import numpy as np

    from keepout.learning.games.matrix import (
        GAMES,
        distance_from_equilibrium,
        matrix_learner,
        play_repeated,
    )
    from keepout.learning.phc import PHCVariant

    game = GAMES[args.game]
    variant = PHCVariant(args.learner)
    learners = [matrix_learner(game, i, variant, ratio=args.ratio) for i in range(game.n_players)]
    record = play_repeated(game, learners, args.steps, np.random.default_rng(args.seed),
                           record_every=max(args.steps // 1000, 1), progress=True)
    for i, learner in enumerate(learners):
        print(f"player {i + 1} policy: {np.round(learner.pi[0], 3).tolist()}")
    if game.equilibrium is not None:
        d = distance_from_equilibrium(game, record)
        print(f"distance from equilibrium, last 20%: {d[-max(len(d) // 5, 1):].mean():.4f}")
    return 0


def _goofspiel(args: argparse.Namespace) -> int:
    from keepout.learning.games.goofspiel import CHALLENGER_GAMES
    from keepout.learning.grawolf import Variant
    from keepout.learning.validation import goofspiel_run

    r = goofspiel_run(args.cards, Variant(args.variant), args.games,
                      args.challenger_games or CHALLENGER_GAMES, args.eval_games, args.seed,
                      progress=True)
    found = ("exact" if r.vs_exact is not None and r.vs_exact < r.vs_challenger
             else "grawolf")
    exact = "" if r.vs_exact is None else f"; v. exact best response: {r.vs_exact:+.3f}"
    print(f"LL v. R: {r.vs_random:+.3f} of the points; v. grawolf challenger: "
          f"{r.vs_challenger:+.3f}{exact}; worst case found by: {found}; "
          f"winning updates {100 * r.winning_fraction:.1f}%")
    return 0


def _gridsoccer(args: argparse.Namespace) -> int:
    from keepout.learning.games.gridsoccer import CHALLENGER_STEPS
    from keepout.learning.validation import gridsoccer_run

    won = gridsoccer_run(args.learner, args.steps, args.extra_steps, args.every,
                         args.challenger_steps or CHALLENGER_STEPS, args.eval_steps,
                         args.seed, progress=True)
    found = min(won, key=won.get)
    print(f"{args.learner}: {won['grawolf']:.1f}% of games won against the Q challenger, "
          f"{won['exact']:.1f}% against the exact best response; worst case found by: "
          f"{found} (Minimax-Q, Littman 1994: 37.5% v. its challenger)")
    return 0


def _gridnav(args: argparse.Namespace) -> int:
    from keepout.learning.games.gridnav import self_play
    from keepout.learning.phc import PHCVariant

    r = self_play(PHCVariant(args.learner), args.steps, args.seed)
    print(f"first moves from the start: A {r.first_moves[0]}, B {r.first_moves[1]} "
          f"(probability >= {r.start_confidence:.3f}); greedy games collision-free and "
          f"complete: {100 * r.success:.0f}%, mean {r.mean_steps:.2f} steps")
    print("at a Nash equilibrium" if r.at_equilibrium else "NOT at a Nash equilibrium")
    return 0


def _validate(args: argparse.Namespace) -> int:
    from keepout.learning import validation as v
    from keepout.learning.games.goofspiel import CHALLENGER_GAMES

    seeds = tuple(range(args.seeds))
    families = args.only or ["matrix", "gridnav", "goofspiel", "gridsoccer"]
    rows = []
    if "matrix" in families:
        steps = (1_000_000, 1_000_000) if args.full else (50_000, 120_000)
        rows += v.validate_matrix(steps[0], steps[1], seeds, progress=True)
    if "gridnav" in families:
        rows += v.validate_gridnav(100_000 if args.full else 40_000, seeds)
    if "goofspiel" in families:
        if args.full:
            rows += v.validate_goofspiel((4, 8, 13), 40_000, CHALLENGER_GAMES, 1_000, seeds,
                                         True)
        else:
            rows += v.validate_goofspiel((4,), 4_000, 4_000, 1_000, seeds, True)
    if "gridsoccer" in families:
        if args.full:
            rows += v.validate_gridsoccer(seeds=seeds, progress=True)
        else:
            rows += v.validate_gridsoccer(100_000, 50_000, 25_000, 100_000, 30_000, seeds, True)
    print(v.format_table(rows))
    differs = [r for r in rows if not r.agrees]
    if differs:
        print(f"\n{len(differs)} result(s) do not match the thesis's direction: "
              + "; ".join(r.experiment for r in differs))
    if not args.full:
        print("\nreduced sizes: run with --full (and --seeds N) for the thesis's protocol")
    return 0
