"""WoLF-PHC for a player with a restricted policy space (§5.3), and how fast play converges.

The limited player "maintains Q-values of its restricted set of available strategies and
performs its usual hill-climbing in the mixed space of these strategies": it is an
ordinary :class:`~keepout.learning.phc.PolicyHillClimber` over the basis strategies (the
implicit game's actions), whose chosen basis strategy is then played out as a random
explicit action. Its explicit policy is therefore always in the hull, a convex space, so a
restricted equilibrium exists (Theorem 3) for the learners to converge to. The other player
is an unchanged learner, uninformed of the limitation.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from keepout.learning.games.matrix import MatrixGame, matrix_learner, play_repeated
from keepout.learning.phc import PHCConfig, PHCVariant, PolicyHillClimber
from keepout.learning.restricted import RestrictedEquilibrium, Restriction, solve_zero_sum
from keepout.learning.schedules import Hyperbolic

#: Appendix A, chapter 5: (alpha, delta_w) of the pair count t; delta_l = 2 delta_w. They
#: differ from chapter 4's rock-paper-scissors rates (delta_w = 1 / (100 + t) here).
CHAPTER_5_RATES: dict[str, tuple[Hyperbolic, Hyperbolic]] = {
    "rps": (Hyperbolic(1.0, 10.0, 10_000.0), Hyperbolic(1.0, 100.0, 1.0)),
    "blotto": (Hyperbolic(1.0, 10.0, 10_000.0), Hyperbolic(1.0, 20_000.0, 1.0)),
}


class RestrictedLearner:
    """A PHC-family learner whose actions are a restriction's basis strategies.

    Speaks the same ``act`` / ``learn`` / ``pi`` protocol as the tabular learner, in the
    explicit actions, so :func:`~keepout.learning.games.matrix.play_repeated` runs it
    unchanged.
    """

    def __init__(self, inner: PolicyHillClimber, restriction: Restriction) -> None:
        if inner.config.n_actions != restriction.n_basis:
            raise ValueError(f"learner has {inner.config.n_actions} actions but restriction "
                             f"{restriction.name!r} has {restriction.n_basis} basis strategies")
        self.inner = inner
        self.restriction = restriction
        self._chosen: dict[int, int] = {}

    @property
    def pi(self) -> np.ndarray:
        """Explicit policy ``(n_states, |A|)``: the mixture of basis strategies."""
        return self.inner.pi @ self.restriction.basis

    def act(self, state: int, rng: np.random.Generator) -> int:
        """Choose a basis strategy by WoLF-PHC's policy, then draw an explicit action from it."""
        j = self.inner.act(state, rng)
        self._chosen[state] = j
        p = self.restriction.basis[j]
        return min(int(np.searchsorted(np.cumsum(p), rng.random(), side="right")),
                   p.shape[0] - 1)

    def learn(self, state: int, action: int, reward: float, next_state: int | None,
              rng: np.random.Generator | None = None) -> None:
        """Update the chosen basis strategy's Q-value and hill-climb (``action`` is the
        explicit action drawn; the value belongs to the basis strategy that drew it). Ties
        in Q are broken with ``rng``, as :meth:`PolicyHillClimber.learn` does."""
        if state not in self._chosen:
            raise RuntimeError("learn() before act() in this state")
        self.inner.learn(state, self._chosen.pop(state), reward, next_state, rng)


def restricted_learner(restriction: Restriction, rates: tuple[Hyperbolic, Hyperbolic],
                       ratio: float = 2.0, epsilon: float = 0.05,
                       variant: PHCVariant = PHCVariant.WOLF) -> RestrictedLearner:
    """WoLF-PHC over the restriction's basis strategies with ``rates`` = (alpha, delta_w)."""
    alpha, delta_w = rates
    config = PHCConfig(n_states=1, n_actions=restriction.n_basis, gamma=0.0, alpha=alpha,
                       delta_w=delta_w, delta_l=delta_w.scaled(ratio), epsilon=epsilon,
                       variant=variant)
    return RestrictedLearner(PolicyHillClimber(config), restriction)


def learners_for(game: MatrixGame, restrictions: Sequence[Restriction | None],
                 rates: tuple[Hyperbolic, Hyperbolic], ratio: float = 2.0
                 ) -> list[PolicyHillClimber | RestrictedLearner]:
    """One WoLF-PHC learner per seat; restricted seats learn over their basis."""
    return [matrix_learner(game, i, PHCVariant.WOLF, ratio=ratio, rates=rates) if r is None
            else restricted_learner(r, rates, ratio) for i, r in enumerate(restrictions)]


def steps_to_converge(distance: np.ndarray, record_every: int, threshold: float) -> int | None:
    """Steps until the distance stays below ``threshold`` to the end of the record (None
    if the last recorded distance is not below it)."""
    above = np.flatnonzero(np.asarray(distance) >= threshold)
    if above.size == 0:
        return record_every
    if above[-1] == len(distance) - 1:
        return None
    return int(above[-1] + 2) * record_every


@dataclass(frozen=True)
class LearningRun:
    """One seeded WoLF-PHC run on a restricted game.

    Attributes:
        record: ``(rows, 2, max |A_i|)`` explicit policies every ``record_every`` steps.
        distance: distance of the joint policy from the restricted equilibrium set, per row.
        record_every: steps between rows.
        equilibrium: the exact restricted equilibrium the run is measured against.
    """

    record: np.ndarray
    distance: np.ndarray
    record_every: int
    equilibrium: RestrictedEquilibrium

    def converged_at(self, threshold: float) -> int | None:
        return steps_to_converge(self.distance, self.record_every, threshold)


def learning_run(game: MatrixGame, restrictions: Sequence[Restriction | None],
                 rates: tuple[Hyperbolic, Hyperbolic], steps: int, seed: int,
                 record_every: int = 1000, progress: bool = False) -> LearningRun:
    """WoLF-PHC on both seats of a zero-sum game, one seat possibly restricted."""
    if steps < record_every or record_every < 1:
        raise ValueError(f"need steps >= record_every >= 1, got {steps} and {record_every}")
    equilibrium = solve_zero_sum(game, restrictions)
    learners = learners_for(game, restrictions, rates)
    record = play_repeated(game, learners, steps, np.random.default_rng(seed),
                           record_every=record_every, progress=progress)
    distance = equilibrium.distance([record[:, i, : game.n_actions(i)] for i in range(2)])
    return LearningRun(record, distance, record_every, equilibrium)


@dataclass(frozen=True)
class Convergence:
    """Steps to converge, restricted against unrestricted play, over seeds.

    Attributes:
        restricted: steps per seed (None: not converged within the run).
        unrestricted: the same with neither player restricted.
        threshold: the distance the joint policy must stay below.
        steps: length of each run.
    """

    restricted: tuple[int | None, ...]
    unrestricted: tuple[int | None, ...]
    threshold: float
    steps: int


def compare_convergence(game: MatrixGame, restrictions: Sequence[Restriction | None],
                        rates: tuple[Hyperbolic, Hyperbolic], steps: int,
                        seeds: Sequence[int], threshold: float, record_every: int = 1000,
                        progress: bool = False) -> Convergence:
    """The thesis's remark that restricted play converges faster, measured per seed."""
    def runs(rs: Sequence[Restriction | None]) -> tuple[int | None, ...]:
        return tuple(learning_run(game, rs, rates, steps, s, record_every,
                                  progress).converged_at(threshold) for s in seeds)

    return Convergence(runs(restrictions), runs([None] * game.n_players), threshold, steps)
