"""Seeded experiments that set the learners beside the thesis's reported results.

Each ``validate_*`` function runs one family of experiments at a given size and returns
:class:`Row` s: what was measured, our number, the thesis's, and whether they agree in
direction. The command line prints them (``keepout games validate``); the tests run reduced
sizes and assert the same directions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from keepout.learning.games.goofspiel import challenger_coder, goofspiel_coder, play_agents
from keepout.learning.games.goofspiel_exact import MAX_CARDS, agent_bidder, best_response
from keepout.learning.games.gridnav import self_play as gridnav_self_play
from keepout.learning.games.gridsoccer import (
    CHALLENGER_STEPS,
    GridSoccer,
    behaviour_table,
    percent_won_against_challenger,
    soccer_config,
)
from keepout.learning.games.gridsoccer import train as soccer_train
from keepout.learning.games.gridsoccer_exact import best_response as soccer_best_response
from keepout.learning.games.matrix import (
    GAMES,
    distance_from_equilibrium,
    matrix_learner,
    play_repeated,
)
from keepout.learning.grawolf import GraWoLF, Variant, challenger_config, goofspiel_config
from keepout.learning.phc import PHCVariant, PolicyHillClimber
from keepout.learning.policy import UniformPolicy
from keepout.learning.tiles import TileCoder

EXACT_CARDS = MAX_CARDS
"""Goofspiel sizes up to which validation also computes the exact best response: all that
the enumeration offers (:data:`~keepout.learning.games.goofspiel_exact.MAX_CARDS`)."""


@dataclass(frozen=True)
class Row:
    """One line of a validation table.

    Attributes:
        experiment: game and protocol.
        measure: what the numbers are.
        ours: our measured value(s), formatted.
        thesis: the thesis's value or qualitative result, with its figure.
        agrees: whether ours points the same way as the thesis.
        note: size of the run, or why it differs.
    """

    experiment: str
    measure: str
    ours: str
    thesis: str
    agrees: bool
    note: str = ""


def matrix_distance(game: str, variant: PHCVariant, steps: int, seed: int,
                    ratio: float = 2.0, progress: bool = False) -> float:
    """Mean distance of the joint policy from equilibrium over the last fifth of training."""
    g = GAMES[game]
    learners = [matrix_learner(g, i, variant, ratio=ratio) for i in range(g.n_players)]
    record = play_repeated(g, learners, steps, np.random.default_rng(seed),
                           record_every=max(steps // 1000, 1), progress=progress)
    distance = distance_from_equilibrium(g, record)
    return float(distance[-max(len(distance) // 5, 1):].mean())


def validate_matrix(steps: int = 50_000, three_player_steps: int = 120_000,
                    seeds: Sequence[int] = (0,), progress: bool = False) -> list[Row]:
    """WoLF-PHC spirals in, PHC circles (Figs 4.3-4.4); 3-player pennies needs ratio 3 (4.7)."""
    rows = []
    for game, figure in (("matching-pennies", "Fig 4.3"), ("rps", "Fig 4.4")):
        wolf = [matrix_distance(game, PHCVariant.WOLF, steps, s, progress=progress)
                for s in seeds]
        phc = [matrix_distance(game, PHCVariant.PHC, steps, s, progress=progress)
               for s in seeds]
        rows.append(Row(
            f"{game}, self-play", "distance from equilibrium, last 20% (WoLF-PHC / PHC)",
            f"{np.mean(wolf):.3f} / {np.mean(phc):.3f}",
            f"{figure}: WoLF-PHC spirals in, PHC keeps circling",
            bool(np.mean(wolf) < 0.5 * np.mean(phc)),
            f"{steps} steps, seeds {list(seeds)}"))
    two = [matrix_distance("three-pennies", PHCVariant.WOLF, three_player_steps, s, ratio=2.0,
                           progress=progress) for s in seeds]
    three = [matrix_distance("three-pennies", PHCVariant.WOLF, three_player_steps, s,
                             ratio=3.0, progress=progress) for s in seeds]
    rows.append(Row(
        "three-player pennies, WoLF-PHC", "distance, last 20% (delta_l/delta_w = 2 / 3)",
        f"{np.mean(two):.3f} / {np.mean(three):.3f}",
        "Fig 4.7: converges with ratio 3, not with 2",
        bool(np.mean(three) < 0.1 and np.mean(two) > 0.3),
        f"{three_player_steps} steps, seeds {list(seeds)}"))
    return rows


def format_table(rows: Sequence[Row]) -> str:
    """A plain-text table, one experiment a line, with a MATCH / DIFFERS column."""
    header = ("experiment", "measure", "ours", "thesis", "verdict", "run")
    lines = [(r.experiment, r.measure, r.ours, r.thesis, "match" if r.agrees else "DIFFERS",
              r.note) for r in rows]
    widths = [max(len(str(x[i])) for x in [header, *lines]) for i in range(len(header))]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [fmt.format(*header), fmt.format(*("-" * w for w in widths))]
    out += [fmt.format(*line) for line in lines]
    return "\n".join(out)


@dataclass(frozen=True)
class GoofspielResult:
    """One goofspiel run (§6.4.1), values as fractions of the points in a game.

    Attributes:
        vs_random: the learnt policy's mean score difference against R (Fig 6.4).
        vs_challenger: its mean score difference against a trained challenger (Fig 6.3).
        winning_fraction: fraction of the learner's updates that used delta_w.
        vs_exact: its value against the exact best response (n <= EXACT_CARDS, else None).
        vs_deep: its value against the deep (PPO) challenger, or None when not run.
    """

    vs_random: float
    vs_challenger: float
    winning_fraction: float
    vs_exact: float | None = None
    vs_deep: float | None = None


def train_goofspiel_challenger(n: int, frozen, coder: TileCoder, games: int,
                               rng: np.random.Generator, ch_coder: TileCoder,
                               challenger: GraWoLF | None = None,
                               progress: bool = False) -> GraWoLF:
    """The thesis's challenger (GraWoLF at the fixed rate delta_l, Appendix A's goofspiel
    rates) trained ``games`` games in seat two against ``frozen`` (seen through ``coder``);
    pass ``challenger`` to continue training one."""
    from tqdm import tqdm

    if challenger is None:
        challenger = GraWoLF(challenger_config(goofspiel_config(ch_coder.table_size)))
    for _ in tqdm(range(games), disable=not progress, desc="challenger", unit="game",
                  mininterval=1.0):
        play_agents(n, frozen, challenger, coder, rng, ch_coder)
    return challenger


def goofspiel_run(n: int, variant: Variant, train_games: int, challenger_games: int,
                  eval_games: int, seed: int, progress: bool = False,
                  deep_steps: int = 0) -> GoofspielResult:
    """Self-play for ``train_games``, then the policy frozen against R, the thesis's
    challenger, (n <= EXACT_CARDS) the exact best response and (``deep_steps`` > 0) the
    deep challenger trained that many steps."""
    from tqdm import tqdm

    rng = np.random.default_rng(seed)
    coder = goofspiel_coder(n, seed=seed)
    ch_coder = challenger_coder(n, seed=seed)
    config = goofspiel_config(coder.table_size, variant)
    one, two = GraWoLF(config), GraWoLF(config)
    for _ in tqdm(range(train_games), disable=not progress, desc=f"goofspiel {n} {variant.value}",
                  unit="game", mininterval=1.0):
        play_agents(n, one, two, coder, rng)
    frozen = one.frozen()
    points = n * (n + 1) / 2
    vs_random = np.mean([play_agents(n, frozen, UniformPolicy(), coder, rng)
                         for _ in range(eval_games)]) / points

    fixed = train_goofspiel_challenger(n, frozen, coder, challenger_games, rng, ch_coder,
                                       progress=progress).frozen()
    vs_challenger = np.mean([play_agents(n, frozen, fixed, coder, rng, ch_coder)
                             for _ in range(eval_games)]) / points
    exact = (best_response(n, agent_bidder(frozen, coder)).value if n <= EXACT_CARDS
             else None)
    return GoofspielResult(float(vs_random), float(vs_challenger),
                           one.stats().winning_fraction, exact,
                           _deep_value(n, frozen, coder, eval_games, seed, deep_steps))


def _deep_value(n: int, frozen, coder: TileCoder, eval_games: int, seed: int,
                steps: int) -> float | None:
    """The frozen policy's value against a deep challenger (None when ``steps`` is 0)."""
    if not steps:
        return None
    from keepout.learning.challengers import deep_goofspiel

    return deep_goofspiel(n, agent_bidder(frozen, coder), eval_games, seed, steps).value


def random_policy_challenges(n: int, challenger_games: int, eval_games: int,
                             seed: int, deep_steps: int = 0
                             ) -> tuple[float, float | None, float | None]:
    """R under the same challengers as the learners: (v. the thesis's challenger, v. the
    exact best response or None, v. the deep challenger or None), the like-for-like
    baseline of Fig 6.3."""
    rng = np.random.default_rng([seed, 99])
    coder, ch_coder = goofspiel_coder(n, seed=seed), challenger_coder(n, seed=seed)
    random = UniformPolicy()
    fixed = train_goofspiel_challenger(n, random, coder, challenger_games, rng,
                                       ch_coder).frozen()
    value = np.mean([play_agents(n, random, fixed, coder, rng, ch_coder)
                     for _ in range(eval_games)]) / (n * (n + 1) / 2)
    exact = (best_response(n, agent_bidder(random, coder)).value if n <= EXACT_CARDS
             else None)
    return float(value), exact, _deep_value(n, random, coder, eval_games, seed, deep_steps)


def validate_goofspiel(sizes: Sequence[int] = (4,), train_games: int = 40_000,
                       challenger_games: int = 10_000, eval_games: int = 1_000,
                       seeds: Sequence[int] = (0,), progress: bool = False,
                       deep_steps: int = 0) -> list[Row]:
    """Fig 6.4 (LL v. R > 0) and Fig 6.3 (WoLF beats Fast and Slow against challengers);
    ``deep_steps`` > 0 adds the deep challenger's rows."""
    rows = []
    for n in sizes:
        results = {v: [goofspiel_run(n, v, train_games, challenger_games, eval_games, s,
                                     progress, deep_steps) for s in seeds] for v in Variant}
        wolf_random = np.array([r.vs_random for r in results[Variant.WOLF]])
        rows.append(Row(
            f"goofspiel n={n}, GraWoLF self-play", "LL v. R, fraction of points",
            f"{wolf_random.mean():+.3f}", "Fig 6.4: positive, significant for n = 4, 8, 13",
            bool(wolf_random.mean() > 0),
            f"{train_games} games, {eval_games} eval, seeds {list(seeds)}"))
        random = [random_policy_challenges(n, challenger_games, eval_games, s, deep_steps)
                  for s in seeds]
        kinds = {"grawolf": ({v: np.mean([r.vs_challenger for r in results[v]])
                              for v in Variant}, np.mean([r[0] for r in random]))}
        if n <= EXACT_CARDS:
            kinds["exact"] = ({v: np.mean([r.vs_exact for r in results[v]]) for v in Variant},
                              np.mean([r[1] for r in random]))
        if deep_steps:
            kinds["deep"] = ({v: np.mean([r.vs_deep for r in results[v]]) for v in Variant},
                             np.mean([r[2] for r in random]))
        for kind, (values, r_value) in kinds.items():
            rows.append(Row(
                f"goofspiel n={n}, v. {kind} challenger", "value, WoLF / Fast / Slow (R)",
                " / ".join(f"{values[v]:+.3f}" for v in Variant) + f" ({r_value:+.3f})",
                "Fig 6.3: WoLF above Fast and Slow, all above R",
                bool(values[Variant.WOLF] > max(values[Variant.FAST], values[Variant.SLOW])
                     and min(values.values()) > r_value),
                (f"PPO {deep_steps} steps" if kind == "deep"
                 else f"challenger {challenger_games} games") + f", seeds {list(seeds)}"))
        worst = {v: min((vals[v], kind) for kind, (vals, _) in kinds.items()) for v in Variant}
        r_worst = min((r_value, kind) for kind, (_, r_value) in kinds.items())
        rows.append(Row(
            f"goofspiel n={n}, worst case", "lowest over challenger kinds (found by)",
            " / ".join(f"{worst[v][0]:+.3f} ({worst[v][1]})" for v in Variant)
            + f"; R {r_worst[0]:+.3f} ({r_worst[1]})",
            "Fig 6.3: WoLF above Fast and Slow, all above R",
            bool(worst[Variant.WOLF][0] > max(worst[Variant.FAST][0], worst[Variant.SLOW][0])
                 and min(w for w, _ in worst.values()) > r_worst[0]),
            f"kinds {', '.join(kinds)}; R under the same challengers"))
    return rows


SOCCER_PLAYERS = {"WoLF": (PHCVariant.WOLF, False), "PHC(L)": (PHCVariant.PHC, True),
                  "PHC(W)": (PHCVariant.PHC, False)}


def gridsoccer_run(player: str, train_steps: int, extra_steps: int, every: int,
                   challenger_steps: int, eval_steps: int, seed: int,
                   progress: bool = False, deep_steps: int = 0) -> dict[str, float]:
    """§4.4.3: self-play, then the worst % won over the checkpoints, against the Q-learning
    challenger (``grawolf``, the thesis's kind), the exact best response and (``deep_steps``
    > 0) the deep challenger trained that many steps."""
    from tqdm import tqdm

    variant, losing = SOCCER_PLAYERS[player]
    rng = np.random.default_rng(seed)
    game = GridSoccer(rng)
    a, b = PolicyHillClimber(soccer_config(variant, losing)), PolicyHillClimber(
        soccer_config(variant, losing))
    chunk = max(train_steps // 100, 1)
    for _ in tqdm(range(0, train_steps, chunk), disable=not progress, unit="chunk",
                  desc=f"soccer {player}", mininterval=1.0):
        soccer_train(game, a, b, chunk)

    def checkpoint() -> dict[str, float]:
        table = behaviour_table(a)
        out = {"grawolf": percent_won_against_challenger(a, rng, challenger_steps,
                                                         eval_steps),
               "exact": soccer_best_response(table).percent_won}
        if deep_steps:
            from keepout.learning.deep import gridsoccer_challenger
            from keepout.learning.games.gridsoccer_exact import induced_model, percent_won

            out["deep"] = percent_won(induced_model(table),
                                      gridsoccer_challenger(table, deep_steps, seed))
        return out

    worst = checkpoint()
    for _ in range(0, extra_steps, every):
        soccer_train(game, a, b, every)
        worst = {k: min(worst[k], v) for k, v in checkpoint().items()}
    return worst


def validate_gridsoccer(train_steps: int = 1_000_000, extra_steps: int = 250_000,
                        every: int = 50_000, challenger_steps: int = CHALLENGER_STEPS,
                        eval_steps: int = 100_000, seeds: Sequence[int] = (0,),
                        progress: bool = False, deep_steps: int = 0) -> list[Row]:
    """Fig 4.6: % of games won v. challenger, WoLF > PHC(L), PHC(W); Minimax-Q 37.5%; the
    same against the exact best response (and the deep challenger, ``deep_steps`` > 0),
    and which kind found each worst case."""
    runs = {p: [gridsoccer_run(p, train_steps, extra_steps, every, challenger_steps,
                               eval_steps, s, progress, deep_steps) for s in seeds]
            for p in SOCCER_PLAYERS}
    deep = f", PPO {deep_steps}" if deep_steps else ""
    return gridsoccer_rows(runs, f"{train_steps}+{extra_steps} steps, challenger "
                                 f"{challenger_steps}+{eval_steps}{deep}, seeds {list(seeds)}")


def gridsoccer_rows(runs: dict[str, list[dict[str, float]]], size: str) -> list[Row]:
    """:func:`validate_gridsoccer`'s rows from its runs (per player, one
    :func:`gridsoccer_run` result per seed); ``size`` describes them."""
    rows = []
    names = {"grawolf": "Q challenger", "exact": "exact best response",
             "deep": "deep (PPO) challenger"}
    kinds = [k for k in names if k in next(iter(runs.values()))[0]]
    for kind in kinds:
        name = names[kind]
        won = {p: np.mean([r[kind] for r in runs[p]]) for p in SOCCER_PLAYERS}
        rows.append(Row(
            f"grid soccer, self-play + {name}",
            "% won v. challenger, WoLF / PHC(L) / PHC(W)",
            " / ".join(f"{won[p]:.1f}" for p in SOCCER_PLAYERS),
            "Fig 4.6: WoLF highest (near Minimax-Q's 37.5%), both PHC lower",
            bool(won["WoLF"] > max(won["PHC(L)"], won["PHC(W)"])), size))
    worst = {p: min((np.mean([r[k] for r in runs[p]]), k) for k in kinds)
             for p in SOCCER_PLAYERS}
    rows.append(Row(
        "grid soccer, worst case", "lowest % won over challenger kinds (found by)",
        " / ".join(f"{worst[p][0]:.1f} ({worst[p][1]})" for p in SOCCER_PLAYERS),
        "Fig 4.6: WoLF highest", bool(worst["WoLF"][0] > max(worst["PHC(L)"][0],
                                                              worst["PHC(W)"][0])),
        "kinds " + ", ".join(kinds).replace("grawolf", "grawolf (Q-learning)")))
    return rows


def validate_gridnav(steps: int = 100_000, seeds: Sequence[int] = (0,)) -> list[Row]:
    """§4.4.2, Fig 4.5: WoLF-PHC (and PHC alike) in self-play reach a pure Nash equilibrium."""
    rows = []
    for variant, name in ((PHCVariant.WOLF, "WoLF-PHC"), (PHCVariant.PHC, "PHC")):
        outcomes = [gridnav_self_play(variant, steps, s) for s in seeds]
        reached = sum(o.at_equilibrium for o in outcomes)
        moves = ", ".join(f"{o.first_moves[0]}{o.first_moves[1]}" for o in outcomes)
        confidence = min(o.start_confidence for o in outcomes)
        rows.append(Row(
            f"grid navigation, {name} self-play", "runs at an equilibrium (first moves A B; "
            "min start prob)", f"{reached}/{len(outcomes)} ({moves}; {confidence:.3f})",
            "Fig 4.5: converges to one pure equilibrium (one E/W, one N); PHC similar",
            reached == len(outcomes), f"{steps} steps, seeds {list(seeds)}"))
    return rows


def _fraction_text(x: float) -> str:
    from keepout.learning.restricted import as_fraction

    return str(as_fraction(x)).replace("-", "−")


def convergence_text(steps: Sequence[int | None], length: int) -> tuple[float, str]:
    """Mean steps to converge (censored runs count as ``length``), formatted with its 95%
    interval and the number of runs that never settled."""
    from keepout.experiments.stats import sample

    s = sample([length if x is None else x for x in steps])
    censored = sum(x is None for x in steps)
    interval = "" if s.n < 2 else f" ± {s.half_width:,.0f}"
    return s.mean, f"{s.mean:,.0f}{interval}" + (f" ({censored} never)" if censored else "")


def validate_restricted(rps_steps: int = 20_000, blotto_steps: int = 100_000,
                        seeds: Sequence[int] = (0,), threshold: float = 0.1,
                        progress: bool = False) -> list[Row]:
    """Chapter 5: exact restricted equilibria (Facts 1, 4; §5.3.1-2) and the remark that
    restricted play converges faster (steps until the distance stays below ``threshold``).

    Steps of 0 skip that game's learning runs.
    """
    from keepout.learning.games.limitations import LIMITATIONS
    from keepout.learning.restricted import (
        format_strategy,
        is_restricted_equilibrium,
        pure_restricted_equilibria,
        solve_zero_sum,
    )
    from keepout.learning.restricted_phc import CHAPTER_5_RATES, compare_convergence

    rps, blotto = LIMITATIONS["rps"], LIMITATIONS["blotto"]
    rows = []
    lim = rps["paper-half"]
    restricted, nash = solve_zero_sum(lim.game, lim.restrictions), solve_zero_sum(
        lim.game, (None, None))
    rows.append(Row(
        "rps, player 1 plays Paper 1/2", "player 2's value, restricted / Nash (LP)",
        f"{_fraction_text(-restricted.value)} / {_fraction_text(-nash.value)}",
        "§5.3.1, Fig 5.5: 1/6 compared to 0",
        abs(-restricted.value - 1 / 6) < 1e-9 and abs(nash.value) < 1e-9,
        "restricted equilibrium " + " v. ".join(format_strategy(s)
                                                for s in restricted.strategies)))
    lim = rps["paper-half-column"]
    fact4 = solve_zero_sum(lim.game, lim.restrictions)
    joint = list(fact4.strategies)
    rows.append(Row(
        "rps, player 2 plays Paper 1/2", "restricted equilibrium; a Nash equilibrium?",
        " v. ".join(format_strategy(s) for s in joint) + "; "
        + ("yes" if is_restricted_equilibrium(lim.game, (None, None), joint) else "no"),
        "Fact 4, Fig 5.1: a restricted equilibrium that is not Nash",
        is_restricted_equilibrium(lim.game, lim.restrictions, joint)
        and not is_restricted_equilibrium(lim.game, (None, None), joint)))
    lim = rps["deterministic"]
    pure = pure_restricted_equilibria(lim.game, lim.restrictions)
    rows.append(Row("rps, both players deterministic", "restricted equilibria (of 9)",
                    str(len(pure)), "Fact 1: none", not pure))
    values = {name: solve_zero_sum(blotto[name].game, blotto[name].restrictions).value
              for name in ("random-two", "random-two-uniform", "none")}
    rows.append(Row(
        "Blotto, player 1 allots 2 of 4 armies", "player 2's value, independent / uniform "
        "random armies / Nash (LP)", " / ".join(_fraction_text(-v) for v in values.values()),
        "§5.3.2, Fig 5.7: 0 compared to −14/9",
        abs(values["random-two"]) < 1e-9 and abs(values["random-two-uniform"]) < 1e-9
        and abs(values["none"] - 14 / 9) < 1e-9, "value the same under either reading"))
    for game, lim, steps, figure in (("rps", rps["paper-half"], rps_steps, "Figs 5.4-5.5"),
                                     ("blotto", blotto["random-two"], blotto_steps,
                                      "Figs 5.6-5.7")):
        if steps <= 0:
            continue
        result = compare_convergence(lim.game, lim.restrictions, CHAPTER_5_RATES[game],
                                     steps, seeds, threshold,
                                     record_every=max(steps // 500, 1), progress=progress)
        mean_r, text_r = convergence_text(result.restricted, steps)
        mean_u, text_u = convergence_text(result.unrestricted, steps)
        rows.append(Row(
            f"{game}, WoLF-PHC, {lim.name} v. unrestricted",
            f"steps until distance stays < {threshold} (restricted / unrestricted)",
            f"{text_r} / {text_u}", f"{figure}: restricted converges faster",
            mean_r < mean_u, f"{steps} steps, seeds {list(seeds)}, Appendix A ch. 5 rates"))
    return rows
