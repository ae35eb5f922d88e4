"""``keepout games ...``: run the learners on the thesis's small games.

Subcommands: ``matrix`` (Table 2.1 games with PHC-family learners), ``goofspiel`` (GraWoLF),
``gridsoccer`` (the challenger protocol of §4.4.3), ``gridnav`` (Hu's grid navigation in
self-play, §4.4.2), ``restricted`` (chapter 5: restricted equilibria and WoLF-PHC with a
limited player) and ``validate`` (the table beside the thesis's figures; reduced sizes
unless ``--full``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from keepout.cli import numbers


def register(subparsers: argparse._SubParsersAction) -> None:
    games = subparsers.add_parser(
        "games", help="learners on the thesis's small games",
        description="The thesis's small games (chapters 2, 4 and 5), each with its learners: "
                    "matrix games, goofspiel, grid soccer, grid navigation, restricted "
                    "players, and a validation table beside the thesis's figures. Learner "
                    "names: wolf, fast, slow (GraWoLF's rates); wolf-phc, phc, q, phc-l, "
                    "phc-w (the PHC family).")
    sub = games.add_subparsers(dest="game", metavar="GAME", required=True)

    matrix = sub.add_parser(
        "matrix", help="repeated matrix game in self-play (Table 2.1)",
        description="Two learners play a Table 2.1 matrix game against each other for STEPS "
                    "steps; prints each player's final policy and its distance from the "
                    "game's equilibrium over the last 20% of play.")
    matrix.add_argument("--game", default="rps",
                        choices=["matching-pennies", "rps", "coordination", "bach-stravinsky",
                                 "blotto", "three-pennies"])
    matrix.add_argument("--learner", default="wolf-phc", choices=["wolf-phc", "phc", "q"])
    matrix.add_argument("--steps", type=numbers.count, default=1_000_000)
    matrix.add_argument("--ratio", type=numbers.positive, default=2.0, help="delta_l / delta_w")
    matrix.add_argument("--seed", type=numbers.seed, default=0)
    add_quiet(matrix)
    matrix.set_defaults(func=_matrix)

    goof = sub.add_parser(
        "goofspiel", help="GraWoLF self-play, then v. random and challenger",
        description="A GraWoLF learner plays goofspiel with N cards against itself, then is "
                    "frozen and evaluated against the random player, a GraWoLF challenger "
                    "and (up to 6 cards) the exact best response (§4.4.4, Figure 4.8).")
    goof.add_argument("--cards", type=numbers.at_least(2), default=4)
    goof.add_argument("--learner", "--variant", dest="learner", default="wolf",
                      choices=["wolf", "fast", "slow"],
                      help="GraWoLF's rates (--variant: the old name)")
    goof.add_argument("--games", type=numbers.count, default=40_000)
    goof.add_argument("--challenger-games", type=numbers.count, default=None,
                      help="challenger's training games (default: the converged size)")
    goof.add_argument("--eval-games", type=numbers.count, default=1_000)
    goof.add_argument("--seed", type=numbers.seed, default=0)
    add_quiet(goof)
    goof.set_defaults(func=_goofspiel)

    soccer = sub.add_parser(
        "gridsoccer", help="self-play then Q-learning challengers",
        description="A PHC-family learner plays Littman's grid soccer against itself; "
                    "snapshots are frozen and challenged by Q-learning and by the exact best "
                    "response; prints the % of games the learner wins against each (§4.4.3, "
                    "Figure 4.6).")
    soccer.add_argument("--learner", default="wolf-phc", action=SoccerLearner,
                        metavar="{" + ",".join(SOCCER_LEARNERS) + "}",
                        help="WoLF-PHC, or PHC at delta_l or delta_w (old names WoLF, PHC(L), "
                             "PHC(W) still accepted)")
    soccer.add_argument("--steps", type=numbers.count, default=1_000_000)
    soccer.add_argument("--extra-steps", type=numbers.count, default=250_000)
    soccer.add_argument("--every", type=numbers.count, default=50_000)
    soccer.add_argument("--challenger-steps", type=numbers.count, default=None,
                        help="Q challenger's training steps (default: the converged size)")
    soccer.add_argument("--eval-steps", type=numbers.count, default=100_000)
    soccer.add_argument("--seed", type=numbers.seed, default=0)
    add_quiet(soccer)
    soccer.set_defaults(func=_gridsoccer)

    nav = sub.add_parser(
        "gridnav", help="Hu's grid navigation in self-play (§4.4.2)",
        description="Two learners cross Hu and Wellman's grid in self-play; prints their "
                    "first moves, how often greedy play is collision-free and complete, and "
                    "whether the pair is at a Nash equilibrium.")
    nav.add_argument("--learner", default="wolf-phc", choices=["wolf-phc", "phc", "q"])
    nav.add_argument("--steps", type=numbers.count, default=100_000)
    nav.add_argument("--seed", type=numbers.seed, default=0)
    add_quiet(nav)
    nav.set_defaults(func=_gridnav)

    restricted = sub.add_parser(
        "restricted", help="restricted equilibria and WoLF-PHC with a limited player (ch. 5)",
        description="Solve a matrix game with a restricted player exactly (LP, HiGHS): its "
        "restricted equilibrium and value beside the unrestricted game's; then let WoLF-PHC "
        "(Appendix A's chapter 5 rates) learn it, the limited player hill-climbing over its "
        "basis strategies, and report when play settles near the equilibrium set. "
        "Restrictions: rps paper-half (Fig 5.5, default), paper-half-column (Fact 4), "
        "deterministic (Fact 1), none; blotto random-two (Fig 5.7, each random army "
        "independently; default), random-two-uniform, none; or --basis for your own.")
    restricted.add_argument("--game", default="rps", choices=["rps", "blotto"])
    restricted.add_argument("--restriction", default=None,
                            help="named restriction (see above); default per game")
    restricted.add_argument("--basis", default=None,
                            help='own restriction: basis strategies as rows, e.g. '
                            '"1/2,1/2,0;0,1/2,1/2" (overrides --restriction)')
    restricted.add_argument("--player", type=numbers.count, default=1, choices=[1, 2],
                            help="the player --basis restricts")
    restricted.add_argument("--steps", type=numbers.count0, default=None,
                            help="learning steps (default 100000 rps, 400000 blotto; 0: none)")
    restricted.add_argument("--seed", type=numbers.seed, default=0)
    restricted.add_argument("--threshold", type=numbers.positive, default=0.05,
                            help="distance from the equilibrium set that counts as converged")
    restricted.add_argument("--figure", default=None, metavar="PNG",
                            help="write the strategy trajectories (PNG) here")
    add_quiet(restricted)
    restricted.set_defaults(func=_restricted)

    validate = sub.add_parser(
        "validate", help="table of our results beside the thesis's",
        description="Run each small-game experiment (reduced sizes unless --full) and print "
                    "a table of our results beside the thesis's figures, naming any that do "
                    "not match the thesis's direction.")
    validate.add_argument("--full", action="store_true", help="thesis-sized runs (long)")
    validate.add_argument("--seeds", type=numbers.count, default=1, help="runs per experiment")
    validate.add_argument("--only", choices=["matrix", "gridnav", "goofspiel", "gridsoccer",
                                             "restricted"],
                          action="append", help="restrict to these families")
    validate.add_argument("--deep-steps", type=numbers.count0, default=None,
                          help="steps of the deep (PPO) challenger, a column of its own in "
                               "goofspiel and grid soccer; 0 leaves it out. Default: where "
                               "torch is installed (the deep extra), the calibrated sizes with "
                               "--full, a tenth of them otherwise; without torch, left out")
    add_quiet(validate)
    validate.set_defaults(func=_validate)


#: Grid soccer's learners: one name each, none needing shell quoting -> the thesis's label.
SOCCER_LEARNERS = {"wolf-phc": "WoLF", "phc-l": "PHC(L)", "phc-w": "PHC(W)"}
SOCCER_ALIASES = {label: name for name, label in SOCCER_LEARNERS.items()}


class SoccerLearner(argparse.Action):
    """A grid soccer learner's name, or its old label (``WoLF``, ``PHC(L)``, ``PHC(W)``)."""

    def __call__(self, parser, namespace, value, option_string=None):
        name = SOCCER_ALIASES.get(value, value)
        if name not in SOCCER_LEARNERS:
            parser.error(f"argument {option_string}: invalid choice: {value!r} (choose from "
                         f"{', '.join(SOCCER_LEARNERS)})")
        setattr(namespace, self.dest, name)


def add_quiet(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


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
                           record_every=max(args.steps // 1000, 1), progress=not args.quiet)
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

    r = goofspiel_run(args.cards, Variant(args.learner), args.games,
                      args.challenger_games or CHALLENGER_GAMES, args.eval_games, args.seed,
                      progress=not args.quiet)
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

    won = gridsoccer_run(SOCCER_LEARNERS[args.learner], args.steps, args.extra_steps, args.every,
                         args.challenger_steps or CHALLENGER_STEPS, args.eval_steps,
                         args.seed, progress=not args.quiet)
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


def _parse_basis(text: str) -> list[list[float]]:
    from fractions import Fraction

    try:
        return [[float(Fraction(x.strip())) for x in row.split(",")] for row in text.split(";")]
    except (ValueError, ZeroDivisionError) as error:
        raise ValueError(f"--basis {text!r}: not rows of numbers ({error})") from None


def _restricted(args: argparse.Namespace) -> int:
    from keepout.learning.games.limitations import (
        ACTION_NAMES,
        DEFAULT_RESTRICTION,
        LIMITATIONS,
        Limitation,
    )
    from keepout.learning.restricted import (
        Restriction,
        as_fraction,
        format_strategy,
        matrix_guarantee,
        pure_restricted_equilibria,
        solve_zero_sum,
    )
    from keepout.learning.restricted_phc import CHAPTER_5_RATES, learning_run

    examples = LIMITATIONS[args.game]
    game = examples["none"].game
    if args.basis is not None:
        restrictions: list = [None, None]
        restrictions[args.player - 1] = Restriction(_parse_basis(args.basis), "basis")
        limitation = Limitation("basis", game, tuple(restrictions), True,
                                "(your restriction)")
    else:
        name = args.restriction or DEFAULT_RESTRICTION[args.game]
        if name not in examples:
            raise ValueError(f"no restriction {name!r} for {args.game}; choose from "
                             f"{', '.join(examples)}")
        limitation = examples[name]
    steps = args.steps if args.steps is not None else {"rps": 100_000}.get(args.game, 400_000)
    if steps < 0 or args.threshold <= 0:
        raise ValueError("--steps must be >= 0 and --threshold > 0")
    for i, r in enumerate(limitation.restrictions):
        if r is not None and r.n_actions != game.n_actions(i):
            raise ValueError(f"--basis rows need {game.n_actions(i)} entries for player "
                             f"{i + 1} of {args.game}, got {r.n_actions}")
    names = ACTION_NAMES[args.game]
    print(f"{args.game}, restriction {limitation.name}: {limitation.thesis}")
    for i, r in enumerate(limitation.restrictions):
        if r is not None:
            print(f"  player {i + 1} plays mixtures of "
                  + ", ".join(format_strategy(b) for b in r.basis)
                  + f" over ({', '.join(names[i])})")
    guarantee = matrix_guarantee(game, limitation.convex)
    print(f"existence: {guarantee or 'not guaranteed (Fact 1: non-convex restriction)'}")
    if not limitation.convex:
        found = pure_restricted_equilibria(game, limitation.restrictions)
        total = 1
        for r in limitation.restrictions:
            total *= r.n_basis if r is not None else 1
        print(f"restricted equilibria among the {total} joint basis policies: "
              + (", ".join(str(j) for j in found) if found else "none"))
        return 0
    solution = solve_zero_sum(game, limitation.restrictions)
    nash = solve_zero_sum(game, (None, None))
    for i, vertices in enumerate(solution.sets):
        shown = " .. ".join(format_strategy(v) for v in vertices)
        kind = "the segment " if len(vertices) == 2 else ("the polytope of " if len(
            vertices) > 2 else "")
        print(f"restricted equilibrium, player {i + 1}: {kind}{shown}")
        if limitation.restrictions[i] is not None and len(vertices) == 1:
            print(f"  = weights {format_strategy(solution.weights[i])} on its basis "
                  f"strategies")
    for i, sign in enumerate((1, -1)):
        print(f"value to player {i + 1}: {as_fraction(sign * solution.value)} "
              f"(unrestricted game: {as_fraction(sign * nash.value)})")
    if steps == 0:
        return 0
    run = learning_run(game, limitation.restrictions, CHAPTER_5_RATES[args.game], steps,
                       args.seed, record_every=max(steps // 1000, 1), progress=not args.quiet)
    for i in range(2):
        print(f"WoLF-PHC player {i + 1} after {steps} steps: "
              f"{[round(float(p), 3) for p in run.record[-1, i, : game.n_actions(i)]]}")
    settled = run.converged_at(args.threshold)
    print(f"distance from the restricted equilibrium set: final {run.distance[-1]:.4f}; "
          + (f"below {args.threshold} from step {settled} on" if settled is not None
             else f"not settled below {args.threshold} within the run"))
    if args.figure is not None:
        from keepout.experiments.trajectories import trajectory_figure

        path = trajectory_figure(Path(args.figure), run.record, run.record_every, solution.sets,
                                 names, f"{args.game}, restriction {limitation.name}, "
                                 f"WoLF-PHC seed {args.seed}")
        print(f"figure: {path}")
    return 0


def _validate_deep_steps(steps: int | None, full: bool) -> dict[str, int]:
    """The deep challenger's steps per game for ``validate`` (0: left out); asked for
    explicitly without torch, a one-line error before any work."""
    from keepout.learning.challengers import DEEP_STEPS
    from keepout.learning.deep import available, check_available

    if steps is None:
        if not available():
            return {"goofspiel": 0, "gridsoccer": 0}
        return {g: DEEP_STEPS[g] // (1 if full else 10) for g in ("goofspiel", "gridsoccer")}
    if steps > 0:
        check_available()
    return {"goofspiel": steps, "gridsoccer": steps}


def _validate(args: argparse.Namespace) -> int:
    from keepout.learning import validation as v
    from keepout.learning.games.goofspiel import CHALLENGER_GAMES

    seeds = tuple(range(args.seeds))
    deep = _validate_deep_steps(args.deep_steps, args.full)
    families = args.only or ["matrix", "gridnav", "goofspiel", "gridsoccer", "restricted"]
    rows = []
    if "matrix" in families:
        steps = (1_000_000, 1_000_000) if args.full else (50_000, 120_000)
        rows += v.validate_matrix(steps[0], steps[1], seeds, progress=not args.quiet)
    if "gridnav" in families:
        rows += v.validate_gridnav(100_000 if args.full else 40_000, seeds)
    if "goofspiel" in families:
        if args.full:
            rows += v.validate_goofspiel((4, 8, 13), 40_000, CHALLENGER_GAMES, 1_000, seeds,
                                         not args.quiet, deep["goofspiel"])
        else:
            rows += v.validate_goofspiel((4,), 4_000, 4_000, 1_000, seeds, not args.quiet,
                                         deep["goofspiel"])
    if "gridsoccer" in families:
        if args.full:
            rows += v.validate_gridsoccer(seeds=seeds, progress=not args.quiet,
                                          deep_steps=deep["gridsoccer"])
        else:
            rows += v.validate_gridsoccer(100_000, 50_000, 25_000, 100_000, 30_000, seeds,
                                          not args.quiet, deep["gridsoccer"])
    if "restricted" in families:
        sizes = (100_000, 1_000_000) if args.full else (20_000, 100_000)
        rows += v.validate_restricted(sizes[0], sizes[1], seeds, progress=not args.quiet)
    print(v.format_table(rows))
    differs = [r for r in rows if not r.agrees]
    if differs:
        print(f"\n{len(differs)} result(s) do not match the thesis's direction: "
              + "; ".join(r.experiment for r in differs))
    if not args.full:
        print("\nreduced sizes: run with --full (and --seeds N) for the thesis's protocol")
    return 0
