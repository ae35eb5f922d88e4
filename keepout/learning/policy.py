"""Gibbs (softmax) policies over sparse features, and the interface learners share
(:class:`Learner`).

Features of one decision are an integer array ``(n_actions, n_active)``: row ``a`` lists the
table indices switched on for the state-action pair ``(s, a)`` (what :class:`TileCoder`
returns for the points of every action). A repeated index counts twice, as in a count
vector ``phi_sa``. The Gibbs policy is ``pi(s, a) ∝ exp(theta · phi_sa)`` (§6.2.1).

Acting runs once per decision of every robot, so :func:`gibbs` is compiled with numba;
:func:`softmax` is compiled too (GraWoLF's kernels call it); the numpy entropy :func:`gibbs`
agrees with to round-off is the tests' (``tests/oracles/policy.py``).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from itertools import accumulate
from typing import NamedTuple, Protocol

import numba
import numpy as np

_INTP = np.dtype(np.intp)


def as_features(features: np.ndarray) -> np.ndarray:
    """Validate and convert one decision's features to an ``intp`` array (n_actions, n_active).

    Checks only what is cheap (type, shape, dtype): this runs at every decision, and the
    compiled consumers check the index range themselves as they read.
    """
    f = features if type(features) is np.ndarray else np.asarray(features)
    if f.ndim != 2 or f.shape[0] < 1 or f.shape[1] < 1:
        raise ValueError(f"features must be (n_actions, n_active) indices, got shape {f.shape}")
    if f.dtype != _INTP:
        if f.dtype.kind not in "iu":
            raise ValueError("features must be integer table indices")
        f = f.astype(np.intp)
    return f


@numba.njit(cache=True)
def softmax(logits: np.ndarray) -> np.ndarray:
    """Numerically stable softmax of a 1-D float array (compiled: the learners' kernels call it)."""
    z = np.exp(logits - logits.max())
    return z / z.sum()


@numba.njit(cache=True)
def gibbs(theta: np.ndarray, features: np.ndarray) -> tuple[np.ndarray, float]:
    """``softmax(theta[features].sum(axis=1))`` and its entropy (nats), in one compiled call.

    Equal to the numpy forms up to round-off (sums run in order; numpy's exp and log may
    differ in the last bit). Raises ``IndexError`` for an index outside ``theta``: numba
    itself checks none.
    """
    n_actions, n_active = features.shape
    logits = np.zeros(n_actions)
    for a in range(n_actions):
        for j in range(n_active):
            i = features[a, j]
            if i < 0 or i >= theta.size:
                raise IndexError("feature index outside the parameter table")
            logits[a] += theta[i]
    pi = np.exp(logits - logits.max())
    pi /= pi.sum()
    h = 0.0
    for p in pi:
        if p > 0.0:
            h -= p * math.log(p)
    return pi, h


def sample_epsilon_greedy(probabilities: np.ndarray, epsilon: float,
                          rng: np.random.Generator) -> tuple[int, bool]:
    """With probability epsilon a uniform action, else a draw from ``probabilities`` (§6.4.1).

    Returns ``(action, explored)``. Exactly two uniform draws per call (the same two as
    ``rng.random(2)``), so runs with the same generator are reproducible whatever branch is
    taken. The draw is the first action whose running total of probability exceeds ``u``
    times the whole total: ``searchsorted(cumsum(p), u * cumsum(p)[-1], side="right")``, on
    a Python list, which for a handful of actions is several times cheaper than numpy.
    """
    u_explore, u_pick = rng.random(), rng.random()
    n = probabilities.shape[0]
    if u_explore < epsilon:
        return min(int(u_pick * n), n - 1), True
    cumulative = list(accumulate(probabilities.tolist()))
    return min(bisect_right(cumulative, u_pick * cumulative[-1]), n - 1), False


class Decision(NamedTuple):
    """What an agent chose at one decision, for logging (a named tuple: one is made at every
    decision, and a frozen dataclass takes twice as long to build).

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


class Learner(Protocol):
    """The per-episode interface every policy and learner here offers (the robot's control
    loop is :class:`keepout.control.agent.RobotController`).

    A trial: ``begin_episode()``; then at each decision ``act(features, rng)``; after the
    action has run for a while, one or more ``observe(reward, dt)`` calls (say one per
    control frame), the last of a trial with ``done=True``.
    """

    def begin_episode(self) -> None: ...

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int: ...

    def observe(self, reward: float, dt: float, done: bool = False) -> None: ...


#: the name :class:`Learner` had before it was told apart from the robot's control loop
Agent = Learner


class GibbsPolicy:
    """A frozen Gibbs policy: the actor of a trained learner, which no longer learns.

    Offers the :class:`Learner` interface (``observe`` does nothing), so a trainer can put a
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
        pi, h = gibbs(self.theta, as_features(features))
        action, explored = sample_epsilon_greedy(pi, self.epsilon, rng)
        self.last_decision = Decision(action, pi, h, explored)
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
        self.last_decision = Decision(action, np.full(n, 1.0 / n), math.log(n), False)
        return action

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """The random policy ignores rewards."""
