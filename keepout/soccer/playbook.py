"""Playbooks (§7.2.4) and the adaptation of their weights (§7.3).

Selection: among the plays applicable now, ``Pr(p | w) = w_p / sum w``. After a play ends
with result ``o`` its weight becomes ``W(w, p, o)``:

* the competition rule (§7.3.1): ``w_p`` times 4, 4/3, 3/4 or 1/4 for succeeded,
  completed, aborted, failed;
* the normalized rule (§7.3.2): ``2 w_p / Pr(p | w)`` on success, ``w_p Pr(p | w) / 2`` on
  failure, with ``Pr`` the probability the play was selected with. The thesis defines it
  only for the two outcomes of its evaluation; keepout leaves the weight unchanged on
  completed and aborted.

Both rules are scale-free (multiplying every weight by a constant changes no probability,
now or later), so after each update the weights are divided by their largest and floored at
``min_weight``: they stay in ``[min_weight, 1]``, never overflow, and no play's probability
vanishes. The update is written once, over a leading batch axis, so that a single playbook
and 50,000 simulated runs (:mod:`keepout.soccer.adaptation`) share it.

A playbook on disk is a folder of ``*.play`` files, read in name order, with an optional
``weights.json`` beside them (written atomically).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from keepout.atomic import write_json_atomic
from keepout.soccer.play import Play, Result
from keepout.soccer.play_language import load_play
from keepout.soccer.predicates import applicable
from keepout.soccer.view import TeamView

#: Result codes of the vectorised rules: the index of a result in this tuple.
RESULTS = (Result.SUCCEEDED, Result.COMPLETED, Result.ABORTED, Result.FAILED)
WEIGHTS_FILE = "weights.json"
WEIGHTS_FORMAT = "keepout.playbook-weights"
DEFAULT_MIN_WEIGHT = 1e-6


class AdaptationRule(Protocol):
    """A rule W(w, p, o) as the factor it multiplies w_p by."""

    def multiplier(self, probability: np.ndarray, result: np.ndarray) -> np.ndarray:
        """Factor for plays selected with ``probability`` that ended with ``result`` codes
        (indices into :data:`RESULTS`); arrays of one shape."""
        ...


@dataclass(frozen=True)
class CompetitionRule:
    """§7.3.1's multiplicative rule, with the RoboCup 2002 factors as defaults."""

    succeeded: float = 4.0
    completed: float = 4.0 / 3.0
    aborted: float = 3.0 / 4.0
    failed: float = 1.0 / 4.0

    def __post_init__(self) -> None:
        factors = (self.succeeded, self.completed, self.aborted, self.failed)
        if not all(np.isfinite(f) and f > 0 for f in factors):
            raise ValueError(f"CompetitionRule factors must be finite and > 0, got {factors}")

    def multiplier(self, probability: np.ndarray, result: np.ndarray) -> np.ndarray:
        factors = np.array([self.succeeded, self.completed, self.aborted, self.failed])
        return factors[np.asarray(result)]


@dataclass(frozen=True)
class NormalizedRule:
    """§7.3.2's rule: success multiplies by ``2 / Pr``, failure by ``Pr / 2``."""

    def multiplier(self, probability: np.ndarray, result: np.ndarray) -> np.ndarray:
        probability = np.asarray(probability, dtype=float)
        result = np.asarray(result)
        out = np.ones_like(probability)
        success = result == RESULTS.index(Result.SUCCEEDED)
        failure = result == RESULTS.index(Result.FAILED)
        out[success] = 2.0 / probability[success]
        out[failure] = probability[failure] / 2.0
        return out


def selection_probabilities(weights: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """``Pr(p | w)`` over the last axis, zero where ``mask`` (applicable plays) is False."""
    weights = np.asarray(weights, dtype=float)
    masked = weights if mask is None else np.where(mask, weights, 0.0)
    total = masked.sum(axis=-1, keepdims=True)
    if np.any(total <= 0):
        raise ValueError("no applicable play has a positive weight")
    return masked / total


def draw(probabilities: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """One index per row of ``probabilities`` (inverse CDF of one uniform each)."""
    cdf = np.cumsum(probabilities, axis=-1)
    u = rng.random(cdf.shape[:-1] + (1,)) * cdf[..., -1:]
    index = np.sum(cdf <= u, axis=-1)
    return np.minimum(index, probabilities.shape[-1] - 1)


def update_weights(weights: np.ndarray, played: np.ndarray, probability: np.ndarray,
                   result: np.ndarray, rule: AdaptationRule,
                   min_weight: float = DEFAULT_MIN_WEIGHT) -> np.ndarray:
    """New weights after each row's ``played`` play ended with ``result`` (codes), having
    been selected with ``probability``; rescaled to a largest weight of 1, floored at
    ``min_weight``. Shapes: weights (..., k), the rest (...)."""
    weights = np.asarray(weights, dtype=float)
    flat = weights.reshape(-1, weights.shape[-1]).copy()
    rows = np.arange(flat.shape[0])
    played = np.asarray(played).reshape(-1)
    factor = rule.multiplier(np.asarray(probability, dtype=float).reshape(-1),
                             np.asarray(result).reshape(-1))
    flat[rows, played] *= factor
    flat /= flat.max(axis=1, keepdims=True)
    np.maximum(flat, min_weight, out=flat)
    return flat.reshape(weights.shape)


def _check_weights(weights: np.ndarray, count: int, where: str) -> np.ndarray:
    weights = np.array(weights, dtype=float)
    if weights.shape != (count,):
        raise ValueError(f"{where}: expected {count} weights, got shape {weights.shape}")
    if not np.all(np.isfinite(weights)) or np.any(weights <= 0):
        raise ValueError(f"{where}: weights must be finite and > 0")
    return weights


@dataclass(frozen=True, eq=False)
class Playbook:
    """Plays with their weights; adapting returns a new playbook."""

    plays: tuple[Play, ...]
    weights: np.ndarray
    min_weight: float = DEFAULT_MIN_WEIGHT

    def __post_init__(self) -> None:
        names = [play.name for play in self.plays]
        if not names:
            raise ValueError("a playbook needs at least one play")
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ValueError(f"plays named more than once in the playbook: {repeated}")
        if not 0 < self.min_weight <= 1:
            raise ValueError(f"min_weight must lie in (0, 1], got {self.min_weight}")
        weights = _check_weights(self.weights, len(names), "Playbook")
        weights = np.maximum(weights / weights.max(), self.min_weight)
        weights.setflags(write=False)
        object.__setattr__(self, "weights", weights)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(play.name for play in self.plays)

    def applicable_mask(self, view: TeamView) -> np.ndarray:
        return np.array([applicable(play, view) for play in self.plays])

    def probabilities(self, mask: np.ndarray) -> np.ndarray:
        """``Pr(p | w)`` for every play, zero for those not applicable."""
        if not np.any(mask):
            raise ValueError("no play in the playbook is applicable")
        return selection_probabilities(self.weights, mask)

    def select(self, view: TeamView, rng: np.random.Generator) -> tuple[int, float]:
        """The index of the play to run and the probability it was selected with."""
        probabilities = self.probabilities(self.applicable_mask(view))
        index = int(draw(probabilities, rng))
        return index, float(probabilities[index])

    def adapted(self, index: int, probability: float, result: Result,
                rule: AdaptationRule) -> Playbook:
        """The playbook after play ``index``, selected with ``probability``, ended so."""
        weights = update_weights(self.weights, np.array(index), np.array(probability),
                                 np.array(RESULTS.index(result)), rule, self.min_weight)
        return Playbook(self.plays, weights, self.min_weight)

    def save_weights(self, path: str | os.PathLike) -> Path:
        """Write the weights by play name, atomically."""
        return write_json_atomic(path, {
            "format": WEIGHTS_FORMAT,
            "weights": {name: float(w) for name, w in zip(self.names, self.weights,
                                                          strict=True)}})


def load_weights(path: str | os.PathLike, names: Sequence[str]) -> np.ndarray:
    """Weights for ``names`` from a weights file; a name the file lacks gets weight 1."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"{path}: cannot read playbook weights ({error})") from None
    if not isinstance(data, dict) or data.get("format") != WEIGHTS_FORMAT \
            or not isinstance(data.get("weights"), dict):
        raise ValueError(f"{path}: not a {WEIGHTS_FORMAT} file")
    stored = data["weights"]
    unknown = sorted(set(stored) - set(names))
    if unknown:
        raise ValueError(f"{path}: weights for plays not in the playbook: {unknown}")
    try:
        values = [float(stored.get(name, 1.0)) for name in names]
    except (TypeError, ValueError):
        raise ValueError(f"{path}: weights must be numbers") from None
    return _check_weights(np.array(values), len(names), str(path))


def load_playbook(folder: str | os.PathLike, min_weight: float = DEFAULT_MIN_WEIGHT) -> Playbook:
    """Every ``*.play`` in ``folder`` (name order), with ``weights.json`` if present."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"{folder}: a playbook is a folder of .play files")
    paths = sorted(folder.glob("*.play"))
    if not paths:
        raise ValueError(f"{folder}: no .play files")
    plays = tuple(load_play(path) for path in paths)
    weights_path = folder / WEIGHTS_FILE
    names = [play.name for play in plays]
    weights = (load_weights(weights_path, names) if weights_path.exists()
               else np.ones(len(plays)))
    return Playbook(plays, weights, min_weight)
