"""Means with 95% intervals and one-sided Welch tests, for claims stated beside measurements.

A group of independent runs is summarised over its runs (each run's evaluation is one
value), as the thesis averages over ten or thirty runs. A group of a single run can only be
judged on its own trials, which ignores run-to-run variance: the report says which level a
test used.

A claim that two values are equal is not supported by a test that fails to find a
difference: it is "inconclusive" unless an equivalence test (two one-sided tests, TOST,
within a stated margin) supports it. Two values measured on the same runs (a learning
curve's first and last blocks) are paired: the test is on each run's difference
(:func:`paired_claim`), not on two samples taken as independent.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

LEVEL = 0.05


@dataclass(frozen=True)
class Sample:
    """Summary statistics of one sample: its mean, standard deviation (ddof 1) and size,
    and what its units are ("runs" or "trials")."""

    mean: float
    sd: float
    n: int
    unit: str = "runs"

    @property
    def half_width(self) -> float:
        """Half-width of the 95% Student-t interval of the mean (nan for one value)."""
        if self.n < 2:
            return math.nan
        return float(stats.t.ppf(0.975, self.n - 1) * self.sd / math.sqrt(self.n))

    def __str__(self) -> str:
        if self.unit == "exact":
            return f"{self.mean:g}"
        if self.n < 2:
            return f"{self.mean:.4f} (n=1 {self.unit[:-1]})"
        return f"{self.mean:.4f} ± {self.half_width:.4f} (n={self.n} {self.unit})"


def sample(values: Sequence[float], unit: str = "runs") -> Sample:
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        raise ValueError("no values to summarise")
    sd = float(values.std(ddof=1)) if values.size > 1 else 0.0
    return Sample(float(values.mean()), sd, int(values.size), unit)


def group(evaluations: Sequence[tuple[float, float, int]]) -> Sample:
    """Runs' evaluations ``(mean, sd, trials)``: over runs when there are two or more,
    else the single run's own trials."""
    if not evaluations:
        raise ValueError("no evaluations to summarise")
    if len(evaluations) >= 2:
        return sample([mean for mean, _, _ in evaluations], "runs")
    mean, sd, n = evaluations[0]
    return Sample(float(mean), float(sd), int(n), "trials")


@dataclass(frozen=True)
class Claim:
    """A claim of the thesis, what was measured, and whether it holds at 95% confidence.

    ``relation`` is ``>`` or ``<`` (one-sided Welch test of left against right) or ``~``
    (equal: holds only when an equivalence test within ``margin`` supports it; a two-sided
    test that finds no difference leaves it inconclusive). ``test`` names the test behind
    ``p_value``; ``equivalence_p`` is the TOST p-value (nan without a margin).
    """

    section: str
    statement: str
    thesis: str
    left_label: str
    left: Sample
    relation: str
    right_label: str
    right: Sample
    p_value: float
    margin: float | None = None
    equivalence_p: float = math.nan
    opposite_p: float = math.nan
    test: str = "Welch"

    @property
    def verdict(self) -> str:
        if math.isnan(self.p_value):
            return "untestable (too few samples)"
        if self.relation == "~":
            if self.p_value < LEVEL:
                return "does not hold (significant difference)"
            if self.margin is None:
                return "inconclusive (no significant difference; no equivalence test)"
            if self.equivalence_p < LEVEL:
                return f"holds (equivalent within ±{self.margin:g}, TOST)"
            return (f"inconclusive (no significant difference, nor equivalence within "
                    f"±{self.margin:g})")
        if self.p_value < LEVEL:
            return "holds"
        if self.opposite_p < LEVEL:
            return "reversed (significant the other way)"
        wrong = (self.left.mean < self.right.mean if self.relation == ">"
                 else self.left.mean > self.right.mean)
        return "not significant, in the wrong direction" if wrong else "not significant"


def welch(left: Sample, right: Sample, relation: str) -> float:
    """p-value of Welch's t-test of ``left relation right`` (``>``, ``<``, or ``~``)."""
    if left.n < 2 or right.n < 2 or (left.sd == 0 and right.sd == 0):
        if left.n >= 2 and right.n >= 2 and left.mean != right.mean:
            holds = {">": left.mean > right.mean, "<": left.mean < right.mean, "~": False}
            return 0.0 if holds[relation] else 1.0
        return math.nan
    alternative = {">": "greater", "<": "less", "~": "two-sided"}[relation]
    result = stats.ttest_ind_from_stats(left.mean, left.sd, left.n, right.mean, right.sd,
                                        right.n, equal_var=False, alternative=alternative)
    return float(result.pvalue)


def tost(left: Sample, right: Sample, margin: float) -> float:
    """p-value of Welch's two one-sided tests that ``|left - right| < margin``."""
    if left.n < 2 or right.n < 2:
        return math.nan
    lower = welch(Sample(left.mean + margin, left.sd, left.n), right, ">")
    upper = welch(Sample(left.mean - margin, left.sd, left.n), right, "<")
    return max(lower, upper)


def _opposite(relation: str) -> str:
    return {">": "<", "<": ">"}.get(relation, relation)


def claim(section: str, statement: str, thesis: str, left_label: str, left: Sample,
          relation: str, right_label: str, right: Sample, margin: float | None = None
          ) -> Claim:
    """A claim judged by Welch's test of two independent samples (TOST within ``margin``
    for ``~``)."""
    equivalence = tost(left, right, margin) if relation == "~" and margin else math.nan
    opposite = welch(left, right, _opposite(relation)) if relation != "~" else math.nan
    return Claim(section, statement, thesis, left_label, left, relation, right_label, right,
                 welch(left, right, relation), margin, equivalence, opposite)


def paired_claim(section: str, statement: str, thesis: str, left_label: str,
                 left: Sequence[float], relation: str, right_label: str,
                 right: Sequence[float], margin: float | None = None) -> Claim:
    """A claim about two values measured on the same runs (``left[i]``, ``right[i]``: run
    ``i``): a one-sample t-test of the per-run differences (TOST for ``~``), so points of
    one run are not counted as independent."""
    left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
    if left.shape != right.shape:
        raise ValueError("a paired claim needs one value of each side per run")
    differences = sample(left - right)
    zero = constant(0.0)
    equivalence = tost(differences, zero, margin) if relation == "~" and margin else math.nan
    opposite = welch(differences, zero, _opposite(relation)) if relation != "~" else math.nan
    return Claim(section, statement, thesis, left_label, sample(left), relation, right_label,
                 sample(right), welch(differences, zero, relation), margin, equivalence,
                 opposite, "paired t")


def constant(value: float) -> Sample:
    """A known value (zero, say) as a sample with no spread, for claims against it."""
    return Sample(float(value), 0.0, 10**9, "exact")
