"""Gibbs (softmax) policies over sparse features, and the agent interface learners share.

Features of one decision are an integer array ``(n_actions, n_active)``: row ``a`` lists the
table indices switched on for the state-action pair ``(s, a)`` (what :class:`TileCoder`
returns for the points of every action). A repeated index counts twice, as in a count
vector ``phi_sa``. The Gibbs policy is ``pi(s, a) ∝ exp(theta · phi_sa)`` (§6.2.1).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np


def as_features(features: np.ndarray) -> np.ndarray:
    """Validate and convert one decision's features to an ``intp`` array (n_actions, n_active)."""
    f = np.asarray(features)
    if f.ndim != 2 or f.shape[0] < 1 or f.shape[1] < 1:
        raise ValueError(f"features must be (n_actions, n_active) indices, got shape {f.shape}")
    if f.dtype.kind not in "iu":
        raise ValueError("features must be integer table indices")
    return f.astype(np.intp, copy=False)


def softmax(logits: np.ndarray) -> np.ndarray:
    """Numerically stable softmax of a 1-D array."""
    z = np.exp(logits - logits.max())
    return z / z.sum()


def entropy(probabilities: np.ndarray) -> float:
    """Shannon entropy in nats (log(n) for the uniform policy over n actions)."""
    p = probabilities[probabilities > 0]
    return float(-(p * np.log(p)).sum())


def sample_epsilon_greedy(probabilities: np.ndarray, epsilon: float,
                          rng: np.random.Generator) -> tuple[int, bool]:
    """With probability epsilon a uniform action, else a draw from ``probabilities`` (§6.4.1).

    Returns ``(action, explored)``. Exactly two uniform draws per call, so runs with the same
    generator are reproducible whatever branch is taken.
    """
    u_explore, u_pick = rng.random(2)
    n = probabilities.shape[0]
    if u_explore < epsilon:
        return min(int(u_pick * n), n - 1), True
    action = int(np.searchsorted(np.cumsum(probabilities), u_pick * probabilities.sum(),
                                 side="right"))
    return min(action, n - 1), False


@dataclass(frozen=True)
class Decision:
    """What an agent chose at one decision, for logging.

    Attributes:
        action: index of the chosen action (row of the features).
        probabilities: the policy pi(s, ·) before exploration.
        entropy: entropy of ``probabilities`` in nats.
        explored: True when the epsilon branch picked the action uniformly.
    """

    action: int
    probabilities: np.ndarray
    entropy: float
    explored: bool


class Agent(Protocol):
    """The per-episode interface every policy and learner here offers.

    A trial: ``begin_episode()``; then at each decision ``act(features, rng)``; after the
    action has run for a while, one or more ``observe(reward, dt)`` calls (say one per
    control frame), the last of a trial with ``done=True``.
    """

    def begin_episode(self) -> None: ...

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int: ...

    def observe(self, reward: float, dt: float, done: bool = False) -> None: ...


class GibbsPolicy:
    """A frozen Gibbs policy: the actor of a trained learner, which no longer learns.

    Offers the :class:`Agent` interface (``observe`` does nothing), so a trainer can put a
    frozen policy wherever a learner goes — e.g. opposite a challenger.
    """

    def __init__(self, theta: np.ndarray, epsilon: float = 0.0) -> None:
        self.theta = np.array(theta, dtype=np.float64)
        self.theta.flags.writeable = False
        self.epsilon = float(epsilon)
        self.last_decision: Decision | None = None

    def probabilities(self, features: np.ndarray) -> np.ndarray:
        """pi(s, ·) for one decision's features."""
        f = as_features(features)
        return softmax(self.theta[f].sum(axis=1))

    def begin_episode(self) -> None:
        self.last_decision = None

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        pi = self.probabilities(features)
        action, explored = sample_epsilon_greedy(pi, self.epsilon, rng)
        self.last_decision = Decision(action, pi, entropy(pi), explored)
        return action

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """A frozen policy ignores rewards."""


class UniformPolicy:
    """The random policy R (§6.3): every action equally likely, nothing learnt."""

    def __init__(self) -> None:
        self.last_decision: Decision | None = None

    def begin_episode(self) -> None:
        self.last_decision = None

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        n = as_features(features).shape[0]
        action = int(rng.integers(n))
        pi = np.full(n, 1.0 / n)
        self.last_decision = Decision(action, pi, float(np.log(n)), False)
        return action

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """The random policy ignores rewards."""
