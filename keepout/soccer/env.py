"""Soccer for learners: the match as a PettingZoo ``ParallelEnv``, every robot an agent.

Every ``decision_frames`` camera frames (default 3: 10 Hz) each robot chooses, at once:

* ``action_mode="menu"`` (default): an index into :data:`MENU`, tactics with discretised
  parameters (play text, millimetres), which the robot runs until its next choice;
* ``action_mode="direct"``: five numbers written straight into its row of the command
  record, team frame: target ``x``, ``y`` (m), ``heading`` (rad), ``kick_speed`` (m/s),
  ``dribble`` (0..1).

Each agent observes its own robot's view (its own tracker and ball filter, never the true
state), in its team's frame (+x towards the goal it attacks), ``float32``, clipped to the
bounds below; with ``N`` the field's robots per side, each robot in its own slot (by
team index, own robot left out of the teammates), absent robots and those its tracker
has not seen yet read 0 with presence 0:

=============  =====================  ======  ==============================================
index          name                   unit    meaning
=============  =====================  ======  ==============================================
0, 1           ``x``, ``y``           m       own position
2, 3           ``cos``, ``sin``       --      own heading
4, 5           ``vx``, ``vy``         m/s     own velocity
6, 7           ``ball_x``, ``ball_y`` m       the ball
8, 9           ``ball_vx``, ...       m/s     its velocity
10 ..          teammates              m, --   (x, y, present) for each of N-1 slots
.. end         opponents              m, --   (x, y, present) for each of N slots
=============  =====================  ======  ==============================================

Rewards: +1 to every robot of the team that scores, -1 to the other's. A goal terminates the
episode (``end_on_goal``, default) or restarts from kick-off; the time limit truncates.

The conventions are the keepout env's (:class:`keepout.task.env.KeepoutParallelEnv`):
``reset(seed=s)`` replays the same episode for the same ``s`` and seeds :attr:`np_random`
(which draws the seeds of later resets without one) and every agent's own spaces;
``render_mode`` ``"rgb_array"`` or ``"human"`` draws the field through MuJoCo's overhead
camera; pickling and ``copy.deepcopy`` rebuild the env from its construction arguments and
replay the episode's seed and actions, so SuperSuit's vector wrappers work on it.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from keepout.realism import realism_name, resolve_realism
from keepout.replay import replay_episode
from keepout.sim.config import WorldConfig
from keepout.sim.render import RENDER_MODES, check_render_mode
from keepout.soccer.field import field_preset
from keepout.soccer.match import Match
from keepout.soccer.referee import Call
from keepout.soccer.tactics import Order, RobotView, Status, Tactic, make_tactic

#: The tactics an agent chooses from (``action_mode="menu"``), in play text.
MENU: tuple[str, ...] = (
    "stop", "shoot Aim", "shoot NoAim", "clear", "steal", "active_def", "goalie",
    "block 300 900 0", "block 300 900 1", "block 300 900 -1", "mark 0 from_ball",
    "mark 1 from_ball", "mark 0 from_our_goal", "defend_point {-1400 0} 400 900",
    "position_for_pass {R {600 -400} {600 400} 300}", "position_for_rebound", "receive_pass",
    "pass 0", "pass 1",
)
SPEED_BOUND = 5.0  # m/s, the fastest kick


class _Direct(Tactic):
    """The agent's five numbers, written as they are (``action_mode="direct"``)."""

    name = "direct"

    def __init__(self, action: np.ndarray) -> None:
        super().__init__(None)
        self.action = action

    def step(self, view: RobotView, order: Order) -> Status:
        x, y, heading, kick, dribble = (float(v) for v in self.action)
        order.go_to(np.array([x, y]), heading)
        order.kick_speed, order.dribble = kick, dribble
        return Status.RUNNING


class SoccerParallelEnv(ParallelEnv):
    """``home`` v. ``away`` robots (counts) on ``field``; every robot is an agent. The
    world's sensing is ``config``, or the realism preset ``realism`` (a name or a TOML file,
    :mod:`keepout.realism`)."""

    metadata = {"name": "keepout_soccer_v0", "render_modes": list(RENDER_MODES),
                "render_fps": 10, "is_parallelizable": True}

    def __init__(self, home: int = 2, away: int = 2, *, field: str = "2002",
                 config: WorldConfig | None = None, seconds: float = 20.0,
                 decision_frames: int = 3, action_mode: str = "menu",
                 end_on_goal: bool = True, render_mode: str | None = None,
                 realism: str | Path | None = None) -> None:
        # every construction argument, by name: what a pickled copy is rebuilt from
        self._arguments = {k: v for k, v in locals().items() if k not in ("self", "__class__")}
        check_render_mode(render_mode)
        if action_mode not in ("menu", "direct"):
            raise ValueError(f"action_mode must be 'menu' or 'direct', got {action_mode!r}")
        name, config = resolve_realism(realism, config, "SoccerParallelEnv")
        #: the realism preset the world's sensing is (:mod:`keepout.realism`), or "custom"
        self.realism = name or realism_name(config or WorldConfig())
        self.preset = field_preset(field)
        n = self.preset.robots_per_side
        for team, count in (("home", home), ("away", away)):
            if not 1 <= count <= n:
                raise ValueError(f"{team} must have 1 to {n} robots, got {count}")
        self.home, self.away, self.seconds = home, away, seconds
        self.config, self.decision_frames = config, decision_frames
        self.action_mode, self.end_on_goal = action_mode, end_on_goal
        self.possible_agents = [f"home{i}" for i in range(home)] + \
            [f"away{i}" for i in range(away)]
        self.agents: list[str] = []
        self.render_mode = render_mode
        self._renderer = None
        self._history: tuple[int, list[dict[str, Any]]] | None = None
        hl, hw = self.preset.half_length + 0.3, self.preset.half_width + 0.3
        own = [hl, hw, 1, 1, SPEED_BOUND, SPEED_BOUND, hl, hw, SPEED_BOUND, SPEED_BOUND]
        high = np.array(own + [hl, hw, 1] * (2 * n - 1), dtype=np.float32)
        low = -high
        low[10 + 2::3] = 0.0  # presence flags
        self._low, self._high = low, high
        self._observation_space = spaces.Box(low, high, dtype=np.float32)
        if action_mode == "menu":
            self._action_space: spaces.Space = spaces.Discrete(len(MENU))
        else:
            a_high = np.array([self.preset.half_length, self.preset.half_width, math.pi,
                               SPEED_BOUND, 1.0], dtype=np.float32)
            a_low = np.array([-a_high[0], -a_high[1], -math.pi, 0.0, 0.0], dtype=np.float32)
            self._action_space = spaces.Box(a_low, a_high, dtype=np.float32)
        # each agent its own spaces (its own sampler, seeded by reset)
        self._spaces = {a: (copy.deepcopy(self._observation_space),
                            copy.deepcopy(self._action_space)) for a in self.possible_agents}
        self.match: Match | None = None
        self.np_random = np.random.default_rng()
        frame_dt = 1.0 / (config or WorldConfig()).camera_rate
        # one rendered frame per step: a step lasts decision_frames camera frames
        self.metadata = {**self.metadata, "render_fps": round(1 / (decision_frames * frame_dt))}

    def observation_space(self, agent: str) -> spaces.Box:
        return self._spaces[agent][0]

    def action_space(self, agent: str) -> spaces.Space:
        return self._spaces[agent][1]

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[
            dict[str, np.ndarray], dict[str, dict]]:
        """A new match from kick-off (home kicking), run until every robot sees the ball."""
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
            states = np.random.SeedSequence([seed, 1]).generate_state(2 * len(self._spaces))
            for k, (obs_space, act_space) in enumerate(self._spaces.values()):
                obs_space.seed(int(states[2 * k]))
                act_space.seed(int(states[2 * k + 1]))
        episode_seed = int(self.np_random.integers(2**31)) if seed is None else int(seed)
        self._history = (episode_seed, [])
        self.match = Match(["stop"] * self.home, ["stop"] * self.away, field=self.preset,
                           config=self.config, seed=episode_seed, seconds=self.seconds,
                           decision_frames=self.decision_frames)
        self.agents = list(self.possible_agents)
        while not all(self.match.view(i, self.match.world.time) is not None
                      for i in range(len(self.agents))):
            self.match.step()
        return self._observe(), self._infos()

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        match = self.match
        if match is None or not self.agents:
            raise RuntimeError("step() needs a running episode: call reset() first")
        missing = sorted(set(self.agents) - set(actions))
        if missing:
            raise ValueError(f"no action for {', '.join(missing)}")
        for agent in self.possible_agents:
            action = actions[agent]
            if not self.action_space(agent).contains(np.asarray(action, dtype=np.float32)
                                                     if self.action_mode == "direct"
                                                     else action):
                raise ValueError(f"{agent}'s action {action!r} is outside its action space")
        self._history[1].append({a: int(actions[a]) if self.action_mode == "menu"
                                 else np.array(actions[a], dtype=float)
                                 for a in self.possible_agents})
        for i, agent in enumerate(self.possible_agents):
            action = actions[agent]
            match.tactics[i] = make_tactic(MENU[int(action)]) if self.action_mode == "menu" \
                else _Direct(np.asarray(action, dtype=float))
        goals_before = (match.result.home, match.result.away)
        call = match.step()
        home = match.result.home - goals_before[0]
        away = match.result.away - goals_before[1]
        rewards = {a: float(home - away) if a.startswith("home") else float(away - home)
                   for a in self.agents}
        scored = bool(home or away)
        terminated = dict.fromkeys(self.agents, scored and self.end_on_goal)
        truncated = dict.fromkeys(self.agents, call == Call.TIME_UP and not
                                  (scored and self.end_on_goal))
        observations, infos = self._observe(), self._infos()
        if any(terminated.values()) or any(truncated.values()):
            self.agents = []
        return observations, rewards, terminated, truncated, infos

    def render(self) -> np.ndarray | None:
        """The field through the overhead camera: an RGB array (``uint8``, 480 x 640 x 3)
        with ``render_mode="rgb_array"``, a MuJoCo viewer window with ``"human"``, nothing
        with None (a rerun recording, :mod:`keepout.soccer.match_recording`, shows more).
        Rendering never changes the simulation."""
        if self.render_mode is None:
            return None
        if self.match is None:
            raise RuntimeError("render() needs an episode: call reset() first")
        world = self.match.world
        if self._renderer is None or self._renderer.model is not world.model:
            from keepout.sim.render import OverheadRenderer

            self.close()  # every reset builds a new match, and so a new model
            self._renderer = OverheadRenderer(world.model, self.render_mode)
        return self._renderer.render(world.data)

    def close(self) -> None:
        """Release the renderer, if one was made (the match lives in memory)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __getstate__(self) -> dict:
        """What rebuilds this environment: its arguments, the episode's seed and the actions
        since, the generators' states and the agents still playing (the match's compiled
        engine and MuJoCo model cannot be pickled, and need not be)."""
        return {"arguments": self._arguments, "history": self._history,
                "np_random": self.np_random.bit_generator.state, "spaces": self._spaces,
                "agents": list(self.agents)}

    def __setstate__(self, state: dict) -> None:
        self.__init__(**state["arguments"])
        replay_episode(self, state["history"], state["agents"])
        self.np_random.bit_generator.state = state["np_random"]
        self._spaces = state["spaces"]
        self.agents = list(state["agents"])

    def _observe(self) -> dict[str, np.ndarray]:
        match, n = self.match, self.preset.robots_per_side
        out = {}
        views = match.views(match.world.time)
        for agent, view in zip(self.possible_agents, views, strict=True):
            obs = np.zeros(len(self._low))
            if view is not None:
                obs[:10] = [*view.pose[:2], math.cos(view.pose[2]), math.sin(view.pose[2]),
                            *view.velocity, *view.ball, *view.ball_velocity]
                k = 10
                others = [j for j in range(len(view.teammates)) if j != view.index]
                for rows, seen, kept, slots in (
                        (view.teammates, view.teammate_seen, others, n - 1),
                        (view.opponents, view.opponent_seen, range(len(view.opponents)), n)):
                    for slot in range(slots):
                        if slot < len(kept) and seen[kept[slot]]:  # robot j in its slot
                            obs[k:k + 3] = [*rows[kept[slot]], 1.0]
                        k += 3
            out[agent] = np.clip(obs, self._low, self._high).astype(np.float32)
        return out

    def _infos(self) -> dict[str, dict]:
        match = self.match
        return {a: {"time": match.world.time, "score": (match.result.home, match.result.away)}
                for a in self.possible_agents}


def parallel_env(**kwargs: Any) -> SoccerParallelEnv:
    """The parallel environment (PettingZoo's usual factory name)."""
    return SoccerParallelEnv(**kwargs)


__all__ = ["MENU", "SoccerParallelEnv", "parallel_env"]
