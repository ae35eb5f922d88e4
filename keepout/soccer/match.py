"""A soccer match: two teams of tactics on the soccer world, refereed, frame by frame.

Each robot runs its own control stack (:class:`~keepout.control.agent.Agent`: its own
tracker, ERRT, trapezoidal motion) and one tactic, chosen by a fixed assignment (plays come
in part 2). Each frame: every agent folds in the camera frames that arrived; its tactic
reads the robot's :class:`~keepout.soccer.tactics.RobotView` (built from that agent's
tracker only, mirrored into the team's frame for the away team) and writes the robot's row
of the command record; the agent drives to the record's target (or holds its velocity); the
world steps one frame, the kicker and dribbler acting inside the physics loop; the referee
checks the true state. A goal restarts from kick-off, the conceding team kicking.

The control runs on per-robot Agents behind :class:`Controllers` (one ``Agent.step`` per
robot per frame): the engine's N-robot compiled frame can take its place when it lands.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from keepout.control.agent import Agent, UnreachableTargetWarning
from keepout.control.motion import drive_wheels
from keepout.engine.command import CommandMode
from keepout.sim.config import WorldConfig
from keepout.soccer.field import FieldPreset, mirror
from keepout.soccer.referee import Call, restart_spot
from keepout.soccer.tactics import Order, RobotView, Status, Tactic, make_tactic
from keepout.soccer.world import SoccerWorld


@dataclass
class MatchResult:
    """The score (home, away), the goals' times (s) and the referee's other calls."""

    home: int = 0
    away: int = 0
    goals: list[tuple[float, str]] = field(default_factory=list)
    calls: list[tuple[float, str]] = field(default_factory=list)
    duration: float = 0.0

    def __str__(self) -> str:
        return f"home {self.home} - {self.away} away after {self.duration:.1f} s"


def _team(specs: Sequence[str]) -> list[str]:
    return [s.strip() for s in specs if s.strip()]


class Controllers:
    """Every robot's Agent: the frame's targets in, wheel speeds out."""

    def __init__(self, world: SoccerWorld, seed: int) -> None:
        self.world = world
        self.agents = {name: Agent(name, world.kind(name), world.config, world.field,
                                   np.random.default_rng([seed, 3, i]))
                       for i, name in enumerate(world.robot_names)}

    def reset(self, seed: int) -> None:
        for i, agent in enumerate(self.agents.values()):
            agent.reset(np.random.default_rng([seed, 3, i]))

    def observe(self, observations: Sequence) -> None:
        for agent in self.agents.values():
            for observation in observations:
                agent.tracker.observe(observation)

    def wheels(self, time: float) -> dict[str, np.ndarray]:
        """Each robot's wheel speeds for its row of the command record."""
        out = {}
        array = self.world.record.array
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UnreachableTargetWarning)
            for i, (name, agent) in enumerate(self.agents.items()):
                row = array[i]
                mode = int(row["mode"])
                if mode == CommandMode.VELOCITY and agent.tracker.has(name):
                    theta = float(agent.tracker.predict_own(time).state[2])
                    c, s = math.cos(theta), math.sin(theta)
                    vx, vy = float(row["vx"]), float(row["vy"])
                    body = np.array([c * vx + s * vy, -s * vx + c * vy, float(row["omega"])])
                    wheels, executed = np.empty(len(agent.kind.wheel_matrix)), np.empty(3)
                    drive_wheels(body, agent.kind.wheel_matrix, agent.kind.wheel_pinv,
                                 agent.kind.max_wheel_speed, wheels, executed)
                    agent.tracker.record_command(time, executed)
                    out[name] = wheels
                    continue
                if mode == CommandMode.POSE:
                    x, y = self.world.field.half_length, self.world.field.half_width
                    target = (min(max(float(row["x"]), -x), x), min(max(float(row["y"]), -y), y))
                    heading = None if math.isnan(row["heading"]) else float(row["heading"])
                    agent.set_target(target, heading)
                else:
                    agent.set_target(None)
                out[name] = agent.step((), time)
        return out


class Match:
    """Home against away on one soccer world.

    Args:
        home, away: each robot's tactic as play text (``"goalie"``, ``"shoot Aim"``).
        field: a field preset or its name; ``kinds``: the robots' kind (omni or diff).
        config: the sensing (a realism preset's world); ``seed``: all randomness.
    """

    def __init__(self, home: Sequence[str], away: Sequence[str], *,
                 field: str | FieldPreset = "2002", config: WorldConfig | None = None,
                 seed: int = 0, kinds: str = "omni", seconds: float = 60.0,
                 poses: dict | None = None, ball: Sequence[float] | None = None) -> None:
        self.home_specs, self.away_specs = _team(home), _team(away)
        if not self.home_specs:
            raise ValueError("the home team needs at least one robot (a tactic each)")
        self.tactics: list[Tactic] = [make_tactic(s) for s in self.home_specs + self.away_specs]
        self.world = SoccerWorld([kinds] * len(self.home_specs), [kinds] * len(self.away_specs),
                                 field=field, config=config, seed=seed, time_limit=seconds,
                                 poses=poses, ball_position=ball)
        self.seed = seed
        self.controllers = Controllers(self.world, seed)
        self.statuses = [Status.RUNNING] * len(self.tactics)
        self.orders = [Order() for _ in self.tactics]
        self.result = MatchResult()
        self._observations: list = []

    # -- views and orders --------------------------------------------------------------------
    def view(self, i: int, time: float) -> RobotView | None:
        """Robot ``i``'s view from its own tracker (team frame), None before it sees
        itself and the ball."""
        world = self.world
        name = world.robot_names[i]
        tracker = self.controllers.agents[name].tracker
        ball = tracker.ball(time)
        if not tracker.has(name) or ball is None:
            return None
        away = i >= world.n_home
        own = tracker.predict_own(time).state
        team = world.names_away if away else world.names_home
        others = world.names_home if away else world.names_away

        def where(n: str) -> np.ndarray:
            if n == name:
                return own[:2]
            return tracker.extrapolate(n, time).state[:2] if tracker.has(n) \
                else np.full(2, np.nan)

        mates = np.array([where(n) for n in team]).reshape(-1, 2)
        opponents = np.array([where(n) for n in others]).reshape(-1, 2)
        opponents = opponents[np.isfinite(opponents).all(axis=1)]
        pose, velocity = own[:3].copy(), own[3:5].copy()
        ball_xy, ball_v = ball.state[:2].copy(), ball.state[2:4].copy()
        if away:
            pose, mates, opponents = mirror(pose), mirror(mates), mirror(opponents)
            velocity, ball_xy, ball_v = -velocity, mirror(ball_xy), -ball_v
        return RobotView(pose, velocity, ball_xy, ball_v, mates, opponents,
                         team.index(name), int(world.kicks[i]), world.preset, time)

    def _write(self, i: int, order: Order) -> None:
        record, away = self.world.record, i >= self.world.n_home
        if order.mode == "pose":
            x, y, heading = order.x, order.y, order.heading
            if away:
                x, y = -x, -y
                heading = None if heading is None else float(mirror([0, 0, heading])[2])
            record.go_to(i, x, y, heading)
        elif order.mode == "velocity":
            sign = -1.0 if away else 1.0
            record.hold_velocity(i, sign * order.vx, sign * order.vy, order.omega)
        else:
            record.stop(i)
        limit = self.world.handling.kick_limit
        record.kick(i, min(order.kick_speed, limit))
        record.dribble(i, order.dribble)

    # -- the frame ---------------------------------------------------------------------------
    def decide(self, time: float) -> None:
        """Every robot's tactic, at decision rate (here every frame)."""
        for i, tactic in enumerate(self.tactics):
            view = self.view(i, time)
            order = Order()
            if view is not None:
                self.statuses[i] = tactic.step(view, order)
            self.orders[i] = order
            self._write(i, order)

    def step(self) -> int:
        """One frame; returns the referee's call."""
        world = self.world
        time = world.time
        self.controllers.observe(self._observations)
        self.decide(time)
        wheels = self.controllers.wheels(time)
        self._observations = world.step_frame(wheels)
        call = world.referee(world.time)
        self._act(call, world.time)
        return call

    def _act(self, call: int, time: float) -> None:
        world, result = self.world, self.result
        if call in (Call.GOAL_WEST, Call.GOAL_EAST):
            scorer = "away" if call == Call.GOAL_WEST else "home"
            if scorer == "home":
                result.home += 1
            else:
                result.away += 1
            result.goals.append((time, scorer))
            self.kickoff(kicking_home=scorer == "away", time=time)
        elif call in (Call.OUT, Call.STUCK):
            spot = restart_spot(world.true_ball(), world.preset.half_length,
                                world.preset.half_width, world.true_poses(), 0.15)
            result.calls.append((time, Call(call).name.lower()))
            world.place(ball=spot, time=time)

    def kickoff(self, kicking_home: bool, time: float) -> None:
        """Everyone to kick-off positions, the ball to the centre; trackers and tactics
        start afresh (the robots were carried there)."""
        world = self.world
        world.place(world.kickoff_poses(kicking_home), ball=(0.0, 0.0), time=time)
        self.controllers.reset(self.seed + len(self.result.goals))
        self._observations = []
        self.tactics = [make_tactic(s) for s in self.home_specs + self.away_specs]

    def play(self, on_frame: Callable[[Match], None] | None = None,
             stop_when: Callable[[Match], bool] | None = None) -> MatchResult:
        """Frames until time is up (or ``stop_when``); the result."""
        while True:
            call = self.step()
            if on_frame is not None:
                on_frame(self)
            if call == Call.TIME_UP or (stop_when is not None and stop_when(self)):
                break
        self.result.duration = self.world.time
        return self.result


__all__ = ["Controllers", "Match", "MatchResult"]
