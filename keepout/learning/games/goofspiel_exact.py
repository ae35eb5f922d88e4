"""Exact values and best responses in small goofspiel, by enumerating the game tree.

A frozen policy's bid depends only on what it sees (both hands, the deck, the upturned
card), and every bid is public, so against it the game is a finite MDP over (hand one,
hand two, deck) with the upturned card drawn uniformly from the deck. Enumerating it gives
the exact expected value of two frozen policies, and the exact best response to one: the
true worst case, against which learned challengers are calibrated. The number of states
grows as ``sum_k C(n, k)^3`` (346 at n = 4, 2,252 at n = 5, 15,184 at n = 6), so
:data:`MAX_CARDS` bounds what is offered.

A bidder is the probability of each card of ``sorted(hand)``, exactly as the policy plays
it: a frozen Gibbs policy with exploration ε bids ``(1 - ε) pi + ε / k`` (the ε-greedy
draw of :func:`keepout.learning.policy.sample_epsilon_greedy`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np

from keepout.learning.games.goofspiel import state_points
from keepout.learning.policy import GibbsPolicy, UniformPolicy, softmax
from keepout.learning.tiles import TileCoder

MAX_CARDS = 6

Bidder = Callable[[tuple[int, ...], tuple[int, ...], tuple[int, ...], int], np.ndarray]
"""(own hand, opponent hand, deck with the upturned card, upturned card) -> the
probability of bidding each card of the sorted own hand."""


def agent_bidder(agent: GibbsPolicy | UniformPolicy, coder: TileCoder) -> Bidder:
    """The bid distribution of a frozen agent seated through ``coder`` (as ``TiledPlayer``)."""
    if isinstance(agent, UniformPolicy):
        return lambda hand, opp, deck, card: np.full(len(hand), 1.0 / len(hand))
    if not isinstance(agent, GibbsPolicy):
        raise TypeError(f"exact play needs a frozen policy, got {type(agent).__name__}")

    def bid(hand, opp, deck, card):
        pi = softmax(agent.theta[coder.tiles(state_points(hand, opp, deck, card))].sum(axis=1))
        return (1.0 - agent.epsilon) * pi + agent.epsilon / len(hand)

    return bid


def _cards(mask: int, n: int) -> tuple[int, ...]:
    return tuple(c for c in range(1, n + 1) if mask >> (c - 1) & 1)


def _check(n: int) -> None:
    if not 1 <= n <= MAX_CARDS:
        raise ValueError(f"exact goofspiel is enumerated for 1 to {MAX_CARDS} cards, got {n}")


def exact_value(n: int, one: Bidder, two: Bidder) -> float:
    """Player one's exact expected score difference as a fraction of the n(n+1)/2 points."""
    _check(n)

    @cache
    def value(h1: int, h2: int, deck: int) -> float:
        if deck == 0:
            return 0.0
        a, b, d = _cards(h1, n), _cards(h2, n), _cards(deck, n)
        total = 0.0
        for card in d:
            p1, p2 = one(a, b, d, card), two(b, a, d, card)
            rest = deck & ~(1 << (card - 1))
            for i, x in enumerate(a):
                for j, y in enumerate(b):
                    total += p1[i] * p2[j] * (card * np.sign(x - y) + value(
                        h1 & ~(1 << (x - 1)), h2 & ~(1 << (y - 1)), rest))
        return total / len(d)

    full = (1 << n) - 1
    return value(full, full, full) / (n * (n + 1) / 2)


@dataclass(frozen=True)
class BestResponse:
    """The exact best response to a frozen player one.

    Attributes:
        value: player one's expected score difference against it, as a fraction of the
            points (the lowest any opponent can hold it to: its exact worst case).
        policy: the best response's bid in every state it can reach, keyed by
            (own hand, opponent hand, deck) as sorted card tuples and the upturned card.
    """

    value: float
    policy: dict[tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...], int], int]


def best_response(n: int, one: Bidder) -> BestResponse:
    """Player two's exact best response to ``one`` (ties to the lowest card)."""
    _check(n)
    policy: dict = {}

    @cache
    def value(h1: int, h2: int, deck: int) -> float:  # to player one, two minimising
        if deck == 0:
            return 0.0
        a, b, d = _cards(h1, n), _cards(h2, n), _cards(deck, n)
        total = 0.0
        for card in d:
            p1 = one(a, b, d, card)
            rest = deck & ~(1 << (card - 1))
            replies = [sum(p1[i] * (card * np.sign(x - y) + value(
                h1 & ~(1 << (x - 1)), h2 & ~(1 << (y - 1)), rest)) for i, x in enumerate(a))
                for y in b]
            j = int(np.argmin(replies))
            policy[(b, a, d, card)] = b[j]
            total += replies[j]
        return total / len(d)

    full = (1 << n) - 1
    return BestResponse(value(full, full, full) / (n * (n + 1) / 2), policy)
