"""Scripted keepout players, with the same episode interface as the learners
(``begin_episode`` / ``act`` / ``observe``), for measuring the game and for tests.

They choose among the same action points: for the defender, action ``n // 2`` (the centre
of the line) is the midpoint of the attacker and the circle's centre.
"""

from __future__ import annotations

import numpy as np

from keepout.learning.policy import Decision


class FixedAction:
    """Always the same action: ``FixedAction(3)`` is the straight attacker or, for the
    defender, the one that drives to the attacker-centre midpoint (pursues)."""

    def __init__(self, action: int) -> None:
        self.action = action
        self.last_decision: Decision | None = None

    def begin_episode(self) -> None:
        self.last_decision = None

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        n = len(features)
        if not 0 <= self.action < n:
            raise ValueError(f"action {self.action} outside 0..{n - 1}")
        probabilities = np.eye(n)[self.action]
        self.last_decision = Decision(self.action, probabilities, 0.0, False)
        return self.action

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """Scripted players ignore rewards."""


class ZigZag:
    """Alternates between two action points every ``period`` decisions: a fixed,
    predictable weave (by default between the points one step in from each end, every
    0.5 s)."""

    def __init__(self, period: int = 5, actions: tuple[int, int] = (1, 5)) -> None:
        if period < 1:
            raise ValueError(f"period must be at least one decision, got {period}")
        self.period = period
        self.actions = actions
        self._count = 0
        self.last_decision: Decision | None = None

    def begin_episode(self) -> None:
        self._count = 0
        self.last_decision = None

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        action = self.actions[(self._count // self.period) % 2]
        self._count += 1
        self.last_decision = Decision(action, np.eye(len(features))[action], 0.0, False)
        return action

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """Scripted players ignore rewards."""


class Faker:
    """Heads for one side of the line and, at each decision, switches to the other side
    with probability ``switch``: a stochastic fake the defender can only see a latency late."""

    def __init__(self, switch: float = 0.2, actions: tuple[int, int] = (1, 5)) -> None:
        if not 0.0 <= switch <= 1.0:
            raise ValueError(f"switch probability must lie in [0, 1], got {switch}")
        self.switch = switch
        self.actions = actions
        self._side = 0
        self.last_decision: Decision | None = None

    def begin_episode(self) -> None:
        self._side = -1
        self.last_decision = None

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        if self._side < 0:
            self._side = int(rng.integers(2))
        elif rng.random() < self.switch:
            self._side = 1 - self._side
        action = self.actions[self._side]
        probabilities = np.zeros(len(features))
        probabilities[list(self.actions)] = [1 - self.switch, self.switch]
        if self._side:
            probabilities[list(self.actions)] = probabilities[list(self.actions)][::-1]
        self.last_decision = Decision(action, probabilities, 0.0, False)
        return action

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """Scripted players ignore rewards."""
