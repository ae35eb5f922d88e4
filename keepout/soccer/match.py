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

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np
from numba.typed import List

from keepout.compiled import entry_point
from keepout.control.errt import ERRTConfig
from keepout.control.tracker import predict_mean_into
from keepout.engine import BallFilterConfig, Engine, controllers_for
from keepout.engine.ball import ball_extrapolate_into
from keepout.engine.command import CommandMode, CommandRecord
from keepout.sim.config import WorldConfig
from keepout.soccer.field import FieldPreset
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
#: each robot's navigator draws this many refills' worth of random numbers at once
#: (:attr:`~keepout.control.errt.ERRTConfig.pool_blocks`: the same plans; ten robots
#: replanning every frame otherwise send the compiled frames back to Python for a refill
#: about one frame in three)
POOL_BLOCKS = 8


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
def views_into(trackers, rows: np.ndarray, n_commands: np.ndarray, time: float,  # noqa: ANN001
               ball_means: np.ndarray, ball_status: np.ndarray, deceleration: float,
               n_home: int, first: int, last: int, poses: np.ndarray, velocities: np.ndarray,
               balls: np.ndarray, ball_velocities: np.ndarray, robots: np.ndarray,
               seen: np.ndarray, ready: np.ndarray) -> None:
    """Robots ``first`` to ``last - 1``'s view arrays in one compiled call (a decision
    builds every robot's at once), from each robot's tracker (``trackers[i]``, its
    :class:`~keepout.control.tracker.TrackerArrays`; ``rows[i, k]`` its row of the world's
    robot ``k``, -1 before it has seen it) and its ball filter. Row ``i`` of each output, in
    robot ``i``'s team frame: its own state predicted through the commands in flight
    (:meth:`Tracker.predicted_own_state`), the ball rolled (:meth:`Engine.ball`), and
    ``robots[i]`` every robot on a fixed axis, its team's first then the opponents, each in
    team order (an opponent's slot never moves), at constant velocity from its mean
    (:meth:`Tracker.extrapolated_state`), NaN with ``seen`` False for one not seen yet; all
    mirrored (:func:`~keepout.soccer.field.mirror`) for the away team. ``ready[i]``: the
    robot has seen itself and the ball (else its row is left as it was)."""
    n = rows.shape[1]
    n_away = n - n_home
    own = np.empty(6)
    ball = np.empty(4)
    for i in range(first, last):
        a = trackers[i]
        own_row = rows[i, i]
        ready[i] = ball_status[i, 1] != 0.0 and own_row >= 0
        if not ready[i]:
            continue
        predict_mean_into(a.means, a.times, own_row, time, a.command_times, a.commands,
                          n_commands[i], a.response, own)
        ball_extrapolate_into(ball_means[i], ball_status[i], time, deceleration, ball)
        away = i >= n_home
        for k in range(n):
            slot = (k - n_home if k >= n_home else k + n_away) if away else k
            r = rows[i, k]
            if k == i:
                x, y = own[0], own[1]
            elif r >= 0:
                dt = max(time - a.times[r], 0.0)
                x, y = a.means[r, 0] + dt * a.means[r, 3], a.means[r, 1] + dt * a.means[r, 4]
            else:
                x, y = math.nan, math.nan
            if away:
                x, y = -x, -y
            robots[i, slot, 0], robots[i, slot, 1] = x, y
            seen[i, slot] = k == i or r >= 0
        if away:
            poses[i, 0], poses[i, 1] = -own[0], -own[1]
            poses[i, 2] = np.pi - np.mod(-own[2], 2 * np.pi)
            velocities[i, 0], velocities[i, 1] = -own[3], -own[4]
            balls[i, 0], balls[i, 1] = -ball[0], -ball[1]
            ball_velocities[i, 0], ball_velocities[i, 1] = -ball[2], -ball[3]
        else:
            poses[i, 0], poses[i, 1], poses[i, 2] = own[0], own[1], own[2]
            velocities[i, 0], velocities[i, 1] = own[3], own[4]
            balls[i, 0], balls[i, 1] = ball[0], ball[1]
            ball_velocities[i, 0], ball_velocities[i, 1] = ball[2], ball[3]


def _team(specs: Sequence[str]) -> list[str]:
    return [s.strip() for s in specs if s.strip()]


class _ViewArrays:
    """The arrays :func:`views_into` writes, for ``n`` robots, and each robot's view of
    them (rows and slices: a view reads its arrays, it holds no copy)."""

    def __init__(self, n: int) -> None:
        self.poses, self.velocities = np.empty((n, 3)), np.empty((n, 2))
        self.balls, self.ball_velocities = np.empty((n, 2)), np.empty((n, 2))
        self.robots, self.seen = np.empty((n, n, 2)), np.zeros((n, n), dtype=np.bool_)
        self.ready = np.zeros(n, dtype=np.bool_)
        self.held: list[RobotView] = []

    def view(self, i: int, match: Match, time: float) -> RobotView:
        """Robot ``i``'s view of these arrays."""
        world = match.world
        _, away, index = match._who[i]
        mine = len(world.robot_names) - world.n_home if away else world.n_home
        return RobotView(self.poses[i], self.velocities[i], self.balls[i],
                         self.ball_velocities[i], self.robots[i, :mine], self.robots[i, mine:],
                         index, int(world.kicks[i]), world.preset, time, self.seen[i, :mine],
                         self.seen[i, mine:])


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
        self.controllers = controllers_for(self.world, [seed, 3],
                                           errt_config=ERRTConfig(pool_blocks=POOL_BLOCKS))
        self.engine = Engine(self.world, self.controllers, referee=soccer_referee.address,
                             referee_params=self.world.task_params,
                             ball_filter=BallFilterConfig(
                                 rolling_deceleration=ROLLING_DECELERATION))
        if self.engine.referee_params is not self.world.task_params:
            raise AssertionError("the engine copied the task's parameter array")
        self.world.use_record(self.engine.record)
        n = len(self.controllers)
        #: what the views read of the trackers (:meth:`_view_inputs`)
        self._bundles = [c.tracker.arrays() for c in self.controllers]
        self._tracker_arrays = List(self._bundles)
        self._rows = np.full((n, n), -1, dtype=np.int64)
        self._layouts: list[np.ndarray | None] = [None] * n
        self._n_commands = np.zeros(n, dtype=np.int64)
        self._kick_limit = self.world.handling.kick_limit
        self._views_into = None  # views_into's entry point (:meth:`_fill`)
        self._decision_arrays: _ViewArrays | None = None  # :meth:`_decision_views`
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
        return self._views(time, i, i + 1)[i]

    def views(self, time: float) -> list[RobotView | None]:
        """Every robot's :meth:`view`, built in one compiled call (what a decision reads)."""
        return self._views(time, 0, len(self.controllers))

    def _views(self, time: float, first: int, last: int) -> list[RobotView | None]:
        """Robots ``first`` to ``last - 1``'s views (None for the others), from
        :func:`views_into` into fresh arrays (a view stays as it was when built)."""
        n = len(self.controllers)
        arrays = _ViewArrays(n)
        self._fill(arrays, time, first, last)
        return [arrays.view(i, self, time) if first <= i < last and arrays.ready[i] else None
                for i in range(n)]

    def _decision_views(self, time: float) -> list[RobotView | None]:
        """:meth:`views` for :meth:`decide`: the same arrays and views every decision,
        written over in place (the tactics read their view during their step only), so a
        decision builds no array and no view."""
        arrays = self._decision_arrays
        if arrays is None:
            arrays = self._decision_arrays = _ViewArrays(len(self.controllers))
            arrays.held = [arrays.view(i, self, time) for i in range(len(self.controllers))]
        self._fill(arrays, time, 0, len(self.controllers))
        kicks = self.world.kicks
        out: list[RobotView | None] = []
        for view, ready, count in zip(arrays.held, arrays.ready.tolist(), kicks.tolist(),
                                      strict=True):
            if ready:
                view.kicks, view.time = int(count), time
            out.append(view if ready else None)
        return out

    def _fill(self, arrays: _ViewArrays, time: float, first: int, last: int) -> None:
        """:func:`views_into` for robots ``first`` to ``last - 1`` into ``arrays``."""
        engine = self.engine
        rows, n_commands = self._view_inputs()
        a = arrays
        args = (self._tracker_arrays, rows, n_commands, float(time), engine.ball_means,
                engine.ball_status, float(engine.ball_filter.rolling_deceleration),
                self.world.n_home, first, last, a.poses, a.velocities, a.balls,
                a.ball_velocities, a.robots, a.seen, a.ready)
        if self._views_into is None:  # the arguments' types never change: type them once
            self._views_into = entry_point(views_into, *args)
        self._views_into(*args)

    def _view_inputs(self) -> tuple[np.ndarray, np.ndarray]:
        """What :func:`views_into` reads of the trackers: each one's arrays (kept in a typed
        list, replaced when a tracker has replaced them), its rows of the world's robots and
        its commands in flight."""
        names = self.world.robot_names
        rows, held, n_commands = self._rows, self._layouts, self._n_commands
        for i, controller in enumerate(self.controllers):
            tracker = controller.tracker
            bundle = tracker.arrays()
            if bundle is not self._bundles[i]:
                self._tracker_arrays[i] = self._bundles[i] = bundle
            layout = tracker.layout(names)
            if layout is None:  # not every robot seen yet
                rows[i] = [tracker.row(k) if tracker.has(k) else -1 for k in names]
            elif layout is not held[i]:
                rows[i] = layout
            held[i] = layout
            n_commands[i] = tracker.n_commands
        return rows, n_commands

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
        """``order`` as robot ``i``'s row of the record, in one write (the record's three
        setters a decision cost some 6 us a robot), turned to the field frame for away."""
        record = self.engine.record if record is None else record
        kick = min(order.kick_speed, self._kick_limit)
        mode = order.mode
        if mode == "pose":
            x, y, heading = order.x, order.y, order.heading
            if self._who[i][1]:  # away: as :func:`~keepout.soccer.field.mirror` turns a
                # heading (Python's float % is numpy's floored mod, to the bit)
                x, y = -x, -y
                heading = None if heading is None else math.pi - (-heading) % (2 * math.pi)
            record.command(i, CommandMode.POSE, x=x, y=y, heading=heading,
                           kick_speed=kick, dribble=order.dribble)
        elif mode == "velocity":
            sign = -1.0 if self._who[i][1] else 1.0
            record.command(i, CommandMode.VELOCITY, vx=sign * order.vx, vy=sign * order.vy,
                           omega=order.omega, kick_speed=kick, dribble=order.dribble)
        else:
            record.command(i, CommandMode.STOP, kick_speed=kick, dribble=order.dribble)

    # -- the frame ---------------------------------------------------------------------------
    def decide(self, time: float) -> None:
        """Every robot's tactic, at decision rate (here every frame)."""
        for i, (tactic, view) in enumerate(zip(self.tactics, self._decision_views(time),
                                               strict=True)):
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
