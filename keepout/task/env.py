"""Keepout as a PettingZoo ``ParallelEnv``, so other multi-agent libraries can play it.

Both agents act at once every decision period (0.1 s, three camera frames). Each observes
the 7-D state features from its *own* tracker -- its robot predicted to when its next
command lands, the opponent extrapolated from a latency-old latent estimate -- and picks one
of the seven action points. Rewards come from the referee (:data:`PAYOFFS`): attacker +1,
defender -1 when the attacker scores, 0 otherwise. A score or a collision terminates; the
time limit truncates. A step lasts ``decision_dt`` seconds (``info["dt"]``; the last one
may be shorter), so the thesis's discount for a step is ``config.discount ** info["dt"]``.

Unlike :meth:`KeepoutMatch.run_trial`, the environment asks for an action at every decision
point, even when the features' tiles are unchanged.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.geometry import STATE_DIMS
from keepout.task.rules import PAYOFFS, Outcome
from keepout.task.trial import SIDES, KeepoutMatch, Trial

_SEED_BOUND = 2**63  # trial seeds drawn after the first reset lie below this


class KeepoutParallelEnv(ParallelEnv):
    """Attacker v. defender on the full stack (world, trackers, ERRT, motion control).

    ``reset(seed=s)`` starts the trial ``match.begin(s)`` -- the same trial
    ``run_trial(players, s)`` plays -- and seeds the draws of the seeds of later resets
    without one. Observations are ``float32``; actions are action-point indices.
    """

    metadata = {"name": "keepout_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, config: KeepoutConfig | None = None,
                 world_config: WorldConfig | None = None) -> None:
        self.match = KeepoutMatch(config, world_config)
        self.config = self.match.config
        self.possible_agents = list(SIDES)
        self.agents: list[str] = []
        self.render_mode = None
        self.decision_dt = self.match.frames_per_decision * self.match.world.frame_dt
        observation = spaces.Box(-np.inf, np.inf, shape=(STATE_DIMS,), dtype=np.float32)
        action = spaces.Discrete(self.config.n_actions)
        self._observation_spaces = {side: observation for side in SIDES}
        self._action_spaces = {side: action for side in SIDES}
        self.trial: Trial | None = None
        self._seeds = np.random.default_rng()

    def observation_space(self, agent: str) -> spaces.Box:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action_spaces[agent]

    def reset(self, seed: int | None = None,
              options: dict | None = None) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        """A new trial, run until both trackers have seen both robots (a few frames)."""
        if seed is not None:
            self._seeds = np.random.default_rng(seed)
            trial_seed = seed
        else:
            trial_seed = int(self._seeds.integers(_SEED_BOUND))
        self.trial = trial = self.match.begin(trial_seed)
        self.agents = list(SIDES)
        trial.sense()
        while not all(trial.ready(side) for side in SIDES):
            if trial.advance() is not None:
                raise RuntimeError("the trial ended before both trackers saw both robots")
            trial.sense()
        return self._observe(), self._infos(0.0)

    def step(self, actions: dict[str, Any]) -> tuple[
        dict[str, np.ndarray], dict[str, float], dict[str, bool], dict[str, bool],
        dict[str, dict],
    ]:
        """Both agents choose; the world runs to the next decision point or the end."""
        trial = self.trial
        if trial is None or not self.agents:
            raise RuntimeError("step() needs a running trial: call reset() first")
        missing = sorted(set(self.agents) - set(actions))
        if missing:
            raise ValueError(f"no action for {', '.join(missing)}")
        for side in self.agents:
            if not self.action_space(side).contains(actions[side]):
                raise ValueError(f"{side}'s action must be an integer in "
                                 f"0..{self.config.n_actions - 1}, got {actions[side]!r}")
        for side in self.agents:
            trial.choose(side, int(actions[side]))
            trial.decision_taken(side)
        start, outcome = trial.time, None
        for _ in range(self.match.frames_per_decision):
            outcome = trial.advance()
            trial.sense()
            if outcome is not None:
                break
        observations, infos = self._observe(), self._infos(trial.time - start)
        payoff = PAYOFFS[outcome] if outcome is not None else None
        rewards = {side: 0.0 if payoff is None else getattr(payoff, side) for side in SIDES}
        terminated = dict.fromkeys(SIDES, outcome in (Outcome.SCORED, Outcome.COLLISION))
        truncated = dict.fromkeys(SIDES, outcome is Outcome.TIMEOUT)
        if outcome is not None:
            self.agents = []
        return observations, rewards, terminated, truncated, infos

    def render(self) -> None:
        """No live rendering: write a rerun file with :mod:`keepout.task.recording`."""

    def close(self) -> None:
        """Nothing to release: the world lives in memory."""

    def _observe(self) -> dict[str, np.ndarray]:
        return {side: self.trial.state(side).astype(np.float32) for side in SIDES}

    def _infos(self, dt: float) -> dict[str, dict]:
        """Per agent: trial time (s), the step's duration ``dt`` (s), the outcome's name."""
        trial = self.trial
        outcome = None if trial.outcome is None else trial.outcome.value
        return {side: {"time": trial.time, "dt": dt, "outcome": outcome} for side in SIDES}
