"""Keepout as a PettingZoo ``ParallelEnv``, so other multi-agent libraries can play it.

Both agents act at once every decision period (0.1 s, three camera frames). Each observes
the 7-D state features from its *own* tracker -- its robot predicted to when its next
command lands, the opponent extrapolated from a latency-old latent estimate -- and picks one
of the seven action points. Rewards come from the referee (:data:`PAYOFFS`): attacker +1,
defender -1 when the attacker scores, 0 otherwise. A score or a collision terminates; the
time limit truncates. A step lasts ``decision_dt`` seconds (``info["dt"]``; the last one
may be shorter), so the thesis's discount for a step is ``config.discount ** info["dt"]``.

Unlike :meth:`KeepoutMatch.run_trial`, the environment asks for an action at every decision
point, even when the features' tiles are unchanged. :mod:`keepout.task.gym_env` plays one
side of it against a keepout player, as a single-agent Gymnasium environment.

Observations (``float32``; each side's own tracker; ``u`` points from the circle's centre to
the attacker, ``p`` is ``u`` turned +90°; ``D`` is the field's half-diagonal, 1.81 m on the
default field; values beyond the bounds, which tracker estimates can overshoot, are
clipped):

=====  ===========  =====  ==========  =====================================================
index  name         unit   range       meaning
=====  ===========  =====  ==========  =====================================================
0      ``r``        m      [0, D]      attacker's distance from the circle's centre
1      ``d_u``      m      [-D, D]     defender's position along ``u``
2      ``d_p``      m      [-D, D]     defender's position along ``p``
3      ``va_u``     m/s    [-5, 5]     attacker's velocity along ``u``
4      ``va_p``     m/s    [-5, 5]     attacker's velocity along ``p``
5      ``vd_u``     m/s    [-5, 5]     defender's velocity along ``u``
6      ``vd_p``     m/s    [-5, 5]     defender's velocity along ``p``
7      ``side``     --     {0, 1}      only with ``side_indicator``: 0 attacker, 1 defender
=====  ===========  =====  ==========  =====================================================

``state()`` is the same seven numbers from the true poses and velocities (no tracker, no
latency), for centralised training.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv, ParallelEnv
from pettingzoo.utils import parallel_to_aec, wrappers

from keepout.learning.policy import Learner as Player
from keepout.realism import realism_name, resolve_realism
from keepout.replay import replay_episode
from keepout.sim import WorldConfig
from keepout.sim.config import FieldGeometry
from keepout.sim.render import RENDER_MODES, check_render_mode
from keepout.task.config import KeepoutConfig
from keepout.task.geometry import state_features
from keepout.task.rules import PAYOFFS, Outcome
from keepout.task.trial import SIDES, KeepoutMatch, Trial

_SEED_BOUND = 2**63  # trial seeds drawn after the first reset lie below this
#: Bound of the velocity features, m/s: about twice the fastest robot's top speed (omni,
#: 2.7 m/s at its wheels' limit), room for the tracker's overshoot.
SPEED_BOUND = 5.0
#: The observation's entries: name, unit, meaning (the table of the module docstring).
OBSERVATION_LAYOUT = (
    ("r", "m", "attacker's distance from the circle's centre"),
    ("d_u", "m", "defender's position along u (centre to attacker)"),
    ("d_p", "m", "defender's position along p (u turned +90 deg)"),
    ("va_u", "m/s", "attacker's velocity along u"),
    ("va_p", "m/s", "attacker's velocity along p"),
    ("vd_u", "m/s", "defender's velocity along u"),
    ("vd_p", "m/s", "defender's velocity along p"),
)
SIDE_ENTRY = ("side", "-", "0 attacker, 1 defender (with side_indicator)")


def observation_bounds(field: FieldGeometry, side_indicator: bool = False
                       ) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of the observation on ``field``: positions within its half-diagonal,
    velocities within :data:`SPEED_BOUND`, the side indicator within [0, 1]."""
    reach = math.hypot(field.half_length, field.half_width)
    low = [0.0, -reach, -reach] + [-SPEED_BOUND] * 4 + [0.0] * side_indicator
    high = [reach, reach, reach] + [SPEED_BOUND] * 4 + [1.0] * side_indicator
    return np.array(low, dtype=np.float32), np.array(high, dtype=np.float32)


class KeepoutParallelEnv(ParallelEnv):
    """Attacker v. defender on the full stack (world, trackers, ERRT, motion control).

    ``reset(seed=s)`` starts the trial ``match.begin(s)`` -- the same trial
    ``run_trial(players, s)`` plays -- and seeds :attr:`np_random`, which draws the seeds
    of later resets without one, and the spaces' samplers. Observations are ``float32``
    (the module docstring's table); actions are action-point indices. ``side_indicator``
    appends the observing side (0 attacker, 1 defender), so one policy can play both.
    ``realism`` (a preset's name or a TOML file, :mod:`keepout.realism`) sets the world's
    sensing instead of ``world_config`` (:attr:`realism` names it either way).

    Pickling and ``copy.deepcopy`` (SuperSuit's vector wrappers, multiprocessing, RLlib)
    rebuild the environment from its construction arguments and replay what it was told
    since its last reset -- the trial's seed and each step's actions -- so the copy's next
    steps give exactly the original's observations; :attr:`np_random` and the spaces'
    samplers are carried over in their current state. (The world, trackers and compiled
    frame it holds cannot be pickled, and need not be.)
    """

    metadata = {"name": "keepout_v0", "render_modes": list(RENDER_MODES),
                "render_fps": round(1 / KeepoutConfig().decision_period),
                "is_parallelizable": True}

    def __init__(self, config: KeepoutConfig | None = None,
                 world_config: WorldConfig | None = None, *,
                 side_indicator: bool = False, render_mode: str | None = None,
                 realism: str | Path | None = None) -> None:
        check_render_mode(render_mode)
        name, world_config = resolve_realism(realism, world_config, "KeepoutParallelEnv")
        #: the realism preset the world's sensing is (:mod:`keepout.realism`), or "custom"
        self.realism = name or realism_name(world_config or WorldConfig())
        self._arguments = (config, world_config, bool(side_indicator), render_mode)
        self._history: tuple[int, list[dict[str, int]]] | None = None
        self._played_by: set[str] = set()
        self.match = KeepoutMatch(config, world_config)
        self.config = self.match.config
        self.side_indicator = bool(side_indicator)
        self.possible_agents = list(SIDES)
        self.agents: list[str] = []
        self.render_mode = render_mode
        self._renderer = None
        self.decision_dt = self.match.frames_per_decision * self.match.world.frame_dt
        # one rendered frame per step: a step lasts decision_dt
        self.metadata = {**self.metadata, "render_fps": round(1 / self.decision_dt)}
        field = self.match.world.field
        low, high = observation_bounds(field, self.side_indicator)
        self._low, self._high = low, high
        self._observation_spaces = {side: spaces.Box(low, high, dtype=np.float32)
                                    for side in SIDES}
        self._action_spaces = {side: spaces.Discrete(self.config.n_actions) for side in SIDES}
        low, high = observation_bounds(field)
        self.state_space = spaces.Box(low, high, dtype=np.float32)
        self.trial: Trial | None = None
        self.np_random = np.random.default_rng()

    @classmethod
    def for_policies(cls, *paths: str, config: KeepoutConfig | None = None,
                     world_config: WorldConfig | None = None, allow_mismatch: bool = False,
                     side_indicator: bool = False,
                     realism: str | Path | None = None) -> KeepoutParallelEnv:
        """The environment of the task the saved policies at ``paths`` were trained in
        (a given config or realism that differs from theirs is refused; ``allow_mismatch``:
        a warning)."""
        from keepout.task.saved_policy import configs_for

        name, world_config = resolve_realism(realism, world_config, "for_policies")
        config, world_config = configs_for(list(paths), config, world_config, allow_mismatch,
                                           name)
        return cls(config, world_config, side_indicator=side_indicator)

    def observation_space(self, agent: str) -> spaces.Box:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action_spaces[agent]

    def reset(self, seed: int | None = None,
              options: dict | None = None) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        """A new trial, run until both trackers have seen both robots (a few frames)."""
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
            trial_seed = seed
            spawned = np.random.SeedSequence([seed, 1]).generate_state(2 * len(SIDES))
            for i, side in enumerate(SIDES):
                self._action_spaces[side].seed(int(spawned[2 * i]))
                self._observation_spaces[side].seed(int(spawned[2 * i + 1]))
        else:
            trial_seed = int(self.np_random.integers(_SEED_BOUND))
        self._history, self._played_by = (int(trial_seed), []), set()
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
        return self.step_with(actions, {})

    def step_with(self, actions: Mapping[str, Any], players: Mapping[str, Player]) -> tuple[
        dict[str, np.ndarray], dict[str, float], dict[str, bool], dict[str, bool],
        dict[str, dict],
    ]:
        """:meth:`step`, with the sides in ``players`` played by keepout players: each
        decides as in :meth:`KeepoutMatch.run_trial` (keeping its action while its tiles are
        unchanged) and, if it learns, learns from the rewards of every frame. The rest act
        by ``actions``. (How :mod:`keepout.task.gym_env` plays one side.)"""
        trial = self.trial
        if trial is None or not self.agents:
            raise RuntimeError("step() needs a running trial: call reset() first")
        acting = [side for side in self.agents if side not in players]
        missing = sorted(set(acting) - set(actions))
        if missing:
            raise ValueError(f"no action for {', '.join(missing)}")
        for side in acting:
            if not self.action_space(side).contains(actions[side]):
                raise ValueError(f"{side}'s action must be an integer in "
                                 f"0..{self.config.n_actions - 1}, got {actions[side]!r}")
        self._history[1].append({side: int(actions[side]) for side in acting})
        self._played_by |= set(players)
        for side in acting:
            trial.choose(side, int(actions[side]))
            trial.decision_taken(side)
        for side, player in players.items():
            trial.decide(side, player)
        start, outcome = trial.time, None
        for _ in range(self.match.frames_per_decision):
            outcome = trial.advance()
            trial.sense()
            for side, player in players.items():
                if trial.views[side].action is not None:
                    reward = 0.0 if outcome is None else getattr(PAYOFFS[outcome], side)
                    player.observe(reward, trial.frame_dt, done=outcome is not None)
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

    def __getstate__(self) -> dict:
        """What rebuilds this environment: its arguments, the trial's seed and the actions
        since, the generators' states and the agents still playing."""
        if self._played_by and self.agents:
            raise TypeError(f"a trial in which keepout players played "
                            f"{', '.join(sorted(self._played_by))} (step_with) cannot be "
                            f"pickled before it ends: the players are not part of the env")
        return {"arguments": self._arguments, "history": self._history,
                "np_random": self.np_random.bit_generator.state,
                "action_spaces": self._action_spaces,
                "observation_spaces": self._observation_spaces, "agents": list(self.agents)}

    def __setstate__(self, state: dict) -> None:
        config, world_config, side_indicator, render_mode = state["arguments"]
        self.__init__(config, world_config, side_indicator=side_indicator,
                      render_mode=render_mode)
        replay_episode(self, state["history"], state["agents"])
        self.np_random.bit_generator.state = state["np_random"]
        self._action_spaces = state["action_spaces"]
        self._observation_spaces = state["observation_spaces"]
        self.agents = list(state["agents"])

    def render(self) -> np.ndarray | None:
        """The field through the overhead camera: an RGB array (``uint8``, 480 x 640 x 3)
        with ``render_mode="rgb_array"``, a MuJoCo viewer window with ``"human"``, nothing
        with None (a rerun recording, :mod:`keepout.task.recording`, shows much more).
        Rendering never changes the simulation."""
        if self.render_mode is None:
            return None
        if self.trial is None:
            raise RuntimeError("render() needs a trial: call reset() first")
        if self._renderer is None:
            from keepout.sim.render import OverheadRenderer

            self._renderer = OverheadRenderer(self.trial.world.model, self.render_mode)
        return self._renderer.render(self.trial.world.data)

    def close(self) -> None:
        """Release the renderer, if one was made (the world lives in memory)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def state(self) -> np.ndarray:
        """The seven features from the true state (no tracker, no latency), clipped to
        :attr:`state_space`."""
        if self.trial is None:
            raise RuntimeError("state() needs a trial: call reset() first")
        world = self.trial.world
        poses, velocities = world.true_poses(), world.true_velocities()
        attacker, defender = (np.concatenate([poses[i, :2], velocities[i, :2]])
                              for i in range(len(SIDES)))
        space = self.state_space
        return np.clip(state_features(attacker, defender), space.low, space.high).astype(
            np.float32)

    def _observe(self) -> dict[str, np.ndarray]:
        observations = {}
        for i, side in enumerate(SIDES):
            features = self.trial.state(side)
            if self.side_indicator:
                features = np.append(features, float(i))
            observations[side] = np.clip(features, self._low, self._high).astype(np.float32)
        return observations

    def _infos(self, dt: float) -> dict[str, dict]:
        """Per agent: trial time (s), the step's duration ``dt`` (s), the outcome's name."""
        trial = self.trial
        outcome = None if trial.outcome is None else trial.outcome.value
        return {side: {"time": trial.time, "dt": dt, "outcome": outcome} for side in SIDES}


def parallel_env(config: KeepoutConfig | None = None, world_config: WorldConfig | None = None,
                 *, side_indicator: bool = False,
                 realism: str | Path | None = None) -> KeepoutParallelEnv:
    """The parallel environment (PettingZoo's usual factory name)."""
    return KeepoutParallelEnv(config, world_config, side_indicator=side_indicator,
                              realism=realism)


def env(config: KeepoutConfig | None = None, world_config: WorldConfig | None = None, *,
        side_indicator: bool = False, realism: str | Path | None = None) -> AECEnv:
    """The environment as a PettingZoo AEC env (agents act in turn: attacker, defender),
    with PettingZoo's usual wrappers (action checks, call order)."""
    aec = parallel_to_aec(parallel_env(config, world_config, side_indicator=side_indicator,
                                       realism=realism))
    return wrappers.OrderEnforcingWrapper(wrappers.AssertOutOfBoundsWrapper(aec))
