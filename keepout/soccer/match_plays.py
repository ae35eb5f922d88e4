"""Plays on the match: each team's :class:`~keepout.soccer.execution.PlayExecutor` drives its
robots' real tactics (issue 21), and the evaluation trial of §7.3.2 built on it.

:class:`MatchTeam` is one team's :class:`~keepout.soccer.tactic_adapter.TeamSide` on a
:class:`~keepout.soccer.match.Match`: its robots' own tracked views (each robot's tactic
reads its own), their orders written (mirrored for the away team) into the command record,
and the team's :class:`~keepout.soccer.view.TeamView` that the predicates, the opponent roles
and the playbook read. That view is a fusion of the team's robots' views, keepout's reading
of "the team's view": each robot's own estimate of itself; the ball and its velocity the
mean of every robot's own ball filter; each opponent the mean of the estimates of the robots
that have seen it (an opponent no robot has seen is left out); the game state the referee's
(:meth:`~keepout.soccer.match.Match.game_state`: kick-off until the ball moves, then play);
the possession history from that fused view, cleared at each kick-off.

:class:`PlayMatch` is a match whose decisions come, for each team, from one play run over
and over (:class:`RepeatedPlay`: what the evaluation's trial asks) or from a playbook
(:class:`~keepout.soccer.strategy.TeamStrategy`: select, execute, adapt). Goals reach the
running plays as referee events (succeeded for the scorers, failed for the others), and each
team's robots take quick, likely shots opportunistically (:class:`~keepout.soccer.
opportunism.MatchShots`) unless ``opportunism`` is False (for both, or per team: home, away).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from keepout.engine.command import CommandRecord
from keepout.sim.config import WorldConfig
from keepout.soccer.execution import (
    Decision,
    ExecutorConfig,
    PlayExecutor,
    RefereeEvent,
    ShotEvaluator,
    TacticFactory,
)
from keepout.soccer.field import mirror
from keepout.soccer.match import Match
from keepout.soccer.match_playbook import MatchPlaybook
from keepout.soccer.opportunism import MatchShots
from keepout.soccer.play import Play, Result
from keepout.soccer.referee import Call
from keepout.soccer.strategy import TeamStrategy
from keepout.soccer.tactic_adapter import real_factory
from keepout.soccer.tactics import Order, RobotView
from keepout.soccer.view import FieldGeometry, Possession, TeamView, possession_now

#: How many past decisions of possession the team view keeps (1 s at 30 Hz).
HISTORY = 30


class MatchTeam:
    """One team of a match, robots by team index (home: 0.., away: 0..)."""

    def __init__(self, match: Match, home: bool) -> None:
        self.match = match
        self.home = home
        self.offset = 0 if home else match.world.n_home
        self.size = match.world.n_home if home else match.world.n_away
        preset = match.world.preset
        self.geometry = FieldGeometry(preset.length, preset.width, preset.goal_width)
        self.history: list[Possession] = []
        self._views: list[RobotView | None] = []
        self._views_time = None

    def robot_view(self, robot: int) -> RobotView | None:
        """The robot's own tracked view now (built once a decision: every role's cost, the
        tactics and the shots read the same one)."""
        time = self.match.world.time
        if time != self._views_time:  # every robot's at once (one compiled call)
            self._views, self._views_time = self.match.views(time), time
        return self._views[self.offset + robot]

    def write(self, robot: int, order: Order, commands: CommandRecord) -> None:
        self.match._write(self.offset + robot, order, commands)

    def opponents_seen(self, robot: int) -> np.ndarray:
        """(m, 2) the opponents as the robot's tracker has them, team frame, NaN rows for
        those it has not seen (by the opponents' team index)."""
        match = self.match
        xy = match.tracked_positions(self.offset + robot, match.world.time)
        n_home = match.world.n_home
        return xy[n_home:] if self.home else mirror(xy[:n_home])

    def team_view(self) -> TeamView | None:
        """The team's fused view (see the module); None until every robot sees."""
        views = [self.robot_view(r) for r in range(self.size)]
        if any(v is None for v in views):
            return None
        own = np.array([v.position for v in views])
        ball = np.mean([v.ball for v in views], axis=0)
        ball_velocity = np.mean([v.ball_velocity for v in views], axis=0)
        seen = np.stack([self.opponents_seen(r) for r in range(self.size)])
        known = np.isfinite(seen).all(axis=2)  # (robots, opponents)
        counts = known.sum(axis=0)
        total = np.where(known[..., None], seen, 0.0).sum(axis=0)
        opponents = total[counts > 0] / counts[counts > 0, None]
        self.history.append(possession_now(ball, own, opponents, self.geometry))
        del self.history[:-HISTORY]
        return TeamView(ball, ball_velocity, own, opponents, tuple(self.history),
                        game_state=self.match.game_state(self.home), field=self.geometry)


class RepeatedPlay:
    """One play over and over: a fresh executor whenever the play ends."""

    def __init__(self, play: Play, factory: TacticFactory, field_robots: Sequence[int],
                 config: ExecutorConfig | None = None,
                 shots: ShotEvaluator | None = None) -> None:
        self.play, self.factory, self.field_robots = play, factory, tuple(field_robots)
        self.config, self.shots = config, shots
        self.executor = self._fresh()

    def _fresh(self) -> PlayExecutor:
        return PlayExecutor(self.play, self.factory, self.field_robots, self.config,
                            self.shots)

    def decide(self, view: TeamView, time: float, commands: CommandRecord,
               event: RefereeEvent | None = None) -> Decision:
        decision = self.executor.decide(view, time, commands, event)
        if decision.result is not None:
            self.executor = self._fresh()
        return decision


#: What a team of a :class:`PlayMatch` runs: one play, or a playbook over the match.
TeamPlan = Play | MatchPlaybook

_GOAL_EVENTS = {Call.GOAL_EAST: (RefereeEvent.GOAL_FOR, RefereeEvent.GOAL_AGAINST),
                Call.GOAL_WEST: (RefereeEvent.GOAL_AGAINST, RefereeEvent.GOAL_FOR)}


class PlayMatch(Match):
    """A match whose teams each run a play over and over, or a playbook (``plays``: home,
    away). ``results`` keeps every play that ended: (time, team, play, result, reason).
    ``config`` is the executors', ``world`` the sensing (:class:`Match`'s ``config``)."""

    def __init__(self, plays: tuple[TeamPlan, TeamPlan], n_home: int, n_away: int,
                 config: ExecutorConfig | None = None, *, world: WorldConfig | None = None,
                 opportunism: bool | tuple[bool, bool] = True, **kwargs) -> None:
        super().__init__(["none"] * n_home, ["none"] * n_away, config=world, **kwargs)
        self.plays = plays
        self.config = config or ExecutorConfig()
        self.teams = (MatchTeam(self, home=True), MatchTeam(self, home=False))
        self.factories = tuple(real_factory(team) for team in self.teams)
        takes = (opportunism, opportunism) if isinstance(opportunism, bool) else opportunism
        self.shots = tuple(MatchShots(team) if take else None
                           for team, take in zip(self.teams, takes, strict=True))
        self.strategies = [self._strategy(k) for k in range(2)]
        self.decisions: list[Decision | None] = [None, None]
        self.results: list[tuple[float, str, str, Result, str]] = []
        self._events: list[RefereeEvent | None] = [None, None]

    def _strategy(self, k: int) -> RepeatedPlay | TeamStrategy:
        plan, robots = self.plays[k], range(self.teams[k].size)
        if isinstance(plan, MatchPlaybook):
            return TeamStrategy(plan, self.factories[k], robots, self.config, self.shots[k])
        if not isinstance(plan, Play):
            raise TypeError(f"a team runs a Play or a MatchPlaybook, got {type(plan).__name__}")
        return RepeatedPlay(plan, self.factories[k], robots, self.config, self.shots[k])

    def decide(self, time: float) -> None:
        """Each team's play decides, told of a goal since its last decision; a team that
        cannot see yet stops (and hears of the goal once it sees)."""
        record = self.engine.record
        if self.last_call in _GOAL_EVENTS:
            self._events = list(_GOAL_EVENTS[Call(self.last_call)])
            self.last_call = int(Call.NONE)
        for k, team in enumerate(self.teams):
            view = team.team_view()
            if view is None:
                for robot in range(team.size):
                    team.write(robot, Order(), record)
                continue
            event, self._events[k] = self._events[k], None
            decision = self.strategies[k].decide(view, time, record, event)
            self.decisions[k] = decision
            if decision.result is not None:
                self.results.append((time, "home" if k == 0 else "away", decision.play,
                                     decision.result, decision.reason))

    def kickoff(self, kicking_home: bool, time: float) -> None:
        super().kickoff(kicking_home, time)
        for team in getattr(self, "teams", ()):
            team.history.clear()
            team._views_time = None  # the trackers started afresh


def trial_match(offence: Play, defence: Play, rng: np.random.Generator, time_limit: float,
                **kwargs) -> PlayMatch:
    """The match of one evaluation trial: two attackers (home, kicking off) running
    ``offence`` against one defender running ``defence``. The attackers take opportunistic
    shots; the defender does not (Table 7.7's defences are fixed behaviours: ``brick``
    "does not move")."""
    if not time_limit > 0:
        raise ValueError(f"time_limit must be > 0 s, got {time_limit}")
    seed = int(rng.integers(2 ** 31))
    kwargs.setdefault("opportunism", (True, False))
    return PlayMatch((offence, defence), 2, 1, seed=seed, seconds=time_limit, **kwargs)


def run_trial(match: PlayMatch,
              on_frame: Callable[[PlayMatch], None] | None = None) -> bool:
    """Step ``match`` to the first goal or the time limit (``on_frame(match)`` after each
    step); True when home scored."""
    while True:
        call = match.step()
        if on_frame is not None:
            on_frame(match)
        if call in (Call.GOAL_EAST, Call.GOAL_WEST):
            return call == Call.GOAL_EAST
        if call == Call.TIME_UP:
            return False


def play_trial(offence: Play, defence: Play, rng: np.random.Generator, time_limit: float,
               **kwargs) -> bool:
    """One trial (:func:`trial_match`); True when home scores within ``time_limit`` s."""
    return run_trial(trial_match(offence, defence, rng, time_limit, **kwargs))
