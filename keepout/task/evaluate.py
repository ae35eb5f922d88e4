"""Evaluation: the attacker's expected discounted reward of a pairing, with a 95% interval."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from keepout.learning.policy import Learner as Player
from keepout.task.rules import Outcome
from keepout.task.trial import KeepoutMatch, TrialResult

Z95 = 1.959963984540054


@dataclass(frozen=True)
class Estimate:
    """A sample mean with its normal-approximation 95% confidence half-width."""

    mean: float
    half_width: float
    n: int

    @classmethod
    def of(cls, values: Sequence[float]) -> Estimate:
        values = np.asarray(values, dtype=float)
        if values.size == 0:
            raise ValueError("cannot estimate a mean from no values")
        sd = float(values.std(ddof=1)) if values.size > 1 else 0.0
        return cls(float(values.mean()), Z95 * sd / math.sqrt(values.size), int(values.size))

    def __str__(self) -> str:
        return f"{self.mean:.4f} ± {self.half_width:.4f} (95% CI, n={self.n})"


@dataclass(frozen=True)
class Evaluation:
    results: tuple[TrialResult, ...]

    @property
    def value(self) -> Estimate:
        """The attacker's expected discounted reward."""
        return Estimate.of([r.attacker_return for r in self.results])

    @property
    def success(self) -> Estimate:
        """The attacker's success rate."""
        return Estimate.of([r.outcome is Outcome.SCORED for r in self.results])

    def fraction(self, outcome: Outcome) -> float:
        return sum(r.outcome is outcome for r in self.results) / len(self.results)


def evaluate(
    match: KeepoutMatch,
    players: dict[str, Player],
    trials: int,
    seed: int,
    progress: Callable[[TrialResult], None] | None = None,
) -> Evaluation:
    """Play ``trials`` trials (trial ``k`` seeded by ``[seed, k]``); players keep learning
    only if they are learners, so pass frozen policies to measure a fixed pairing."""
    if trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    results = []
    for k in range(trials):
        result = match.run_trial(players, [seed, k])
        results.append(result)
        if progress is not None:
            progress(result)
    return Evaluation(tuple(results))
