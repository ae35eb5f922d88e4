"""The expected success rate (ESR) of playbook adaptation on a success table (§7.3.2).

Following the thesis, the outcome of each trial is drawn from a table of play-v.-defence
success rates (Table 7.8, or one we measure) rather than played out. Each of ``runs``
independent runs starts from equal weights and plays ``trials`` trials; the ESR at trial t
is the success rate the team expects from its selection probabilities at t,
``sum_p Pr_t(p) rate(p)``, averaged over runs (an exact expectation given the weights, so
with less noise than averaging the drawn outcomes). Bounds: selecting uniformly at random,
and always running the best play.

Rules compared: the normalized rule of §7.3.2 (a miss is a failure), the competition rule
of §7.3.1 (a miss scored as ``miss`` -- completed by default: the thesis blames "the
strength of the reinforcement for a completed play" for its imperfection, so in its trials
a play that ended without a goal counted as completed), and, beyond the thesis, WoLF-PHC
over the plays (:class:`WoLFPlays`): a hill-climbing selection policy that learns fast
(``delta_l``) while it does worse than its own average policy and slowly (``delta_w``) while
it does better -- the same rule as :class:`keepout.learning.phc.PolicyHillClimber` in one
state with no discount, vectorised over runs.

A rate table may vary over trials ((trials, plays) instead of (plays,)): a defence that
switches half-way is the case adaptation exists for.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from keepout.soccer.play import Result
from keepout.soccer.playbook import (
    DEFAULT_MIN_WEIGHT,
    RESULTS,
    AdaptationRule,
    draw,
    selection_probabilities,
    update_weights,
)

Z95 = 1.959963984540054


@dataclass(frozen=True)
class SuccessTable:
    """Success rates (fractions) of plays (rows) against defences (columns)."""

    plays: tuple[str, ...]
    defences: tuple[str, ...]
    rates: np.ndarray
    source: str

    def __post_init__(self) -> None:
        rates = np.array(self.rates, dtype=float)
        if rates.shape != (len(self.plays), len(self.defences)) or rates.ndim != 2:
            raise ValueError(f"{self.source}: rates of shape {rates.shape} for "
                             f"{len(self.plays)} plays and {len(self.defences)} defences")
        if len(self.plays) < 2 or not self.defences:
            raise ValueError(f"{self.source}: need at least two plays and one defence")
        if not np.all(np.isfinite(rates)) or np.any((rates < 0) | (rates > 1)):
            raise ValueError(f"{self.source}: success rates must lie in [0, 1]")
        rates.setflags(write=False)
        object.__setattr__(self, "rates", rates)

    def against(self, defence: str) -> np.ndarray:
        """The plays' success rates against one defence."""
        if defence not in self.defences:
            raise ValueError(f"{self.source}: no defence {defence!r} "
                             f"(has {', '.join(self.defences)})")
        return self.rates[:, self.defences.index(defence)]


#: Table 7.8: 750 trials per pairing in UberSim.
THESIS_TABLE_7_8 = SuccessTable(
    plays=("Shoot 1", "Shoot 2", "Screen 1", "Screen 2"),
    defences=("block", "active_def", "brick"),
    rates=np.array([[0.723, 0.497, 0.995],
                    [0.667, 0.573, 0.431],
                    [0.408, 0.590, 0.924],
                    [0.492, 0.660, 0.720]]),
    source="thesis Table 7.8",
)


def load_table(path: str | os.PathLike) -> SuccessTable:
    """A CSV with a header ``play,<defence>,...`` and one row a play; rates as fractions
    (0.723) or percentages (72.3%)."""
    path = Path(path)
    try:
        rows = list(csv.reader(path.read_text().splitlines()))
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise ValueError(f"{path}: cannot read the success table ({error})") from None
    rows = [row for row in rows if any(cell.strip() for cell in row)]
    if len(rows) < 3 or len(rows[0]) < 2:
        raise ValueError(f"{path}: expected a header 'play,<defence>,...' and a row per play")
    header = [cell.strip() for cell in rows[0]]
    rates = []
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{number}: expected {len(header)} cells, got {len(row)}")
        try:
            rates.append([float(c.strip().rstrip("%")) / (100.0 if c.strip().endswith("%")
                                                          else 1.0) for c in row[1:]])
        except ValueError:
            raise ValueError(f"{path}:{number}: success rates must be numbers") from None
    return SuccessTable(tuple(row[0].strip() for row in rows[1:]), tuple(header[1:]),
                        np.array(rates), str(path))


@dataclass(frozen=True)
class AdaptationCurves:
    """ESR and mean selection probabilities per trial, averaged over runs.

    Attributes:
        esr: (trials,) mean expected success rate at each trial.
        esr_half_width: (trials,) 95% half-width of that mean over runs.
        probabilities: (trials, plays) mean selection probability of each play.
        random_bound: (trials,) ESR of uniform selection.
        best_bound: (trials,) ESR of always running the best play.
        runs: runs averaged.
    """

    esr: np.ndarray
    esr_half_width: np.ndarray
    probabilities: np.ndarray
    random_bound: np.ndarray
    best_bound: np.ndarray
    runs: int


def _schedule(rates: np.ndarray, trials: int) -> np.ndarray:
    rates = np.asarray(rates, dtype=float)
    if rates.ndim == 1:
        rates = np.broadcast_to(rates, (trials, rates.shape[0]))
    if rates.shape[0] != trials or rates.shape[1] < 2:
        raise ValueError(f"rates must be (plays,) or ({trials}, plays), got {rates.shape}")
    if not np.all((rates >= 0) & (rates <= 1)):
        raise ValueError("success rates must lie in [0, 1]")
    return rates


def _check_size(trials: int, runs: int) -> None:
    if trials < 1 or runs < 2:
        raise ValueError(f"need trials >= 1 and runs >= 2, got {trials} and {runs}")


def _curves(esr: np.ndarray, probabilities: np.ndarray, rates: np.ndarray) -> AdaptationCurves:
    runs = esr.shape[1]
    return AdaptationCurves(
        esr=esr.mean(axis=1), esr_half_width=Z95 * esr.std(axis=1, ddof=1) / np.sqrt(runs),
        probabilities=probabilities, random_bound=rates.mean(axis=1),
        best_bound=rates.max(axis=1), runs=runs)


def simulate_rule(rates: np.ndarray, rule: AdaptationRule, rng: np.random.Generator, *,
                  trials: int = 100, runs: int = 50_000, miss: Result = Result.FAILED,
                  min_weight: float = DEFAULT_MIN_WEIGHT) -> AdaptationCurves:
    """ESR of a weight rule: ``runs`` runs of ``trials`` trials from equal weights; a goal is
    ``succeeded``, a miss is ``miss``."""
    _check_size(trials, runs)
    rates = _schedule(rates, trials)
    k = rates.shape[1]
    weights = np.ones((runs, k))
    rows = np.arange(runs)
    success_code, miss_code = RESULTS.index(Result.SUCCEEDED), RESULTS.index(miss)
    esr = np.empty((trials, runs))
    mean_probabilities = np.empty((trials, k))
    for t in range(trials):
        probabilities = selection_probabilities(weights)
        esr[t] = probabilities @ rates[t]
        mean_probabilities[t] = probabilities.mean(axis=0)
        played = draw(probabilities, rng)
        scored = rng.random(runs) < rates[t, played]
        result = np.where(scored, success_code, miss_code)
        weights = update_weights(weights, played, probabilities[rows, played], result, rule,
                                 min_weight)
    return _curves(esr, mean_probabilities, rates)


@dataclass(frozen=True)
class WoLFPlays:
    """WoLF-PHC over plays (Table 4.2 in one state, gamma = 0): Q learns each play's success
    rate at ``alpha``; the policy climbs towards the best-valued play by ``delta_w`` when
    winning (its expected value beats the average policy's), ``delta_l`` when losing;
    ``epsilon``: every play at least epsilon / k likely; ``q_init``: 1 is optimistic."""

    alpha: float = 0.2
    delta_w: float = 0.05
    delta_l: float = 0.2
    epsilon: float = 0.05
    q_init: float = 1.0

    def __post_init__(self) -> None:
        for name in ("alpha", "delta_w", "delta_l", "epsilon"):
            value = getattr(self, name)
            if not 0 < value <= 1:
                raise ValueError(f"WoLFPlays.{name} must lie in (0, 1], got {value}")


@dataclass
class WoLFState:
    """Batched WoLF-PHC tables, (runs, plays) each, and the per-run update count."""

    q: np.ndarray
    pi: np.ndarray
    pi_bar: np.ndarray
    count: np.ndarray

    @classmethod
    def start(cls, runs: int, plays: int, config: WoLFPlays) -> WoLFState:
        return cls(np.full((runs, plays), config.q_init), np.full((runs, plays), 1 / plays),
                   np.full((runs, plays), 1 / plays), np.zeros(runs))


def wolf_behaviour(pi: np.ndarray, epsilon: float) -> np.ndarray:
    """Row-wise epsilon-projection: the least uniform mass lifting every play to eps / k."""
    k = pi.shape[-1]
    low = pi.min(axis=-1, keepdims=True)
    eta = np.where(low < epsilon / k, (epsilon / k - low) / (1.0 / k - low + 1e-300), 0.0)
    return (1.0 - eta) * pi + eta / k


def wolf_step(state: WoLFState, played: np.ndarray, reward: np.ndarray,
              config: WoLFPlays) -> None:
    """One WoLF-PHC update per run, in place (the order of ``PolicyHillClimber.learn``)."""
    rows = np.arange(state.q.shape[0])
    k = state.q.shape[1]
    state.q[rows, played] += config.alpha * (reward - state.q[rows, played])
    state.count += 1
    state.pi_bar += (state.pi - state.pi_bar) / state.count[:, None]
    winning = np.sum(state.pi * state.q, axis=1) > np.sum(state.pi_bar * state.q, axis=1)
    delta = np.where(winning, config.delta_w, config.delta_l)
    greedy = np.argmax(state.q, axis=1)
    moves = np.minimum(state.pi, delta[:, None] / (k - 1))
    moves[rows, greedy] = 0.0
    state.pi -= moves
    state.pi[rows, greedy] += moves.sum(axis=1)


def simulate_wolf(rates: np.ndarray, config: WoLFPlays, rng: np.random.Generator, *,
                  trials: int = 100, runs: int = 50_000) -> AdaptationCurves:
    """ESR of WoLF-PHC over the plays (reward 1 for a goal, 0 for a miss)."""
    _check_size(trials, runs)
    rates = _schedule(rates, trials)
    k = rates.shape[1]
    state = WoLFState.start(runs, k, config)
    esr = np.empty((trials, runs))
    mean_probabilities = np.empty((trials, k))
    for t in range(trials):
        behaviour = wolf_behaviour(state.pi, config.epsilon)
        esr[t] = behaviour @ rates[t]
        mean_probabilities[t] = behaviour.mean(axis=0)
        played = draw(behaviour, rng)
        reward = (rng.random(runs) < rates[t, played]).astype(float)
        wolf_step(state, played, reward, config)
    return _curves(esr, mean_probabilities, rates)
