"""The matrix games of Table 2.1 and a loop that lets tabular learners repeat one.

Payoffs are arrays ``R[i, a_1, ..., a_n]``: player i's payoff for the joint action. Row
player is player 1, column player 2, and in three-player matching pennies player 3 picks
the left or right matrix.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from keepout.learning.hull import distance_to_hull
from keepout.learning.phc import PHCConfig, PHCVariant, PolicyHillClimber
from keepout.learning.schedules import Hyperbolic


@dataclass(frozen=True)
class MatrixGame:
    """A repeated matrix game.

    Attributes:
        name: short name used by the command line.
        payoffs: ``(n_players, |A_1|, ..., |A_n|)`` payoff tensor.
        equilibrium: one Nash equilibrium strategy per player, where known (``None`` for
            games whose equilibria are not interchangeable).
        equilibrium_sets: per player, ``(m_i, |A_i|)`` vertices of its whole set of
            equilibrium strategies where that set is more than the point ``equilibrium``
            gives (zero-sum equilibria are interchangeable, so the joint set is the product).
    """

    name: str
    payoffs: np.ndarray
    equilibrium: tuple[np.ndarray, ...] | None
    equilibrium_sets: tuple[np.ndarray, ...] | None = None

    @property
    def n_players(self) -> int:
        return self.payoffs.shape[0]

    def n_actions(self, player: int) -> int:
        return self.payoffs.shape[1 + player]

    def expected_payoffs(self, strategies: Sequence[np.ndarray]) -> np.ndarray:
        """R_i(sigma) for every player i, for mixed strategies (§2.3.2)."""
        value = self.payoffs
        for strategy in reversed(strategies):
            value = value @ strategy
        return value

    def equilibrium_vertices(self, player: int) -> np.ndarray:
        """Vertices of the player's equilibrium set (one row when it is a point)."""
        if self.equilibrium_sets is not None:
            return self.equilibrium_sets[player]
        if self.equilibrium is None:
            raise ValueError(f"{self.name} has no known equilibrium to measure against")
        return self.equilibrium[player][None, :]


def _two(r1: list, r2: list) -> np.ndarray:
    return np.array([r1, r2], dtype=np.float64)


def _uniform(*sizes: int) -> tuple[np.ndarray, ...]:
    return tuple(np.full(n, 1.0 / n) for n in sizes)


MATCHING_PENNIES = MatrixGame(
    "matching-pennies", _two([[1, -1], [-1, 1]], [[-1, 1], [1, -1]]), _uniform(2, 2))
ROCK_PAPER_SCISSORS = MatrixGame(
    "rps", _two([[0, -1, 1], [1, 0, -1], [-1, 1, 0]], [[0, 1, -1], [-1, 0, 1], [1, -1, 0]]),
    _uniform(3, 3))
COORDINATION = MatrixGame("coordination", _two([[1, 0], [0, 1]], [[1, 0], [0, 1]]), None)
BACH_OR_STRAVINSKY = MatrixGame(
    "bach-stravinsky", _two([[2, 0], [0, 1]], [[1, 0], [0, 2]]), None)
_BLOTTO_1 = [[4, 2, 1, 0], [1, 3, 0, -1], [-2, 2, 2, -2], [-1, 0, 3, 1], [0, 1, 2, 4]]
# The row player's equilibrium is unique; the column player's is the segment between the two
# vertices below (the LP of keepout.learning.restricted finds them; the thesis's (1, 8, 8, 1)
# / 18 is its midpoint).
_BLOTTO_COLUMN_ENDS = np.array([[3, 48, 32, 7], [7, 32, 48, 3]]) / 90.0
COLONEL_BLOTTO = MatrixGame(
    "blotto", _two(_BLOTTO_1, [[-v for v in row] for row in _BLOTTO_1]),
    (np.array([4, 0, 1, 0, 4]) / 9.0, np.array([1, 8, 8, 1]) / 18.0),
    (np.array([[4, 0, 1, 0, 4]]) / 9.0, _BLOTTO_COLUMN_ENDS))


def _three_player_pennies() -> np.ndarray:
    r = np.zeros((3, 2, 2, 2))
    for a1 in range(2):
        for a2 in range(2):
            for a3 in range(2):
                r[0, a1, a2, a3] = float(a1 == a2)  # 1 matches 2
                r[1, a1, a2, a3] = float(a2 == a3)  # 2 matches 3
                r[2, a1, a2, a3] = float(a3 != a1)  # 3 does not match 1
    return r


THREE_PLAYER_PENNIES = MatrixGame("three-pennies", _three_player_pennies(), _uniform(2, 2, 2))

GAMES: dict[str, MatrixGame] = {g.name: g for g in (
    MATCHING_PENNIES, ROCK_PAPER_SCISSORS, COORDINATION, BACH_OR_STRAVINSKY, COLONEL_BLOTTO,
    THREE_PLAYER_PENNIES)}

# Appendix A, chapter 4 (Blotto's from chapter 5): (alpha, delta_w) schedules of the pair
# count; delta_l = 2 delta_w.
THESIS_RATES: dict[str, tuple[Hyperbolic, Hyperbolic]] = {
    "matching-pennies": (Hyperbolic(1.0, 100.0, 10_000.0), Hyperbolic(1.0, 20_000.0, 1.0)),
    "rps": (Hyperbolic(1.0, 10.0, 10_000.0), Hyperbolic(1.0, 20_000.0, 1.0)),
    "three-pennies": (Hyperbolic(1.0, 10.0, 10_000.0), Hyperbolic(1.0, 100.0, 1.0)),
    "blotto": (Hyperbolic(1.0, 10.0, 10_000.0), Hyperbolic(1.0, 20_000.0, 1.0)),
}


def matrix_learner(game: MatrixGame, player: int, variant: PHCVariant,
                   ratio: float = 2.0, rates: tuple[Hyperbolic, Hyperbolic] | None = None,
                   epsilon: float = 0.05) -> PolicyHillClimber:
    """A PHC-family learner for one seat of ``game`` with the appendix's rates.

    ``ratio`` is delta_l / delta_w. Games without appendix rates use rock-paper-scissors'.
    """
    alpha, delta_w = rates or THESIS_RATES.get(game.name, THESIS_RATES["rps"])
    config = PHCConfig(n_states=1, n_actions=game.n_actions(player), gamma=0.0, alpha=alpha,
                       delta_w=delta_w, delta_l=delta_w.scaled(ratio), epsilon=epsilon,
                       variant=variant)
    return PolicyHillClimber(config)


def play_repeated(game: MatrixGame, learners: Sequence[PolicyHillClimber], steps: int,
                  rng: np.random.Generator, record_every: int = 100,
                  progress: bool = False) -> np.ndarray:
    """Let the learners repeat ``game``; returns their policies every ``record_every`` steps.

    Output shape ``(steps // record_every, n_players, max_actions)`` (padded with NaN).
    """
    from tqdm import tqdm

    n = game.n_players
    width = max(game.n_actions(i) for i in range(n))
    record = np.full((steps // record_every, n, width), np.nan)
    payoffs = game.payoffs
    for step in tqdm(range(steps), disable=not progress, desc=game.name, unit="step",
                     mininterval=1.0):
        joint = tuple(learner.act(0, rng) for learner in learners)
        rewards = payoffs[(slice(None), *joint)]
        for i, learner in enumerate(learners):
            learner.learn(0, joint[i], float(rewards[i]), 0, rng)
        if (step + 1) % record_every == 0:
            row = (step + 1) // record_every - 1
            for i, learner in enumerate(learners):
                record[row, i, : game.n_actions(i)] = learner.pi[0]
    return record


def distance_from_equilibrium(game: MatrixGame, record: np.ndarray) -> np.ndarray:
    """Euclidean distance of the joint policy from the game's equilibrium set, per record row.

    Each player's distance is to its whole equilibrium set (a segment for Blotto's column
    player), never to one arbitrary point of it; the joint distance is their root sum of
    squares.
    """
    total = np.zeros(record.shape[0])
    for i in range(game.n_players):
        vertices = game.equilibrium_vertices(i)
        total += distance_to_hull(record[:, i, : vertices.shape[1]], vertices) ** 2
    return np.sqrt(total)
