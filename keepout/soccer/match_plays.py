"""Plays on the match: each team's :class:`~keepout.soccer.execution.PlayExecutor` drives its
robots' real tactics (issue 21), and the evaluation trial of §7.3.2 built on it.

:class:`MatchTeam` is one team's :class:`~keepout.soccer.tactic_adapter.TeamSide` on a
:class:`~keepout.soccer.match.Match`: its robots' own tracked views, their orders written
(mirrored for the away team) into the command record, and the team's
:class:`~keepout.soccer.view.TeamView` assembled from those views. :class:`PlayMatch` is a
match whose decisions come from one play per team, a play that ends without a goal being
started again on the same play (what the evaluation's trial asks).
"""

from __future__ import annotations

import numpy as np

from keepout.engine.command import CommandRecord
from keepout.sim.config import WorldConfig
from keepout.soccer.execution import Decision, ExecutorConfig, PlayExecutor
from keepout.soccer.match import Match
from keepout.soccer.play import Play
from keepout.soccer.referee import Call
from keepout.soccer.tactic_adapter import real_factory
from keepout.soccer.tactics import Order, RobotView
from keepout.soccer.view import FieldGeometry, Possession, TeamView, possession_now


class MatchTeam:
    """One team of a match, robots by team index (home: 0.., away: 0..)."""

    def __init__(self, match: Match, home: bool) -> None:
        self.match = match
        self.offset = 0 if home else match.world.n_home
        self.size = match.world.n_home if home else match.world.n_away
        preset = match.world.preset
        self.geometry = FieldGeometry(preset.length, preset.width, preset.goal_width)
        self.history: list[Possession] = []

    def robot_view(self, robot: int) -> RobotView | None:
        return self.match.view(self.offset + robot, self.match.world.time)

    def write(self, robot: int, order: Order, commands: CommandRecord) -> None:
        self.match._write(self.offset + robot, order, commands)

    def team_view(self) -> TeamView | None:
        """The team's view from its robots' own views (each robot's own estimate of itself,
        the first robot's of the ball and the opponents); None until every robot sees."""
        views = [self.robot_view(r) for r in range(self.size)]
        if any(v is None for v in views):
            return None
        first = views[0]
        own = np.array([v.position for v in views])
        self.history.append(possession_now(first.ball, own, first.opponents, self.geometry))
        return TeamView(first.ball, first.ball_velocity, own, first.opponents,
                        tuple(self.history[-30:]), field=self.geometry)


class PlayMatch(Match):
    """A match whose teams each run one play, over and over (``plays``: home, away;
    ``config`` the executors', ``world`` the sensing: :class:`Match`'s ``config``)."""

    def __init__(self, plays: tuple[Play, Play], n_home: int, n_away: int,
                 config: ExecutorConfig | None = None, *, world: WorldConfig | None = None,
                 **kwargs) -> None:
        super().__init__(["none"] * n_home, ["none"] * n_away, config=world, **kwargs)
        self.plays = plays
        self.config = config or ExecutorConfig()
        self.teams = (MatchTeam(self, home=True), MatchTeam(self, home=False))
        self.factories = tuple(real_factory(team) for team in self.teams)
        self.executors = [self._executor(k) for k in range(2)]
        self.decisions: list[Decision | None] = [None, None]

    def _executor(self, k: int) -> PlayExecutor:
        return PlayExecutor(self.plays[k], self.factories[k], range(self.teams[k].size),
                            self.config)

    def decide(self, time: float) -> None:
        """Each team's play decides; a team that cannot see yet stops."""
        record = self.engine.record
        for k, team in enumerate(self.teams):
            view = team.team_view()
            if view is None:
                for robot in range(team.size):
                    team.write(robot, Order(), record)
                continue
            decision = self.executors[k].decide(view, time, record)
            self.decisions[k] = decision
            if decision.result is not None:  # ended without a goal: the same play again
                self.executors[k] = self._executor(k)


def play_trial(offence: Play, defence: Play, rng: np.random.Generator, time_limit: float,
               **kwargs) -> bool:
    """Two attackers (home, kicking off) running ``offence`` against one defender running
    ``defence``; True when home scores within ``time_limit`` s."""
    if not time_limit > 0:
        raise ValueError(f"time_limit must be > 0 s, got {time_limit}")
    seed = int(rng.integers(2 ** 31))
    match = PlayMatch((offence, defence), 2, 1, seed=seed, seconds=time_limit, **kwargs)
    while True:
        call = match.step()
        if call in (Call.GOAL_EAST, Call.GOAL_WEST):
            return call == Call.GOAL_EAST
        if call == Call.TIME_UP:
            return False
