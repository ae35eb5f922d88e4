"""Grid soccer's B seat as a single-agent Gymnasium ``Env``: a challenger against A's frozen
policy, one game (to the first goal) an episode.

Registered as ``keepout/GridSoccer-v0`` on ``import keepout``::

    import gymnasium, keepout
    env = gymnasium.make("keepout/GridSoccer-v0", opponent="a.npz")

The opponent is A's behaviour table (``(N_STATES, N_ACTIONS)``, the action distribution it
samples in every state: :func:`~keepout.learning.games.gridsoccer.behaviour_table`, its
exploration included, as the exact model reads it), a saved PHC policy's path (``.npz``)
or ``"random"``. The rules are :class:`~keepout.learning.games.gridsoccer.GridSoccer`'s.

Observation (``float32``), by ``encoding``: ``"cells"`` *(default)*, 42 entries: A's cell
one-hot (20, row-major), B's cell one-hot (20), and who holds the ball (one-hot, A then B);
``"state"``, 800 entries: the joint state (both cells and the ball) one-hot, the state
index of :func:`~keepout.learning.games.gridsoccer.state_index` (a table's view: no
generalisation across states; the deep challenger's). Action: B's move (N, S, E, W, H).
Reward: +1 when B scores, -1 when A scores (both end the episode); ``max_steps`` without a
goal truncates it.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium
import numpy as np
from gymnasium import spaces

from keepout.learning.games.gridsoccer import COLS, N_ACTIONS, N_STATES, ROWS, GridSoccer

CELLS = ROWS * COLS
ENCODINGS = ("cells", "state")


def opponent_table(opponent: str | Path | np.ndarray) -> np.ndarray:
    """A's behaviour table from a table, a saved PHC policy (``.npz``) or ``"random"``."""
    from keepout.learning.games.gridsoccer import behaviour_table
    from keepout.learning.phc import PolicyHillClimber

    if isinstance(opponent, np.ndarray):
        table = np.asarray(opponent, dtype=np.float64)
    elif opponent == "random":
        table = np.full((N_STATES, N_ACTIONS), 1.0 / N_ACTIONS)
    elif str(opponent).endswith(".npz"):
        table = behaviour_table(PolicyHillClimber.load(opponent))
    else:
        raise ValueError(f"grid soccer opponent is a behaviour table, a saved PHC policy "
                         f"(.npz) or 'random'; got {opponent!r}")
    if table.shape != (N_STATES, N_ACTIONS):
        raise ValueError(f"A's behaviour table must have shape {(N_STATES, N_ACTIONS)}, "
                         f"got {table.shape}")
    return table


def observe(state: int, encoding: str = "cells") -> np.ndarray:
    """The observation of the module docstring for a state index."""
    if encoding == "state":
        obs = np.zeros(N_STATES, dtype=np.float32)
        obs[int(state)] = 1.0
        return obs
    if encoding != "cells":
        raise ValueError(f"grid soccer encodings are {', '.join(ENCODINGS)}; got {encoding!r}")
    cells, ball = divmod(int(state), 2)
    a, b = divmod(cells, CELLS)
    obs = np.zeros(2 * CELLS + 2, dtype=np.float32)
    obs[[a, CELLS + b, 2 * CELLS + ball]] = 1.0
    return obs


class GridSoccerEnv(gymnasium.Env):
    """B against A's frozen ``opponent``; an episode is one game."""

    metadata = {"render_modes": []}

    def __init__(self, opponent: str | Path | np.ndarray = "random", max_steps: int = 1000,
                 render_mode: str | None = None, encoding: str = "cells") -> None:
        if int(max_steps) != max_steps or max_steps < 1:
            raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
        if render_mode is not None:
            raise ValueError(f"no render modes, got render_mode={render_mode!r}")
        self.encoding = encoding
        size = observe(0, encoding).size  # a bad encoding fails here, before any play
        self.table = opponent_table(opponent)
        self.cumulative = np.cumsum(self.table, axis=1)
        self.max_steps = int(max_steps)
        self.observation_space = spaces.Box(0.0, 1.0, (size,), np.float32)
        self.action_space = spaces.Discrete(N_ACTIONS)
        self.render_mode = None
        self.game: GridSoccer | None = None
        self.steps = 0

    def reset(self, *, seed: int | None = None,
              options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.game = GridSoccer(self.np_random)
        self.steps = 0
        return observe(self.game.state, self.encoding), {}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict]:
        if self.game is None:
            raise RuntimeError("step() needs a game: call reset() first")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an integer in 0..{N_ACTIONS - 1}, got {action!r}")
        state = self.game.state
        row = self.cumulative[state]
        x = min(int(np.searchsorted(row, self.np_random.random() * row[-1], side="right")),
                N_ACTIONS - 1)
        reward = -self.game.step(x, int(action))  # B's reward
        self.steps += 1
        terminated = reward != 0.0
        truncated = not terminated and self.steps >= self.max_steps
        obs = observe(state if terminated else self.game.state, self.encoding)
        if terminated:
            self.game = None
        return obs, reward, terminated, truncated, {}
