"""The thesis's limited players in matrix games (Fact 1, Fact 4, §5.3.1, §5.3.2).

Each :class:`Limitation` is a game, one restricted policy space per player (``None`` for an
unrestricted player) and what the thesis says of it. The command line (``keepout games
restricted``) and the tests take them from :data:`LIMITATIONS`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from keepout.learning.games.matrix import COLONEL_BLOTTO, ROCK_PAPER_SCISSORS, MatrixGame
from keepout.learning.restricted import Restriction

#: "Paper" exactly half of the time, free between Rock and Scissors otherwise (Figure 5.1):
#: the hull of (1/2, 1/2, 0) and (0, 1/2, 1/2).
PAPER_HALF = Restriction(np.array([[0.5, 0.5, 0.0], [0.0, 0.5, 0.5]]), "paper-half")

#: Readings of "the other two armies are allotted randomly" (§5.3.2 leaves it open).
RANDOM_READINGS = ("independent", "uniform")


def blotto_random_armies(armies: int = 4, controlled: int = 2,
                         reading: str = "independent") -> Restriction:
    """A Blotto general who allots only ``controlled`` of its ``armies`` (Definition 8).

    Its implicit actions are its splits of the controlled armies (``controlled-0`` first,
    as Table 2.1(e) orders ``4-0`` first); the rest go to the two battlefields at random:
    ``"independent"``: each army to either field with probability 1/2 (binomial split);
    ``"uniform"``: every split of the random armies equally likely.
    """
    if not 0 <= controlled <= armies:
        raise ValueError(f"cannot control {controlled} of {armies} armies")
    if reading not in RANDOM_READINGS:
        raise ValueError(f"unknown reading {reading!r}; choose from {RANDOM_READINGS}")
    free = armies - controlled
    if reading == "independent":
        split = np.array([math.comb(free, j) for j in range(free + 1)]) / 2.0**free
    else:
        split = np.full(free + 1, 1.0 / (free + 1))
    basis = np.zeros((controlled + 1, armies + 1))
    for c in range(controlled + 1):
        for j, p in enumerate(split):  # j random armies on battlefield 1
            first = controlled - c + j
            basis[c, armies - first] += p
    return Restriction(basis, f"random-{free}-{reading}")


@dataclass(frozen=True)
class Limitation:
    """A matrix game with restricted players, as one of the thesis's examples.

    Attributes:
        name: the ``--restriction`` name.
        game: the explicit game.
        restrictions: one per player; ``None`` is unrestricted.
        convex: whether the spaces are the hulls (False: only the basis strategies
            themselves, e.g. deterministic policies).
        thesis: what the thesis states, with its section.
    """

    name: str
    game: MatrixGame
    restrictions: tuple[Restriction | None, ...]
    convex: bool
    thesis: str


#: Explicit action names per game and player (Table 2.1).
ACTION_NAMES: dict[str, tuple[tuple[str, ...], ...]] = {
    "rps": (("Rock", "Paper", "Scissors"),) * 2,
    "blotto": (("4-0", "3-1", "2-2", "1-3", "0-4"), ("3-0", "2-1", "1-2", "0-3")),
}
#: The restriction ``keepout games restricted`` uses when none is named.
DEFAULT_RESTRICTION = {"rps": "paper-half", "blotto": "random-two"}

_DETERMINISTIC = Restriction(np.eye(3), "deterministic")

LIMITATIONS: dict[str, dict[str, Limitation]] = {
    "rps": {
        "paper-half": Limitation(
            "paper-half", ROCK_PAPER_SCISSORS, (PAPER_HALF, None), True,
            "§5.3.1, Fig 5.5: player 1 plays Paper with probability 1/2; the unrestricted "
            "player's value is 1/6 instead of 0"),
        "paper-half-column": Limitation(
            "paper-half-column", ROCK_PAPER_SCISSORS, (None, PAPER_HALF), True,
            "Fact 4, Fig 5.1: a restricted equilibrium that is not a Nash equilibrium"),
        "deterministic": Limitation(
            "deterministic", ROCK_PAPER_SCISSORS, (_DETERMINISTIC, _DETERMINISTIC), False,
            "Fact 1: none of the nine joint deterministic policies is a restricted "
            "equilibrium"),
        "none": Limitation("none", ROCK_PAPER_SCISSORS, (None, None), True,
                           "§2.3.2, Fig 5.4: the unique equilibrium is uniform, value 0"),
    },
    "blotto": {
        "random-two": Limitation(
            "random-two", COLONEL_BLOTTO, (blotto_random_armies(reading="independent"), None),
            True, "§5.3.2, Fig 5.7: player 1 allots two armies, two at random (each army "
            "independently); the unrestricted player's value is 0 instead of -14/9"),
        "random-two-uniform": Limitation(
            "random-two-uniform", COLONEL_BLOTTO,
            (blotto_random_armies(reading="uniform"), None), True,
            "§5.3.2, Fig 5.7, the other reading (the random pair's split uniform): value 0"),
        "none": Limitation("none", COLONEL_BLOTTO, (None, None), True,
                           "§2.3.2, Fig 5.6: player 1's value 14/9"),
    },
}
