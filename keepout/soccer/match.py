"""A soccer match: two teams of tactics on the engine, refereed, decision by decision.

Each robot runs its own control stack on the engine (:class:`~keepout.engine.Engine`: every
robot's tracker, ERRT and trapezoidal motion in one compiled frame) and one tactic, chosen
by a fixed assignment (plays come in part 2). Each decision: the engine folds in the camera
frames that arrived; every tactic reads its robot's :class:`~keepout.soccer.tactics.
RobotView` (built from that robot's own tracker and its own filter of the ball only,
mirrored into the team's frame for the away team) and writes the robot's row of the
engine's command record; the engine runs the frames to the next decision, the kicker and
dribbler acting inside its physics loop (its ball hook) and the soccer referee
(:func:`~keepout.soccer.referee.soccer_referee`) checking the true state after each frame.
A goal restarts from kick-off, the conceding team kicking.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np

from keepout.control.tracker import predict_mean_into
from keepout.engine import BallFilterConfig, Engine, controllers_for
from keepout.engine.ball import ball_extrapolate_into
from keepout.engine.command import CommandRecord
from keepout.sim.config import WorldConfig
from keepout.soccer.field import FieldPreset, mirror
from keepout.soccer.referee import Call, restart_spot, soccer_referee
from keepout.soccer.tactics import Order, RobotView, Status, Tactic, make_tactic
from keepout.soccer.view import GameState
from keepout.soccer.world import SoccerWorld

#: The ball's rolling deceleration on the floor (``ball.xml``), m/s^2, which the views' ball
#: filters predict with: the engine's measured default.
ROLLING_DECELERATION = BallFilterConfig().rolling_deceleration
#: A kick-off ends, and play begins, once the true ball is this far (m) from the centre spot
#: (the kicker has touched it) or this long (s) after the kick-off was set (keepout's
#: choices: the referee's "ball in play" once it has moved, and a limit for a kick never
#: taken).
KICKOFF_MOVED, KICKOFF_LIMIT = 0.05, 10.0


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


@numba.njit(cache=True)
def view_arrays(means: np.ndarray, times: np.ndarray, own_row: int, rows: np.ndarray,
                time: float, command_times: np.ndarray, commands: np.ndarray, n_commands: int,
                response: np.ndarray, ball_mean: np.ndarray, ball_state: np.ndarray,
                deceleration: float, i: int, n_home: int, away: bool) -> tuple:
    """A robot's view arrays from its tracker's stacked arrays (every robot seen, ``rows``
    their rows in the world's order) and its ball filter, in one compiled call (a decision
    builds ten of them): ``(pose, velocity, ball, ball_velocity, teammates, opponents)``
    in its team's frame -- its own state predicted through the commands in flight
    (:meth:`Tracker.predicted_own_state`), every other robot's mean at constant velocity
    (:meth:`Tracker.extrapolated_state`), the ball rolled (:meth:`Engine.ball`), all
    mirrored (:func:`~keepout.soccer.field.mirror`) for the away team."""
    own = np.empty(6)
    predict_mean_into(means, times, own_row, time, command_times, commands, n_commands,
                      response, own)
    ball = np.empty(4)
    ball_extrapolate_into(ball_mean, ball_state, time, deceleration, ball)
    n = rows.shape[0]
    xy = np.empty((n, 2))
    for k in range(n):
        r = rows[k]
        dt = max(time - times[r], 0.0)
        xy[k, 0] = means[r, 0] + dt * means[r, 3]
        xy[k, 1] = means[r, 1] + dt * means[r, 4]
    xy[i, 0], xy[i, 1] = own[0], own[1]
    if not away:
        return (own[:3].copy(), own[3:5].copy(), ball[:2].copy(), ball[2:4].copy(),
                xy[:n_home], xy[n_home:].copy())
    pose = -own[:3]
    pose[2] = np.pi - np.mod(-own[2], 2 * np.pi)
    return pose, -own[3:5], -ball[:2], -ball[2:4], -xy[n_home:], -xy[:n_home]


def _team(specs: Sequence[str]) -> list[str]:
    return [s.strip() for s in specs if s.strip()]


class Match:
    """Home against away on one soccer world.

    Args:
        home, away: each robot's tactic as play text (``"goalie"``, ``"shoot Aim"``).
        field: a field preset or its name; ``kinds``: the robots' kind (omni or diff).
        config: the sensing (a realism preset's world), or ``realism``: the preset's name
            or a TOML file (:mod:`keepout.realism`); ``seed``: all randomness.
        decision_frames: camera frames between decisions (1: every frame, 30 Hz).
    """

    def __init__(self, home: Sequence[str], away: Sequence[str], *,
                 field: str | FieldPreset = "2002", config: WorldConfig | None = None,
                 seed: int = 0, kinds: str = "omni", seconds: float = 60.0,
                 poses: dict | None = None, ball: Sequence[float] | None = None,
                 decision_frames: int = 1, realism: str | Path | None = None) -> None:
        from keepout.realism import resolve_realism

        _, config = resolve_realism(realism, config, "Match")
        if decision_frames < 1:
            raise ValueError(f"decision_frames must be at least 1, got {decision_frames}")
        self.home_specs, self.away_specs = _team(home), _team(away)
        if not self.home_specs:
            raise ValueError("the home team needs at least one robot (a tactic each)")
        self.tactics: list[Tactic] = [make_tactic(s) for s in self.home_specs + self.away_specs]
        self.world = SoccerWorld([kinds] * len(self.home_specs), [kinds] * len(self.away_specs),
                                 field=field, config=config, seed=seed, time_limit=seconds,
                                 poses=poses, ball_position=ball)
        self.seed = seed
        self.decision_frames = decision_frames
        self.controllers = controllers_for(self.world, [seed, 3])
        self.engine = Engine(self.world, self.controllers, referee=soccer_referee.address,
                             referee_params=self.world.task_params,
                             ball_filter=BallFilterConfig(
                                 rolling_deceleration=ROLLING_DECELERATION))
        if self.engine.referee_params is not self.world.task_params:
            raise AssertionError("the engine copied the task's parameter array")
        self.world.use_record(self.engine.record)
        #: each robot's name, whether it plays away, and its index in its team
        self._who = [(name, i >= self.world.n_home,
                      i if i < self.world.n_home else i - self.world.n_home)
                     for i, name in enumerate(self.world.robot_names)]
        self.statuses = [Status.RUNNING] * len(self.tactics)
        self.orders = [Order() for _ in self.tactics]
        self.result = MatchResult()
        #: the team taking the kick-off under way ("home", "away"), None in play; a match
        #: set up from given poses or ball starts in play
        self.kicking: str | None = "home" if poses is None and ball is None else None
        self.kickoff_time = 0.0
        self.last_call = int(Call.NONE)

    def game_state(self, home: bool) -> GameState:
        """The referee's state from one team's side: a kick-off until the ball has moved,
        then play (the referee calls no free kicks or penalties: a ball out or stuck is put
        back in play at once)."""
        if self.kicking is None:
            return GameState.PLAY
        ours = (self.kicking == "home") == home
        return GameState.OUR_KICKOFF if ours else GameState.THEIR_KICKOFF

    # -- views and orders --------------------------------------------------------------------
    def view(self, i: int, time: float) -> RobotView | None:
        """Robot ``i``'s view from its own tracker (team frame), None before it sees
        itself and the ball."""
        world, engine = self.world, self.engine
        name, away, index = self._who[i]
        tracker = self.controllers[i].tracker
        if not engine.ball_status[i, 1] or not tracker.has(name):
            return None
        rows = tracker.layout(world.robot_names)
        if rows is None:  # not every robot seen yet: one at a time
            return self._first_view(i, time)
        arrays = view_arrays(
            tracker.means, tracker.times, tracker.row(name), rows, time,
            tracker.command_times, tracker.commands, tracker.n_commands,
            tracker.response_numbers, engine.ball_means[i], engine.ball_status[i],
            engine.ball_filter.rolling_deceleration, i, world.n_home, away)
        return RobotView(*arrays, index, int(world.kicks[i]), world.preset, time)

    def _first_view(self, i: int, time: float) -> RobotView:
        """:meth:`view` while the robot's tracker has not seen every robot yet (those it
        has not seen are left out)."""
        world = self.world
        name, away, index = self._who[i]
        tracker = self.controllers[i].tracker
        own = tracker.predicted_own_state(time)
        ball = self.engine.ball(i, time)
        xy = np.array([tracker.extrapolated_state(n, time)[:2] if tracker.has(n)
                       else np.full(2, np.nan) for n in world.robot_names])
        xy[i] = own[:2]
        home, rest = xy[:world.n_home], xy[world.n_home:]
        mates, opponents = (rest, home) if away else (home, rest)
        opponents = opponents[np.isfinite(opponents).all(axis=1)]
        pose, velocity = own[:3].copy(), own[3:5].copy()
        ball_xy, ball_v = ball[:2].copy(), ball[2:4].copy()
        if away:
            pose, mates, opponents = mirror(pose), mirror(mates), mirror(opponents)
            velocity, ball_xy, ball_v = -velocity, mirror(ball_xy), -ball_v
        return RobotView(pose, velocity, ball_xy, ball_v, mates, opponents, index,
                         int(world.kicks[i]), world.preset, time)

    def tracked_positions(self, i: int, time: float) -> np.ndarray:
        """(n_robots, 2) every robot's position (field frame, m) as robot ``i``'s tracker
        has it at ``time``, NaN for a robot it has not seen; its own row its own prediction."""
        world, tracker = self.world, self.controllers[i].tracker
        rows = tracker.layout(world.robot_names)
        if rows is None:  # not every robot seen yet: one at a time
            xy = np.array([tracker.extrapolated_state(n, time)[:2] if tracker.has(n)
                           else np.full(2, np.nan) for n in world.robot_names])
        else:  # every robot's mean at constant velocity, as extrapolated_state does
            dt = np.maximum(time - tracker.times[rows], 0.0)[:, None]
            xy = tracker.means[rows, :2] + dt * tracker.means[rows, 3:5]
        if tracker.has(world.robot_names[i]):
            xy[i] = tracker.predicted_own_state(time)[:2]
        return xy

    def _write(self, i: int, order: Order, record: CommandRecord | None = None) -> None:
        record = self.engine.record if record is None else record
        away = self._who[i][1]
        if order.mode == "pose":
            x, y, heading = order.x, order.y, order.heading
            if away:  # as :func:`~keepout.soccer.field.mirror` turns a heading
                x, y = -x, -y
                heading = None if heading is None else float(
                    np.pi - np.mod(-np.float64(heading), 2 * np.pi))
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
        """One decision and the frames to the next; returns the referee's call."""
        world, engine = self.world, self.engine
        engine.sense()
        self.decide(world.time)
        world.prepare_ball_handling()
        _, call = engine.advance(self.decision_frames)
        self._act(call, world.time)
        if self.kicking is not None and call not in (Call.GOAL_WEST, Call.GOAL_EAST) and (
                float(np.hypot(*world.true_ball()[:2])) > KICKOFF_MOVED
                or world.time - self.kickoff_time >= KICKOFF_LIMIT):
            self.kicking = None  # the ball is in play
        self.last_call = int(call)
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
        self.kicking, self.kickoff_time = ("home" if kicking_home else "away"), time
        seeds = np.random.SeedSequence([self.seed, 5, len(self.result.goals)]).spawn(
            len(self.controllers))
        for controller, seed in zip(self.controllers, seeds, strict=True):
            controller.reset(np.random.default_rng(seed))
        self.engine.reset()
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


def evaluation_trial(offence, defence, rng: np.random.Generator, time_limit: float,
                     config: WorldConfig | None = None) -> bool:
    """The evaluation harness's trial (:data:`keepout.soccer.evaluation.TrialFn`): two
    attackers running ``offence`` against one defender running ``defence`` from the
    kick-off, seen through ``config`` (default the thesis's sensing); True when the
    attackers score within ``time_limit`` s."""
    from keepout.soccer.match_plays import play_trial

    return play_trial(offence, defence, rng, time_limit, world=config)


__all__ = ["Match", "MatchResult", "evaluation_trial"]
