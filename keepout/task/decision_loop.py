"""A keepout trial's decision periods in one compiled call, for compiled learners and
frozen policies.

Trained, a trial spends most of its time in two compiled calls each decision period: each
side's decision (:func:`~keepout.task.trial.decide`) and the engine's frames
(:func:`~keepout.engine.frame.run_frames`). The Python round them (a learner's bookkeeping
after its act, the command record written and applied, each frame's reward and duration
handed to the learners) cost about as much again as the decisions. :func:`run_decisions`
does all of it in one call, period after period: both sides decide when due, their targets
go into the command record and their controllers' goals, the frames run, the learners'
pending steps take the frames' rewards and durations, and at the outcome each learns its
last step. A learner's per-trial numbers (its pending step, its counters, the last
decision's) live meanwhile in small arrays (:class:`SideArrays`, fields below) that
:class:`DecisionLoop` loads from the objects before and writes back after, so that every
public attribute and the training log read as after :meth:`KeepoutMatch.run_trial`'s
object path, to the bit (``tests/task/test_trial.py`` holds the two together).

The call stops, and resumes where it stopped, for what needs Python (:data:`STOPS`): the
engine's preparation of a frame (a random pool or the camera's noise to refill, a buffer to
grow), a learner's next block of uniforms or more room for its trace, the side views'
entropies buffer full, a target that a controller would clamp or refuse (its warning and
error are Python's), a robot's frame that failed.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from numba.experimental import structref

from keepout.compiled import BundleType, define_bundle, entry_point, numba_type
from keepout.control.agent import GOAL_HEADING, GOAL_HOLD, GOAL_MODE, GOAL_X, GOAL_Y, MODE_POSE
from keepout.engine.command import CommandMode
from keepout.engine.frame import run_frames
from keepout.learning.grawolf import GraWoLF, _step_kernel, epsilon_pick, pending_after
from keepout.learning.policy import Decision, GibbsPolicy, gibbs
from keepout.task import trial as trial_module
from keepout.task.geometry import (
    STATE_DIMS,
    action_coordinates,
    navigation_target,
    unit_offsets,
)
from keepout.task.rules import OUTCOMES, PAYOFFS
from keepout.task.trial import ATTACKER, DEFENDER, SIDES, Trial, decide, decision_tiles

# a side's numbers, the rows of SideArrays.reals: its learner's pending step (reward so far,
# its duration, the trial time it began), the running log-sum behind theta_bar, the last
# learning step's TD error and rates, the last decision's entropy and target (m)
(PENDING_REWARD, PENDING_DT, TIME, LOG_KEEP, TD_ERROR, DELTA, ALPHA, ENTROPY, TARGET_X,
 TARGET_Y) = range(10)
N_REALS = 10
# its counters, the rows of SideArrays.counts: the trace's length, updates, winning updates;
# whether it has acted this trial, the action in progress (-1: none), the last decision's
# action, whether it explored and the last step was winning; what the call did since the
# objects were last brought up to date (a step, a decision attempted, decisions taken,
# entropies buffered); the uniforms' cursor, frames since its last decision, the opponent's
# row in its tracker, whether Python aimed its last target (clamped, with a warning), whether
# it has chosen this trial (``tiles`` hold its last choice's; a learner's ACTED, a frozen
# policy's alone, which learns nothing)
(TRACE_LEN, UPDATES, WINNING_UPDATES, ACTED, ACTION, LAST_ACTION, EXPLORED, WINNING, STEPPED,
 VIEWED, DECISIONS, ENTROPIES, CURSOR, SINCE, OPPONENT_ROW, AIMED, TILED) = range(17)
N_COUNTS = 17
# a learner's settings, the rows of SideArrays.settings
EPSILON, GAMMA, LAM, TOLERANCE = range(4)
# the trial's numbers (``numbers``) and clock (``clock``)
LINE_FACTOR, LIMIT_X, LIMIT_Y, HALF_X, HALF_Y, FRAME_DT = range(6)
PERIOD, FRAMES_LEFT = range(2)

# why run_decisions returned (LoopStop.reason)
DONE, PREPARE, UNIFORMS, TRACE, AIM, FAILED, FLUSH = range(7)
STOPS = ("done", "prepare", "uniforms", "trace", "aim", "failed", "flush")
_GO = -1  # a decision that needs nothing of Python
_ENTROPY_CAPACITY = 128  # decisions' entropies held between two flushes
_POSE = int(CommandMode.POSE)
# a frozen policy's learner fields, and a learner's theta field (read-only, as a frozen
# policy's theta is: the two sides' bundles then have one type)
_NO_TABLE, _NO_SCHEDULES = np.zeros((0, 4)), np.zeros((4, 3))
_NO_TRACE, _NO_COEFFICIENTS = np.zeros(0, dtype=np.intp), np.zeros(0)
_NO_THETA = np.zeros(0)
_NO_THETA.flags.writeable = False


class LoopStop(NamedTuple):
    """Why :func:`run_decisions` returned (``reason``, one of :data:`STOPS`' indices), for
    which side (-1: none), the physics step it stopped at, frames run in the call, the
    referee's ruling (at ``DONE``), and a failed robot's frame (``FAILED``: the robot,
    which solve, ruckig's result; as :class:`~keepout.engine.frame.FrameRun`)."""

    reason: int
    side: int
    step: int
    frames: int
    ruling: int
    robot: int
    failed: int
    result: int


@structref.register
class SideArraysType(BundleType):
    """numba's type of :class:`SideArrays`."""


class SideArrays(structref.StructRefProxy):
    """One side's player and decision arrays as one argument: a learner's own (its
    parameter ``table``, trace entries ``trace_idx`` / ``trace_coef``, ``schedules``), its
    ``settings`` (:data:`EPSILON` ...), ``wolf_test`` and ``always_winning`` (the variant),
    its block of ``uniforms``, the side's ``reals`` and ``counts`` (the field constants
    above), the tiles of its last act, its probabilities, buffered ``entropies``, scratch
    for the view's ``state``, ``points``, ``inputs`` and ``attacker``; for a frozen policy
    (``frozen``) its ``theta`` (the learner's fields then empty, and a learner's
    ``theta``)."""


define_bundle(SideArrays, SideArraysType, (
    "table", "trace_idx", "trace_coef", "schedules", "settings", "wolf_test",
    "always_winning", "uniforms", "reals", "counts", "tiles", "pi", "entropies", "state",
    "points", "inputs", "attacker", "theta", "frozen",
))


@numba.njit(cache=True)
def side_arrays(table, trace_idx, trace_coef, schedules, settings, wolf_test,  # noqa: ANN001
                always_winning, uniforms, reals, counts, tiles, pi, entropies, state, points,
                inputs, attacker, theta, frozen) -> SideArrays:
    return SideArrays(table, trace_idx, trace_coef, schedules, settings, wolf_test,
                      always_winning, uniforms, reals, counts, tiles, pi, entropies, state,
                      points, inputs, attacker, theta, frozen)


@numba.njit(cache=True)
def _decide_side(s, e, step: int, i: int, p: SideArrays, numbers: np.ndarray,  # noqa: ANN001
                 offsets: np.ndarray, coordinates: np.ndarray, tile_ints: np.ndarray,
                 tile_floats: np.ndarray, tile_words: np.ndarray, table_size: np.uint64) -> int:
    """Side ``i``'s decision, as :meth:`Trial.decide` with :meth:`GraWoLF.acted` (a frozen
    policy: :meth:`GibbsPolicy.act`) and :meth:`Trial._chose`, then its target into the
    record and the controller's goal as :meth:`Engine.apply_record` and
    :meth:`RobotController.aim` put it. Returns ``_GO``, or why Python is wanted (after the
    decision): ``AIM``, a target the controller would clamp or refuse (left unwritten),
    ``TRACE``, no room for the next step's trace."""
    c, r = p.counts, p.reals
    tracked = e.robots[i].tracked
    learn = c[ACTED] != 0
    previous = p.tiles if c[TILED] else np.empty((0, 0), np.int64)
    land, cursor = step * s.physics_dt + e.latency[i], c[CURSOR]
    if p.frozen:
        tiles, unchanged = decision_tiles(
            land, tracked.means, tracked.times, e.own_row[i], c[OPPONENT_ROW],
            tracked.command_times, tracked.commands, e.n_commands[i], tracked.response, i == 0,
            numbers[LINE_FACTOR], offsets, coordinates, p.state, p.points, p.inputs,
            p.attacker, previous, tile_ints, tile_floats, tile_words, table_size)
        c[VIEWED] = 1
        if unchanged:
            return _GO
        pi, h = gibbs(p.theta, tiles)
        action, explored = epsilon_pick(pi, p.uniforms[cursor], p.uniforms[cursor + 1],
                                        p.settings[EPSILON])
        x, y = navigation_target(p.points, action, p.attacker, i == 1, numbers[LIMIT_X],
                                 numbers[LIMIT_Y])
    else:
        tiles, unchanged, result, x, y = decide(
            land, tracked.means, tracked.times, e.own_row[i], c[OPPONENT_ROW],
            tracked.command_times, tracked.commands, e.n_commands[i], tracked.response, i == 0,
            numbers[LINE_FACTOR], offsets, coordinates, p.state, p.points, p.inputs,
            p.attacker, previous, tile_ints, tile_floats, tile_words, table_size, p.uniforms,
            cursor, numbers[LIMIT_X], numbers[LIMIT_Y],
            (p.table, p.settings[EPSILON], learn, p.trace_idx, p.trace_coef, c[TRACE_LEN],
             r[LOG_KEEP], c[UPDATES], p.schedules, p.settings[GAMMA], p.settings[LAM],
             p.settings[TOLERANCE], p.wolf_test, p.always_winning, previous, c[ACTION],
             r[PENDING_REWARD], r[PENDING_DT], r[TIME]))
        c[VIEWED] = 1
        if unchanged:
            return _GO
        action, explored, pi, h, n_trace, log_keep, td, winning, delta, alpha = result
        c[TRACE_LEN], r[LOG_KEEP] = n_trace, log_keep
        if learn:
            c[UPDATES] += 1
            c[WINNING_UPDATES] += winning
            c[WINNING], c[STEPPED] = winning, 1
            r[TD_ERROR], r[DELTA], r[ALPHA] = td, delta, alpha
            r[TIME] += r[PENDING_DT]
        c[ACTED], c[ACTION] = 1, action
        r[PENDING_REWARD], r[PENDING_DT] = 0.0, 0.0
    c[CURSOR] += 2
    p.tiles[:, :] = tiles
    c[TILED], c[LAST_ACTION], c[EXPLORED] = 1, action, explored
    p.pi[:] = pi
    r[ENTROPY], r[TARGET_X], r[TARGET_Y] = h, x, y
    p.entropies[c[ENTROPIES]] = h
    c[ENTROPIES] += 1
    c[DECISIONS] += 1
    bounds = e.robots[i].arrays.bounds
    if not (abs(x) <= numbers[HALF_X] and abs(y) <= numbers[HALF_Y]
            and bounds[0] <= x <= bounds[1] and bounds[2] <= y <= bounds[3]):
        return AIM
    row = e.record[i]
    row["serial"] += 1
    row["mode"], row["x"], row["y"], row["heading"] = _POSE, x, y, math.nan
    goal = e.robots[i].arrays.goal
    goal[GOAL_MODE], goal[GOAL_X], goal[GOAL_Y] = MODE_POSE, x, y
    goal[GOAL_HEADING], goal[GOAL_HOLD] = math.nan, math.nan
    c[AIMED] = 0
    if learn and c[TRACE_LEN] + p.tiles.shape[1] > p.trace_idx.shape[0]:
        return TRACE
    return _GO


@numba.njit(cache=True)
def _observe(p: SideArrays, frames: int, reward: float, dt: float) -> None:
    """:meth:`GraWoLF.observe_frames` on the side's pending step (:func:`pending_after`)."""
    r = p.reals
    r[PENDING_REWARD], r[PENDING_DT] = pending_after(r[PENDING_REWARD], r[PENDING_DT], frames,
                                                     reward, dt, p.settings[GAMMA])


@numba.njit(cache=True)
def _learn_last(p: SideArrays) -> None:
    """The trial's last step (no bootstrap), then the learner's episode cleared, as
    :meth:`GraWoLF.observe_frames` with ``done``."""
    c, r = p.counts, p.reals
    n_trace, log_keep, td, winning, delta, alpha = _step_kernel(
        p.table, p.trace_idx, p.trace_coef, c[TRACE_LEN], r[LOG_KEEP], c[UPDATES],
        p.schedules, p.settings[GAMMA], p.settings[LAM], p.settings[TOLERANCE], p.wolf_test,
        p.always_winning, p.tiles, c[ACTION], np.empty((0, 0), np.int64), 0, False,
        r[PENDING_REWARD], r[PENDING_DT], r[TIME])
    r[LOG_KEEP] = log_keep
    c[UPDATES] += 1
    c[WINNING_UPDATES] += winning
    c[WINNING], c[STEPPED] = winning, 1
    r[TD_ERROR], r[DELTA], r[ALPHA] = td, delta, alpha
    c[TRACE_LEN], c[ACTED], c[ACTION] = 0, 0, -1
    r[PENDING_REWARD], r[PENDING_DT], r[TIME] = 0.0, 0.0, 0.0


@numba.njit(cache=True)
def run_decisions(s, e, step: int, attacker: SideArrays, defender: SideArrays,  # noqa: ANN001
                  clock: np.ndarray, numbers: np.ndarray, payoffs: np.ndarray,
                  offsets: np.ndarray, coordinates: np.ndarray, tile_ints: np.ndarray,
                  tile_floats: np.ndarray, tile_words: np.ndarray,
                  table_size: np.uint64) -> LoopStop:
    """Decision periods from physics step ``step`` until the outcome or a stop for Python
    (:data:`STOPS`), as :meth:`KeepoutMatch.run_trial`'s loop: each due side decides
    (:func:`_decide_side`), the frames up to the next decision run (:func:`run_frames`,
    ``clock[FRAMES_LEFT]`` of them), each side that has acted takes them
    (:func:`_observe`, the outcome's payoff on the last), and at the outcome each learns
    its last step. ``payoffs[ruling]`` holds the attacker's and the defender's payoff."""
    frames = 0
    while True:
        if clock[FRAMES_LEFT] == 0:  # a new decision period
            for i in range(2):
                p = attacker if i == 0 else defender
                c = p.counts
                if c[SINCE] < clock[PERIOD]:
                    continue
                if c[CURSOR] == p.uniforms.shape[0]:
                    return LoopStop(UNIFORMS, i, step, frames, 0, -1, 0, 0)
                if c[ENTROPIES] == p.entropies.shape[0]:
                    return LoopStop(FLUSH, i, step, frames, 0, -1, 0, 0)
                c[SINCE] = 0
                wanted = _decide_side(s, e, step, i, p, numbers, offsets, coordinates,
                                      tile_ints, tile_floats, tile_words, table_size)
                if wanted != _GO:
                    return LoopStop(wanted, i, step, frames, 0, -1, 0, 0)
            clock[FRAMES_LEFT] = max(1, clock[PERIOD] - max(attacker.counts[SINCE],
                                                            defender.counts[SINCE]))
        run = run_frames(s, e, clock[FRAMES_LEFT], step)
        step = run.step
        frames += run.frames
        if run.robot >= 0:
            return LoopStop(FAILED, -1, step, frames, 0, run.robot, run.failed, run.result)
        clock[FRAMES_LEFT] -= run.frames
        for i in range(2):
            p = attacker if i == 0 else defender
            p.counts[SINCE] += run.frames
            if run.frames and p.counts[ACTED]:
                _observe(p, run.frames, payoffs[run.ruling, i], numbers[FRAME_DT])
        if run.ruling:
            for i in range(2):
                p = attacker if i == 0 else defender
                if p.counts[ACTED]:
                    _learn_last(p)
            return LoopStop(DONE, -1, step, frames, run.ruling, -1, 0, 0)
        if clock[FRAMES_LEFT]:
            return LoopStop(PREPARE, -1, step, frames, 0, -1, 0, 0)


class _Side:
    """One side's arrays, kept from trial to trial, and its bundle (built again when its
    player or the player's trace arrays change)."""

    def __init__(self, n_actions: int, width: int) -> None:
        self.reals = np.zeros(N_REALS)
        self.counts = np.zeros(N_COUNTS, dtype=np.int64)
        self.tiles = np.zeros((n_actions, width), dtype=np.int64)
        self.pi = np.zeros(n_actions)
        self.entropies = np.zeros(_ENTROPY_CAPACITY)
        self.state, self.points = np.zeros(STATE_DIMS), np.zeros((n_actions, 2))
        self.inputs, self.attacker = np.zeros((n_actions, STATE_DIMS + 1)), np.zeros(2)
        self.uniforms = np.zeros(0)
        self.settings = np.zeros(4)
        self.player: GraWoLF | GibbsPolicy | None = None
        self.bundle: SideArrays | None = None
        self._key: tuple = ()
        self._build: object = None

    def arrays(self, player: GraWoLF | GibbsPolicy, block: int) -> SideArrays:
        """The bundle for ``player``, built again when an array it holds is new."""
        if len(self.uniforms) != block:
            self.uniforms = np.zeros(block)
        frozen = isinstance(player, GibbsPolicy)
        key = ((player, player.theta, self.uniforms) if frozen else
               (player, player._trace_idx, player._trace_coef, self.uniforms))
        if (self.bundle is None or len(key) != len(self._key)
                or any(a is not b for a, b in zip(key, self._key, strict=True))):
            if frozen:
                self.settings[:] = (player.epsilon, 1.0, 0.0, 0.0)
                learner = (_NO_TABLE, _NO_TRACE, _NO_COEFFICIENTS, _NO_SCHEDULES, self.settings,
                           False, False)
            else:
                cfg = player.config
                self.settings[:] = (cfg.epsilon, cfg.gamma, cfg.lam, cfg.trace_tolerance)
                learner = (player._table, player._trace_idx, player._trace_coef,
                           player._schedules, self.settings, player._wolf_test,
                           player._always_winning)
            arguments = (*learner, self.uniforms, self.reals, self.counts, self.tiles, self.pi,
                         self.entropies, self.state, self.points, self.inputs, self.attacker,
                         player.theta if frozen else _NO_THETA, frozen)
            if self._build is None:
                self._build = entry_point(side_arrays, *arguments)
            self.bundle, self._key, self.player = self._build(*arguments), key, player
        return self.bundle


class DecisionLoop:
    """:func:`run_decisions` for a :class:`KeepoutMatch`: the Python side that loads a
    trial's state into the arrays, answers the call's stops and brings the objects up to
    date after it."""

    def __init__(self, match) -> None:  # noqa: ANN001
        self.match = match
        config = match.config
        n = config.n_actions
        width = match.coder.tiles(np.zeros((n, STATE_DIMS + 1))).shape[1]
        self._sides = [_Side(n, width) for _ in SIDES]
        world = match.world
        self.clock = np.zeros(2, dtype=np.int64)
        self.clock[PERIOD] = match.frames_per_decision
        self.numbers = np.zeros(6)
        self.payoffs = np.zeros((len(OUTCOMES), 2))
        for ruling, outcome in enumerate(OUTCOMES):
            if outcome is not None:
                self.payoffs[ruling] = (PAYOFFS[outcome].attacker, PAYOFFS[outcome].defender)
        self._constants = (unit_offsets(n), action_coordinates(n), *match.coder.kernel_plan)
        self._line_factor = config.line_factor
        self._half = (world.field.half_length, world.field.half_width)
        self._run: tuple | None = None  # (the bundles' types, run_decisions's entry point)

    @staticmethod
    def takes(match, players: dict, on_frame: object) -> bool:  # noqa: ANN001
        """Whether a trial of ``players`` runs through the loop: two distinct players, each
        a learner of the compiled kind (a subclass may step otherwise) or a frozen policy
        over the whole table, no frame hook, the match's compiled decisions on."""
        attacker, defender = players[ATTACKER], players[DEFENDER]
        if on_frame is not None or not match._compiled_decisions or attacker is defender:
            return False
        size = int(match.coder.kernel_plan[-1])
        return all(type(p) is GraWoLF or (type(p) is GibbsPolicy and len(p.theta) >= size)
                   for p in (attacker, defender))

    def finish(self, trial: Trial, players: dict) -> None:
        """Play ``trial`` to its outcome from a decision period's start, its engine's
        frames compiled (both trackers have seen both robots)."""
        engine, world = trial.engine, trial.world
        block = trial_module._UNIFORM_BLOCK  # (read here: tests change it)
        sides = [self._load(trial, i, players[side], block) for i, side in enumerate(SIDES)]
        self.numbers[:] = (self._line_factor, *trial._target_limit, *self._half,
                           trial.frame_dt)
        self.clock[FRAMES_LEFT] = 0
        prepared = False
        try:
            while True:
                bundle = engine._current_bundle()
                stop = self._entry(engine, bundle, sides)(
                    engine.stepping, bundle, world.step_count, *sides, self.clock,
                    self.numbers, self.payoffs, *self._constants)
                world.step_count = stop.step
                if stop.frames:
                    engine._import()
                    prepared = False
                reason = stop.reason
                if reason == DONE:
                    trial.outcome = OUTCOMES[stop.ruling]
                    return
                if reason == PREPARE:
                    if prepared:
                        raise AssertionError("run_frames still needs Python after _prepare")
                    engine._prepare()
                    prepared = True
                elif reason == FAILED:
                    engine._fail(stop.robot, stop.failed, stop.result)
                else:
                    sides[stop.side] = self._answer(trial, stop.side, reason, block)
        finally:
            for i, side in enumerate(SIDES):
                self._store(trial, i, players[side])
            engine._import()  # the controllers' plans, now that their targets are set

    def _entry(self, engine, bundle, sides: list) -> object:  # noqa: ANN001
        types = (numba_type(bundle), numba_type(sides[0]), numba_type(sides[1]))
        if self._run is None or self._run[0] != types:
            self._run = (types, entry_point(
                run_decisions, engine.stepping, bundle, 0, *sides, self.clock, self.numbers,
                self.payoffs, *self._constants))
        return self._run[1]

    def _load(self, trial: Trial, i: int, player: GraWoLF | GibbsPolicy,
              block: int) -> SideArrays:
        """Side ``i``'s player and decision clock into its arrays."""
        held = self._sides[i]
        side = SIDES[i]
        learner = isinstance(player, GraWoLF)
        if learner and player._features is not None:
            player._reserve_trace(player._features.shape[1])  # what its next step reserves
        bundle = held.arrays(player, block)
        c, r = held.counts, held.reals
        c[:] = 0
        r[:] = 0.0
        c[ACTION] = -1
        tiles = trial.views[side].tiles
        if tiles is not None:
            c[TILED] = 1
            held.tiles[:] = tiles
        if learner:
            c[TRACE_LEN], c[UPDATES] = player._trace_len, player.updates
            c[WINNING_UPDATES], r[LOG_KEEP] = player.winning_updates, player._log_keep
            c[ACTION] = player._action
            if player._features is not None:
                c[ACTED] = 1
                r[PENDING_REWARD], r[PENDING_DT] = player._pending_reward, player._pending_dt
                r[TIME] = player._time
        c[SINCE] = trial._since_decision[side]
        c[OPPONENT_ROW] = trial.agents[side].tracker.row(DEFENDER if i == 0 else ATTACKER)
        uniforms, cursor = trial._uniforms[side], trial._cursors[side]
        if cursor < len(uniforms):  # a block the trial's own decisions began
            held.uniforms[:] = uniforms
            c[CURSOR] = cursor
        else:  # the block its next act would draw, drawn now: the side's generator draws
            trial.player_rngs[side].random(out=held.uniforms)  # nothing else meanwhile
            c[CURSOR] = 0
        return bundle

    def _answer(self, trial: Trial, i: int, reason: int, block: int) -> SideArrays:
        """What side ``i`` stopped the call for; returns its bundle (new if need be)."""
        held = self._sides[i]
        side = SIDES[i]
        player = held.player
        if reason == UNIFORMS:
            trial.player_rngs[side].random(out=held.uniforms)  # random(block)'s numbers
            held.counts[CURSOR] = 0
        elif reason == FLUSH:
            self._store(trial, i, player)
        elif reason == AIM:  # the record's write and the controller's checks, in Python
            engine = trial.engine
            engine.record.go_to(i, float(held.reals[TARGET_X]), float(held.reals[TARGET_Y]))
            engine.apply_record()
            held.counts[AIMED] = 1
        if held.counts[ACTED]:  # (TRACE, or an AIM after a step): what the next step reserves
            player._trace_len = int(held.counts[TRACE_LEN])
            player._reserve_trace(held.tiles.shape[1])
        return held.arrays(player, block)

    def _store(self, trial: Trial, i: int, player: GraWoLF | GibbsPolicy) -> None:
        """Side ``i``'s arrays back into its player, its view and its controller; what
        the call did since the last time is taken in once."""
        held = self._sides[i]
        side = SIDES[i]
        view, controller = trial.views[side], trial.agents[side]
        (trace_len, updates, winning_updates, acted, action, last_action, explored, winning,
         stepped, viewed, decisions, entropies, cursor, since, _, aimed,
         _) = held.counts.tolist()
        (reward, dt, time, log_keep, td, delta, alpha, entropy, x, y) = held.reals.tolist()
        learner = isinstance(player, GraWoLF)
        if learner:
            player.updates, player.winning_updates = updates, winning_updates
            player._log_keep, player._trace_len = log_keep, trace_len
        if stepped:
            player._last_step = (td, bool(winning), delta, alpha)
        if viewed:
            view.state, view.points = held.state.copy(), held.points.copy()
            view.inputs, view.attacker = held.inputs.copy(), held.attacker.copy()
        if decisions:
            pi = held.pi.copy()
            player.last_decision = Decision(last_action, pi, entropy, bool(explored))
            view.action, view.target, view.probabilities = last_action, np.array([x, y]), pi
            view.tiles = held.tiles.copy()
            view.decisions += decisions
            view.entropies.extend(held.entropies[:entropies].tolist())
            if not aimed:
                controller.target, controller.heading = np.array([x, y]), None
        if learner and acted:
            if decisions:
                player._features = view.tiles
            player._action = action
            player._pending_reward, player._pending_dt, player._time = reward, dt, time
        elif learner:
            player._clear_episode()
        trial._since_decision[side] = since
        trial._uniforms[side], trial._cursors[side] = held.uniforms.copy(), cursor
        held.counts[[STEPPED, VIEWED, DECISIONS, ENTROPIES]] = 0
