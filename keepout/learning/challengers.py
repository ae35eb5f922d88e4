"""A frozen policy against every kind of challenger the small games offer, side by side.

Kinds: ``grawolf``, the thesis's learned challenger (goofspiel: GraWoLF at the fixed rate
delta_l on its own coder, §6.4.1; grid soccer: Q-learning with optimistic Q, §4.4.3);
``exact``, the exact best response (goofspiel n <= 6, grid soccer); ``deep``, a PPO
challenger trained through the game's Gymnasium environment (:mod:`keepout.learning.deep`,
the optional torch extra). Each result is the frozen policy's value against that
challenger; the worst case is the lowest (goofspiel: fraction of the points; grid soccer:
percent of goals won; keepout: the frozen side's worst, :func:`worst_case`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

KINDS = ("grawolf", "exact", "deep")

DEEP_STEPS = {"goofspiel": 100_000, "gridsoccer": 200_000, "keepout": 393_216}
"""Environment steps a deep challenger trains by default (README: the calibration; keepout's
192 rollouts of 4 x 512 decisions: an attacker's value no longer moves there, a defender's
still gains about 0.03 a doubling, against 0.11 from 32,768 to 98,304)."""

KEEPOUT_CHALLENGER_TRIALS = 48_000
"""Trials keepout's GraWoLF challenger trains by default: the thesis's 4,000 had not
converged, single policies still jumped between 24,000 and 48,000, and from 48,000 to
96,000 no policy's value moved by more than a 200-trial evaluation resolves (README: the
keepout challengers). Converged is not the worst case: PPO finds lower values."""


@dataclass(frozen=True)
class ChallengeResult:
    """One challenger's verdict on a frozen policy.

    Attributes:
        kind: the challenger kind (one of :data:`KINDS`).
        value: the frozen policy's value against it (lower is a stronger challenger).
        half_width: 95% interval of a sampled value; 0 for an exact one.
        how: what was run, for the printout.
    """

    kind: str
    value: float
    half_width: float
    how: str


def worst_case(results: Sequence[ChallengeResult], higher_is_worse: bool = False
               ) -> ChallengeResult:
    """The challenger that held the policy lowest (highest where ``higher_is_worse``: a
    keepout defender, whose value is the attacker's reward)."""
    if not results:
        raise ValueError("no challenger results")
    return (max if higher_is_worse else min)(results, key=lambda r: r.value)


def format_results(results: Sequence[ChallengeResult], unit: str,
                   higher_is_worse: bool = False) -> str:
    """One line per challenger kind, then which one found the worst case."""
    lines = []
    for r in results:
        interval = "exact" if r.half_width == 0.0 else f"± {r.half_width:.4f}"
        lines.append(f"  {r.kind:<8} {r.value:+.4f} {unit} ({interval}; {r.how})")
    worst = worst_case(results, higher_is_worse)
    lines.append(f"  worst case found by: {worst.kind} ({worst.value:+.4f} {unit})")
    return "\n".join(lines)


def check_kinds(kinds: Sequence[str], exact_possible: bool, game: str) -> None:
    """A clear error, before any work, for a kind the game cannot offer."""
    for kind in kinds:
        if kind not in KINDS:
            raise ValueError(f"challenger kinds are {', '.join(KINDS)}; got {kind!r}")
        if kind == "deep":
            from keepout.learning.deep import check_available

            check_available()
        if kind == "exact" and not exact_possible:
            from keepout.learning.games.goofspiel_exact import MAX_CARDS

            raise ValueError(f"no exact best response for {game}: the game is too large to "
                             f"enumerate (exact is offered for goofspiel up to {MAX_CARDS} "
                             "cards and grid soccer)")


def _interval(values: np.ndarray) -> float:
    return float(1.96 * values.std(ddof=1) / math.sqrt(values.size)) if values.size > 1 else 0.0


def goofspiel_challenges(n: int, policy, coder, kinds: Sequence[str], challenger_games: int,
                         eval_games: int, seed: int, deep_steps: int | None = None
                         ) -> list[ChallengeResult]:
    """A frozen goofspiel policy (seat one, seen through ``coder``) against each kind;
    a deep challenger's value is exact for n <= 6, else sampled over ``eval_games``."""
    from keepout.learning.games.goofspiel import challenger_coder, play_agents
    from keepout.learning.games.goofspiel_exact import MAX_CARDS, agent_bidder, best_response
    from keepout.learning.validation import train_goofspiel_challenger

    check_kinds(kinds, n <= MAX_CARDS, f"goofspiel with {n} cards")
    out = []
    for kind in kinds:
        if kind == "grawolf":
            ch_coder = challenger_coder(n, coder.table_size, coder.seed)
            rng = np.random.default_rng([seed, 17])
            fixed = train_goofspiel_challenger(n, policy, coder, challenger_games, rng,
                                               ch_coder).frozen()
            values = np.array([play_agents(n, policy, fixed, coder, rng, ch_coder)
                               for _ in range(eval_games)]) / (n * (n + 1) / 2)
            out.append(ChallengeResult(kind, float(values.mean()), _interval(values),
                                       f"GraWoLF at delta_l, {challenger_games} games, "
                                       f"{ch_coder.groups[0].tilings} tilings; "
                                       f"{eval_games} evaluation games"))
        elif kind == "deep":
            out.append(deep_goofspiel(n, agent_bidder(policy, coder), eval_games, seed,
                                       deep_steps or DEEP_STEPS["goofspiel"]))
        else:
            value = best_response(n, agent_bidder(policy, coder)).value
            out.append(ChallengeResult(kind, value, 0.0, "game tree enumerated"))
    return out


def deep_goofspiel(n: int, one, eval_games: int, seed: int, steps: int) -> ChallengeResult:
    """A deep challenger trained ``steps`` against the bidder ``one``: its value exact for
    n <= 6, else sampled over ``eval_games``."""
    from keepout.learning.deep import goofspiel_challenger
    from keepout.learning.games.goofspiel_exact import exact_value
    from keepout.learning.validation import EXACT_CARDS

    two = goofspiel_challenger(n, one, steps, seed)
    how = f"PPO, {steps} steps"
    if n <= EXACT_CARDS:
        return ChallengeResult("deep", exact_value(n, one, two), 0.0,
                               f"{how}; scored on the enumerated tree")
    values = sampled_values(n, one, two, eval_games, np.random.default_rng([seed, 18]))
    return ChallengeResult("deep", float(values.mean()), _interval(values),
                           f"{how}; {eval_games} evaluation games")


def sampled_values(n: int, one, two, games: int, rng: np.random.Generator) -> np.ndarray:
    """Player one's score difference (fraction of the points) in each of ``games`` games
    between two bidders (:data:`~keepout.learning.games.goofspiel_exact.Bidder`)."""
    from keepout.learning.games.goofspiel import play_game

    def chooser(bidder):
        def choose(hand, opp, deck, card, rng):
            own = tuple(sorted(hand))
            p = bidder(own, tuple(sorted(opp)), tuple(sorted(deck)), card)
            return own[int(rng.choice(len(own), p=np.asarray(p) / np.sum(p)))]
        return choose

    return np.array([play_game(n, chooser(one), chooser(two), rng)
                     for _ in range(games)]) / (n * (n + 1) / 2)


def gridsoccer_challenges(policy, kinds: Sequence[str], challenger_steps: int,
                          eval_steps: int, seed: int, deep_steps: int | None = None,
                          deep_tries: int = 1) -> list[ChallengeResult]:
    """A frozen grid-soccer policy (A's seat, a PolicyHillClimber) against each kind; the
    values are A's percent of goals (a deep challenger's scored exactly on the MDP; the
    best of ``deep_tries`` PPO seeds)."""
    from keepout.learning.games.gridsoccer import (
        behaviour_table,
        evaluate_challenger,
        train_challenger,
    )
    from keepout.learning.games.gridsoccer_exact import best_response

    check_kinds(kinds, True, "grid soccer")
    out = []
    for kind in kinds:
        if kind == "grawolf":
            rng = np.random.default_rng([seed, 17])
            challenger = train_challenger(policy, rng, challenger_steps)
            won, lost = evaluate_challenger(policy, challenger, rng, eval_steps)
            games = max(won + lost, 1)
            p = won / games
            out.append(ChallengeResult(kind, 100.0 * p,
                                       100.0 * 1.96 * math.sqrt(p * (1 - p) / games),
                                       f"Q-learning, {challenger_steps} steps; {eval_steps} "
                                       f"evaluation steps, {won + lost} goals"))
        elif kind == "deep":
            from keepout.learning.deep import gridsoccer_challenger
            from keepout.learning.games.gridsoccer_exact import induced_model, percent_won

            steps = deep_steps or DEEP_STEPS["gridsoccer"]
            table = behaviour_table(policy)
            pi_b = gridsoccer_challenger(table, steps, seed, tries=deep_tries)
            tried = f", best of {deep_tries} seeds" if deep_tries > 1 else ""
            out.append(ChallengeResult(kind, percent_won(induced_model(table), pi_b), 0.0,
                                       f"PPO, {steps} steps{tried}; scored on the induced "
                                       "MDP"))
        else:
            out.append(ChallengeResult(kind, best_response(behaviour_table(policy)).percent_won,
                                       0.0, "MDP induced by the frozen policy, solved"))
    return out
