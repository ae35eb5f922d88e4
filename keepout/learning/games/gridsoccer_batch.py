"""Many copies of ``keepout/GridSoccer-v0`` stepped at once, in numpy: the deep challenger
trains millions of steps, and a Python environment per copy costs more than the network.

The rules are :func:`~keepout.learning.games.gridsoccer.resolve`'s, read from the same
table of every (state, A's action, B's action, order) outcome that the exact model
(:mod:`~keepout.learning.games.gridsoccer_exact`) is built from; A samples its behaviour
table as :class:`~keepout.learning.games.gridsoccer_env.GridSoccerEnv` does; a game starts
from :data:`~keepout.learning.games.gridsoccer.START` with possession drawn at random, ends
at the first goal (B's reward +1, A's goal -1) or is truncated after ``max_steps``.
With ``spread`` > 0 that share of games starts instead from a state drawn uniformly from
the reachable ones (exploring starts, for training only: a challenger that only ever
starts at kick-off learns late what the states beyond it are worth). Observations are
:func:`~keepout.learning.games.gridsoccer_env.observe`'s, in either encoding.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from keepout.learning.games.gridsoccer import COLS, N_ACTIONS, N_STATES, ROWS
from keepout.learning.games.gridsoccer_env import observe, opponent_table


@cache
def observations(encoding: str = "cells") -> np.ndarray:
    """Every state's observation, row ``s`` for state index ``s``."""
    table = np.stack([observe(s, encoding) for s in range(N_STATES)])
    table.setflags(write=False)
    return table


OBSERVATIONS = observations("cells")


@cache
def reachable_states() -> np.ndarray:
    """The states a game can be in: the two players on different cells (760 of 800)."""
    cells = np.arange(N_STATES) // 2
    return np.flatnonzero(cells // (ROWS * COLS) != cells % (ROWS * COLS))


@dataclass(frozen=True)
class BatchStep:
    """One step of every copy: next observations (of the new game where one ended),
    B's rewards, terminated / truncated flags and each ended game's last observation."""

    obs: np.ndarray
    reward: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    final_obs: np.ndarray


class BatchGridSoccer:
    """``copies`` games of B against A's frozen ``opponent`` (a behaviour table, a saved
    PHC policy or ``"random"``), each reset as soon as it ends; a share ``spread`` of them
    from a uniformly drawn reachable state, the rest from kick-off."""

    def __init__(self, opponent, copies: int, seed: int, max_steps: int = 1000,
                 encoding: str = "cells", spread: float = 0.0) -> None:
        from keepout.learning.games.gridsoccer_exact import START_STATES, _outcomes

        if int(copies) != copies or copies < 1:
            raise ValueError(f"copies must be a positive integer, got {copies!r}")
        if int(max_steps) != max_steps or max_steps < 1:
            raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
        if not 0.0 <= spread <= 1.0:
            raise ValueError(f"spread must be a share in [0, 1], got {spread!r}")
        self.table = observations(encoding)
        self.cumulative = np.cumsum(opponent_table(opponent), axis=1)
        # successor of (s, x, y, order), flattened in that order (-1: A scored, -2: B)
        self.next = _outcomes()[3]
        self.starts = np.array(START_STATES)
        self.spread = float(spread)
        self.reachable = reachable_states()
        self.copies, self.max_steps = int(copies), int(max_steps)
        self.rng = np.random.default_rng(seed)
        self.state = self._starts(self.copies)
        self.steps = np.zeros(self.copies, dtype=np.int64)

    def _starts(self, k: int) -> np.ndarray:
        kick_off = self.starts[self.rng.integers(2, size=k)]
        if not self.spread:
            return kick_off
        drawn = self.reachable[self.rng.integers(len(self.reachable), size=k)]
        return np.where(self.rng.random(k) < self.spread, drawn, kick_off)

    def observe(self) -> np.ndarray:
        return self.table[self.state]

    def reset(self) -> np.ndarray:
        self.state = self._starts(self.copies)
        self.steps[:] = 0
        return self.observe()

    def step(self, actions: np.ndarray) -> BatchStep:
        y = np.asarray(actions, dtype=np.int64).reshape(-1)
        if y.shape != (self.copies,) or y.min() < 0 or y.max() >= N_ACTIONS:
            raise ValueError(f"actions must be {self.copies} integers in 0..{N_ACTIONS - 1}")
        row = self.cumulative[self.state]
        u = self.rng.random(self.copies) * row[:, -1]
        x = np.minimum((u[:, None] >= row).sum(axis=1), N_ACTIONS - 1)
        order = self.rng.integers(2, size=self.copies)
        nxt = self.next[((self.state * N_ACTIONS + x) * N_ACTIONS + y) * 2 + order]
        reward = np.where(nxt == -2, 1.0, np.where(nxt == -1, -1.0, 0.0))
        terminated = nxt < 0
        self.steps += 1
        truncated = ~terminated & (self.steps >= self.max_steps)
        ended = terminated | truncated
        # a goal's last observation is the state it was scored from (as GridSoccerEnv)
        last = np.where(terminated, self.state, nxt)
        self.state = np.where(ended, 0, nxt)
        self.state[ended] = self._starts(int(ended.sum()))
        self.steps[ended] = 0
        return BatchStep(self.observe(), reward, terminated, truncated, self.table[last])
