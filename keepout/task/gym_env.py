"""Keepout for single-agent learners: one side in a Gymnasium ``Env``, the other a keepout
player, so Gymnasium libraries (Stable-Baselines3, ...) can train either side.

Registered as ``keepout/Attacker-v0`` and ``keepout/Defender-v0`` on ``import keepout``::

    import gymnasium, keepout
    env = gymnasium.make("keepout/Attacker-v0", opponent="wolf")

It is :class:`~keepout.task.env.KeepoutParallelEnv` with the opponent's side played through
its :meth:`~keepout.task.env.KeepoutParallelEnv.step_with`: the same trial, observations
(the table in :mod:`keepout.task.env`), rewards and endings; the learner acts at every
decision point (0.1 s). The opponent decides as in training (keeping its action while its
tiles are unchanged); a learner named as opponent (``wolf``, ``fast``, ...) starts fresh and
learns as it plays, a saved policy (``.npz``) plays frozen.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium
import numpy as np

from keepout.realism import resolve_realism
from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.env import KeepoutParallelEnv
from keepout.task.players import make_player
from keepout.task.saved_policy import configs_for
from keepout.task.trial import ATTACKER, DEFENDER, SIDES


class KeepoutGymEnv(gymnasium.Env):
    """``side`` (attacker or defender) against ``opponent``: a player name (random, wolf,
    fast, slow, challenger, straight, midpoint, zigzag, faker) or a saved policy's path.

    ``reset(seed=s)`` starts the trial ``KeepoutMatch.begin(s)``; :attr:`np_random` draws
    the seeds of later resets without one. Rewards are the side's (attacker +1, defender -1
    on a score); a score or a collision terminates, the time limit truncates.
    ``side_indicator`` appends the side to the observation (0 attacker, 1 defender), so one
    policy can be trained on both environments. A saved policy as opponent plays under the
    task it was trained in: ``config`` and ``world_config`` default to its own, and a given
    one that differs is refused (``allow_mismatch``: a warning). ``realism`` (a preset's
    name or a TOML file, :mod:`keepout.realism`) sets the world's sensing instead of
    ``world_config``.
    """

    metadata = KeepoutParallelEnv.metadata

    def __init__(self, side: str = ATTACKER, opponent: str = "random",
                 config: KeepoutConfig | None = None,
                 world_config: WorldConfig | None = None, *, side_indicator: bool = False,
                 render_mode: str | None = None, allow_mismatch: bool = False,
                 realism: str | Path | None = None) -> None:
        if side not in SIDES:
            raise ValueError(f"side must be attacker or defender, got {side!r}")
        if opponent.endswith(".npz"):  # its own task, unless told otherwise
            name, world_config = resolve_realism(realism, world_config, "KeepoutGymEnv")
            config, world_config = configs_for([opponent], config, world_config,
                                               allow_mismatch, name)
            realism = None
        self.parallel = KeepoutParallelEnv(config, world_config, side_indicator=side_indicator,
                                           render_mode=render_mode, realism=realism)
        self.metadata = self.parallel.metadata
        self.config = self.parallel.config
        self.side = side
        self.opponent_side = DEFENDER if side == ATTACKER else ATTACKER
        self.opponent = make_player(opponent, self.opponent_side, self.config)
        self.observation_space = self.parallel.observation_space(side)
        self.action_space = self.parallel.action_space(side)
        self.render_mode = render_mode

    def reset(self, *, seed: int | None = None,
              options: dict | None = None) -> tuple[np.ndarray, dict]:
        observations, infos = self.parallel.reset(seed=seed, options=options)
        self._np_random = self.parallel.np_random
        self.opponent.begin_episode()
        return observations[self.side], infos[self.side]

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        observations, rewards, terminated, truncated, infos = self.parallel.step_with(
            {self.side: action}, {self.opponent_side: self.opponent})
        side = self.side
        return (observations[side], float(rewards[side]), bool(terminated[side]),
                bool(truncated[side]), infos[side])

    def render(self) -> np.ndarray | None:
        """As :meth:`KeepoutParallelEnv.render`."""
        return self.parallel.render()

    def close(self) -> None:
        self.parallel.close()

