"""One keepout trial on the full stack: world, two control agents, two players.

Each frame, each side folds the arrived camera frames into its own tracker; at a decision
point it builds the 7-D state from *its own view* (own robot predicted to when its next
command lands, the opponent extrapolated from its latent estimate) and lets its player pick
an action point; its agent plans with ERRT and sends wheel commands through the command
delay line. The referee judges the true state after the frame.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numba
import numpy as np

from keepout.compiled import entry_point
from keepout.control.agent import RobotController
from keepout.control.tracker import extrapolate_mean_into, predict_mean_into
from keepout.engine import Engine
from keepout.learning.grawolf import GraWoLF, act_kernel
from keepout.learning.policy import Decision
from keepout.learning.policy import Learner as Player
from keepout.learning.tiles import tiles_kernel
from keepout.seeding import spawned_generators
from keepout.sim import World, WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.geometry import (
    STATE_DIMS,
    action_coordinates,
    decision_geometry,
    make_tile_coder,
    navigation_target,
    unit_offsets,
)
from keepout.task.rules import (
    OUTCOMES,
    PAYOFFS,
    Outcome,
    discounted_return,
    keepout_referee,
    referee_params,
)

ATTACKER, DEFENDER = "attacker", "defender"
SIDES = (ATTACKER, DEFENDER)
_SIDE_ROW = {side: i for i, side in enumerate(SIDES)}  # each side's row in the engine
_XY_VELOCITY = np.array([0, 1, 3, 4])  # [x, y, vx, vy] of a tracked [x, y, theta, vx, vy, omega]
_NO_TILES = np.zeros((0, 0), dtype=np.int64)  # a side's tiles before its first decision
_UNIFORM_BLOCK = 64  # uniforms drawn at once for a compiled learner (two a decision)


@dataclass
class SideView:
    """What one side knows and chose at its latest decision (for recordings and logs)."""

    state: np.ndarray | None = None  # the 7-D features
    inputs: np.ndarray | None = None  # (n_actions, 8) the features with each action appended
    attacker: np.ndarray | None = None  # the attacker's position in this view, m
    tiles: np.ndarray | None = None  # (n_actions, tilings) active tiles at the last decision
    points: np.ndarray | None = None  # (n_actions, 2) action points in this view, m
    action: int | None = None
    probabilities: np.ndarray | None = None
    target: np.ndarray | None = None
    entropies: list[float] = field(default_factory=list)
    decisions: int = 0


@dataclass(frozen=True)
class TrialResult:
    """Attributes: outcome; duration (s); the attacker's discounted reward; decisions per
    side; each side's mean policy entropy (nats) over its decisions."""

    outcome: Outcome
    duration: float
    attacker_return: float
    decisions: dict[str, int]
    mean_entropy: dict[str, float]


FrameHook = Callable[["Trial"], None]


@numba.njit(cache=True)
def decision_tiles(
    land: float,
    means: np.ndarray,
    times: np.ndarray,
    own_row: int,
    opponent_row: int,
    command_times: np.ndarray,
    commands: np.ndarray,
    n_commands: int,
    response: np.ndarray,
    own_is_attacker: bool,
    line_factor: float,
    offsets: np.ndarray,
    coordinates: np.ndarray,
    state: np.ndarray,
    points: np.ndarray,
    inputs: np.ndarray,
    attacker_xy: np.ndarray,
    previous: np.ndarray,
    tile_ints: np.ndarray,
    tile_floats: np.ndarray,
    tile_words: np.ndarray,
    table_size: np.uint64,
) -> tuple[np.ndarray, bool]:
    """One side's decision inputs in one compiled call (each side decides ten times a
    second): :meth:`Trial.view` from the tracker's arrays (own robot predicted to ``land``,
    the opponent extrapolated), :func:`decision_geometry` into ``state``, ``points`` and
    ``inputs``, the attacker's position, then the active tiles and whether they equal
    ``previous`` (empty before the side's first decision). What :meth:`Trial.state` and
    ``TileCoder.tiles`` do."""
    own, opponent = np.empty(6), np.empty(6)
    predict_mean_into(means, times, own_row, land, command_times, commands, n_commands, response,
                      own)
    extrapolate_mean_into(means, times, opponent_row, land, opponent)
    mine = np.array([own[0], own[1], own[3], own[4]])
    theirs = np.array([opponent[0], opponent[1], opponent[3], opponent[4]])
    attacker, defender = (mine, theirs) if own_is_attacker else (theirs, mine)
    decision_geometry(attacker, defender, line_factor, offsets, coordinates, state, points,
                      inputs)
    attacker_xy[0], attacker_xy[1] = attacker[0], attacker[1]
    tiles = tiles_kernel(inputs, tile_ints, tile_floats, tile_words, table_size)
    unchanged = previous.shape == tiles.shape
    if unchanged:
        for i in range(tiles.shape[0]):
            for j in range(tiles.shape[1]):
                if tiles[i, j] != previous[i, j]:
                    return tiles, False
    return tiles, unchanged


@numba.njit(cache=True)
def decide(
    land: float, means: np.ndarray, times: np.ndarray, own_row: int, opponent_row: int,
    command_times: np.ndarray, commands: np.ndarray, n_commands: int, response: np.ndarray,
    own_is_attacker: bool, line_factor: float, offsets: np.ndarray, coordinates: np.ndarray,
    state: np.ndarray, points: np.ndarray, inputs: np.ndarray, attacker_xy: np.ndarray,
    previous: np.ndarray, tile_ints: np.ndarray, tile_floats: np.ndarray,
    tile_words: np.ndarray, table_size: np.uint64, uniforms: np.ndarray, cursor: int,
    limit_x: float, limit_y: float, act: tuple,
) -> tuple:
    """A compiled GraWoLF player's whole decision in one call: :func:`decision_tiles` (its
    arguments first); unless the tiles are unchanged, :func:`act_kernel` on them with the
    uniforms at ``cursor`` and ``act`` (:meth:`GraWoLF.act_arguments`), and the target of
    the chosen point (:func:`navigation_target`). Returns ``(tiles, unchanged, the
    act's result, target x, target y)``; with the tiles unchanged, the rest is zeros."""
    tiles, unchanged = decision_tiles(
        land, means, times, own_row, opponent_row, command_times, commands, n_commands,
        response, own_is_attacker, line_factor, offsets, coordinates, state, points, inputs,
        attacker_xy, previous, tile_ints, tile_floats, tile_words, table_size)
    if unchanged:
        return tiles, True, (0, False, np.empty(0), 0.0, 0, 0.0, 0.0, False, 0.0, 0.0), 0.0, 0.0
    result = act_kernel(tiles, uniforms[cursor], uniforms[cursor + 1], *act)
    x, y = navigation_target(points, result[0], attacker_xy, not own_is_attacker, limit_x,
                             limit_y)
    return tiles, False, result, x, y


def observe_frames(player: Player, frames: int, reward: float, dt: float, done: bool) -> None:
    """``frames - 1`` rewardless frames of ``dt`` then one paying ``reward`` (ending the
    trial when ``done``) reported to ``player``: a learner's :meth:`GraWoLF.observe_frames`
    in one call, any other player frame by frame."""
    if isinstance(player, GraWoLF):
        player.observe_frames(frames, reward, dt, done)
        return
    for _ in range(frames - 1):
        player.observe(0.0, dt)
    player.observe(reward, dt, done=done)


def start_poses(bearing: float, config: KeepoutConfig) -> dict[str, tuple[float, float, float]]:
    """Attacker ``start_distance`` from the centre at ``bearing``, defender half-way, both
    facing the centre and the attacker respectively (rad)."""
    u = np.array([np.cos(bearing), np.sin(bearing)])
    attacker = u * config.start_distance
    defender = attacker / 2
    return {
        ATTACKER: (*attacker, float(np.arctan2(-u[1], -u[0]))),
        DEFENDER: (*defender, float(bearing)),
    }


def max_start_distance(world: World) -> float:
    """Largest start distance that fits the field at every bearing, m."""
    kind = world.kind(ATTACKER)
    return min(world.field.half_length, world.field.half_width) - kind.radius


class KeepoutMatch:
    """A reusable arena for keepout trials: the world, the tile coder and the two robots'
    control agents stay; each trial resets the agents (trackers, waypoint caches) to new.
    One trial at a time: a trial in progress owns the world and the agents."""

    #: test hook: False decides through the objects' methods (``player.act``), not in one
    #: compiled call (the path the tests hold the compiled decision to)
    _compiled_decisions = True

    def __init__(self, config: KeepoutConfig | None = None,
                 world_config: WorldConfig | None = None) -> None:
        self.config = config if config is not None else KeepoutConfig()
        self.world = World(
            [(ATTACKER, self.config.attacker_kind), (DEFENDER, self.config.defender_kind)],
            config=world_config,
            ball=False,
            touch_pairs=[(ATTACKER, DEFENDER)],
        )
        if self.config.start_distance > max_start_distance(self.world):
            raise ValueError(
                f"start_distance {self.config.start_distance} m does not fit the field "
                f"(at most {max_start_distance(self.world):.3f} m)"
            )
        self.coder = make_tile_coder(self.config)
        world = self.world
        self.agents = {
            side: RobotController(side, world.kind(side), world.config, world.field)
            for side in SIDES
        }
        self.frames_per_decision = max(1, round(self.config.decision_period / self.world.frame_dt))
        touch = world.touch_sensors[frozenset(SIDES)]
        self.engine = Engine(world, [self.agents[side] for side in SIDES],
                             referee=keepout_referee.address,
                             referee_params=referee_params(self.config, touch))
        self._decisions: dict[str, tuple] = {}  # side: (its player, decide's entry point)
        from keepout.task.decision_loop import DecisionLoop  # (it builds on this module)

        self._loop = DecisionLoop(self)  # two learners' trials, decisions and frames compiled

    def decision_entry(self, side: str, player: GraWoLF, arguments: tuple) -> object:
        """:func:`decide`'s entry point (:func:`~keepout.compiled.entry_point`) for
        ``player``'s decisions as ``side`` in this match, resolved at its first with
        ``arguments``: the types of a decision's arguments are fixed by the match's
        configuration, the side's tracker and the player's own, so a player's decisions keep
        the types of its first, and skip numba's typing of some forty arguments (about
        4 us a decision). Resolved again when another player takes the side."""
        held = self._decisions.get(side)
        if held is None or held[0] is not player:
            held = self._decisions[side] = (player, entry_point(decide, *arguments))
        return held[1]

    def begin(self, seed: int | list[int]) -> Trial:
        """Start a trial; ``seed`` fixes the start, the camera and the planners' draws."""
        return Trial(self, seed)

    def run_trial(
        self,
        players: dict[str, Player],
        seed: int | list[int],
        on_frame: FrameHook | None = None,
    ) -> TrialResult:
        """Play one trial between two players (learners, frozen or scripted policies).

        A side decides every ``decision_period`` unless its active tiles are unchanged
        since its last decision (§6.4.2); its player then learns from the rewards and
        durations reported each frame. Two compiled learners with no hook play the trial,
        once its frames run compiled, in the decision loop's calls
        (:mod:`keepout.task.decision_loop`): the same trial, to the bit.
        """
        trial = self.begin(seed)
        for player in players.values():
            player.begin_episode()
        loop = self._loop if self._loop.takes(self, players, on_frame) else None
        while trial.outcome is None:
            trial.sense()
            if loop is not None and self.engine.compiled and all(map(trial.ready, SIDES)):
                loop.finish(trial, players)  # the rest of the trial in the loop's calls
                break
            for side in SIDES:
                if trial.decision_due(side):
                    trial.decide(side, players[side])
            frames, outcome = trial.run_frames(1 if on_frame else trial.frames_to_decision())
            for side in SIDES:
                if trial.views[side].action is not None:
                    reward = 0.0 if outcome is None else getattr(PAYOFFS[outcome], side)
                    observe_frames(players[side], frames, reward, trial.frame_dt,
                                   outcome is not None)
            if on_frame is not None:
                on_frame(trial)
        return trial.result()


class Trial:
    """One trial in progress, advanced a frame at a time by its driver (the trainer's
    :meth:`KeepoutMatch.run_trial`, or the PettingZoo environment)."""

    def __init__(self, match: KeepoutMatch, seed: int | list[int]) -> None:
        self.match = match
        self.config = config = match.config
        self.world = world = match.world
        # the children of SeedSequence(seed).spawn(6), each as default_rng makes it
        start_rng, camera_rng, *side_rngs = spawned_generators(seed, 2 + 2 * len(SIDES))
        self.bearing = float(start_rng.uniform(-np.pi, np.pi))
        world.reset(start_poses(self.bearing, config), seed=camera_rng)
        self.agents = match.agents
        self.player_rngs: dict[str, np.random.Generator] = {}
        for i, side in enumerate(SIDES):
            self.agents[side].reset(side_rngs[2 * i])
            self.player_rngs[side] = side_rngs[2 * i + 1]
        self.engine = match.engine
        self.engine.reset()
        # a compiled player's uniforms, drawn a block at a time from its generator
        self._uniforms = {side: np.empty(0) for side in SIDES}
        self._cursors = dict.fromkeys(SIDES, 0)
        self.views = {side: SideView() for side in SIDES}
        self.frame_dt = world.frame_dt
        self.outcome: Outcome | None = None
        self._since_decision = dict.fromkeys(SIDES, match.frames_per_decision)
        self._ready: set[str] = set()  # sides whose trackers have seen both robots
        margin = max(world.kind(side).radius for side in SIDES) + 0.01  # off the walls, m
        self._target_limit = (world.field.half_length - margin, world.field.half_width - margin)

    @property
    def time(self) -> float:
        return self.world.time

    def sense(self) -> None:
        """Fold the camera frames that have arrived into both trackers
        (:meth:`Engine.sense`). Once both sides are ready the engine's compiled frames fold
        them in at the end of each frame instead (so that an ``on_frame`` hook sees them a
        frame earlier)."""
        self.engine.sense()

    def ready(self, side: str) -> bool:
        """Whether ``side``'s tracker has seen both robots (it can form a state)."""
        if side in self._ready:
            return True
        tracker = self.agents[side].tracker
        if all(tracker.has(s) for s in SIDES):
            self._ready.add(side)
            return True
        return False

    def decision_due(self, side: str) -> bool:
        return self._since_decision[side] >= self.match.frames_per_decision and self.ready(side)

    def decision_taken(self, side: str) -> None:
        """Restart ``side``'s decision clock (whether or not it changed its action)."""
        self._since_decision[side] = 0

    def view(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """``[x, y, vx, vy]`` of attacker and defender as ``side``'s tracker sees them when
        its next command lands: its own robot predicted, the opponent extrapolated."""
        agent = self.agents[side]
        land = self.world.time + agent.command_latency
        own = agent.tracker.predicted_own_state(land)[_XY_VELOCITY]
        other = DEFENDER if side == ATTACKER else ATTACKER
        opponent = agent.tracker.extrapolated_state(other, land)[_XY_VELOCITY]
        return (own, opponent) if side == ATTACKER else (opponent, own)

    def state(self, side: str) -> np.ndarray:
        """The 7-D state features in ``side``'s own view."""
        view = self.views[side]
        attacker, defender = self.view(side)
        n = self.config.n_actions
        view.state = np.empty(STATE_DIMS)
        view.points = np.empty((n, 2))
        view.inputs = np.empty((n, STATE_DIMS + 1))
        decision_geometry(attacker, defender, self.config.line_factor, unit_offsets(n),
                          action_coordinates(n), view.state, view.points, view.inputs)
        view.attacker = attacker[:2]
        return view.state

    def decision_tiles(self, side: str) -> tuple[np.ndarray, bool]:
        """The active tiles of ``side``'s decision state, and whether they are those of its
        last decision (``views[side].tiles``): :meth:`state` and the match's tile coding
        in one compiled call, filling the same fields of the side's view."""
        return decision_tiles(*self._tile_arguments(side))

    def _tile_arguments(self, side: str) -> tuple:
        """:func:`decision_tiles`'s arguments for ``side`` now, with new arrays for the
        fields of its view that it fills."""
        view, agent = self.views[side], self.agents[side]
        tracker = agent.tracker
        n = self.config.n_actions
        view.state, view.points = np.empty(STATE_DIMS), np.empty((n, 2))
        view.inputs, view.attacker = np.empty((n, STATE_DIMS + 1)), np.empty(2)
        other = DEFENDER if side == ATTACKER else ATTACKER
        return (self.world.time + agent.command_latency, tracker.means, tracker.times,
                tracker.own_row, tracker.row(other), tracker.command_times, tracker.commands,
                tracker.n_commands, tracker.response_numbers, side == ATTACKER,
                self.config.line_factor, unit_offsets(n), action_coordinates(n), view.state,
                view.points, view.inputs, view.attacker,
                _NO_TILES if view.tiles is None else view.tiles, *self.match.coder.kernel_plan)

    def decide(self, side: str, player: Player) -> None:
        """``side``'s decision (when :meth:`decision_due`): the tiles of its state and,
        unless they are those of its last decision, its player's action and the move to its
        point (:meth:`decision_tiles`, ``player.act``, :meth:`choose`).

        A compiled :class:`GraWoLF` player in a fused match decides in one compiled call
        (:func:`decide`). It takes its two uniforms from a block drawn from its generator:
        the numbers its own draws would take, in the same order, so the trial is the same.
        """
        self.decision_taken(side)
        compiled = self.match._compiled_decisions and isinstance(player, GraWoLF)
        arguments = player.act_arguments() if compiled else None
        if arguments is None:  # (also when acting now is an error: the reference says so)
            tiles, unchanged = self.decision_tiles(side)
            if not unchanged:
                action = player.act(tiles, self.player_rngs[side])
                self.choose(side, action, getattr(player, "last_decision", None))
                self.views[side].tiles = tiles
            return
        uniforms, cursor = self._uniforms[side], self._cursors[side]
        if cursor == len(uniforms):  # (an unchanged decision may follow: store both)
            uniforms = self._uniforms[side] = self.player_rngs[side].random(_UNIFORM_BLOCK)
            cursor = self._cursors[side] = 0
        arguments = (*self._tile_arguments(side), uniforms, cursor, *self._target_limit,
                     arguments)
        tiles, unchanged, result, x, y = self.match.decision_entry(side, player, arguments)(
            *arguments)
        if unchanged:
            return
        self._cursors[side] = cursor + 2
        action = player.acted(tiles, result)
        self._chose(side, action, x, y, player.last_decision)
        self.views[side].tiles = tiles

    def choose(self, side: str, action: int, decision: Decision | None = None) -> np.ndarray:
        """Send ``side`` to action point ``action`` of its latest :meth:`state`; returns the
        navigation target (the defender's bisects the attacker and the point)."""
        view = self.views[side]
        if view.points is None:
            self.state(side)
        if not 0 <= action < self.config.n_actions:
            raise ValueError(f"action must lie in 0..{self.config.n_actions - 1}, got {action!r}")
        x, y = navigation_target(view.points, int(action), view.attacker, side == DEFENDER,
                                 *self._target_limit)
        return self._chose(side, action, x, y, decision)

    def _chose(self, side: str, action: int, x: float, y: float,
               decision: Decision | None) -> np.ndarray:
        """Send ``side`` to ``(x, y)`` for ``action`` (the record's write) and note it in
        its view; returns the target."""
        self.engine.record.go_to(_SIDE_ROW[side], x, y)
        view = self.views[side]
        view.action, view.target = int(action), np.array([x, y])
        view.probabilities = None if decision is None else decision.probabilities
        view.entropies.append(0.0 if decision is None else decision.entropy)
        view.decisions += 1
        return view.target

    def frames_to_decision(self) -> int:
        """Frames until the next decision falls due for either side (at least one)."""
        since, period = self._since_decision, self.match.frames_per_decision
        return max(1, period - max(since[ATTACKER], since[DEFENDER]))

    def advance(self) -> Outcome | None:
        """Both agents plan and command; the world runs one frame; the referee judges."""
        return self.run_frames(1)[1]

    def run_frames(self, frames: int) -> tuple[int, Outcome | None]:
        """Up to ``frames`` frames of :meth:`advance`, with no decisions between them (the
        engine runs them in one compiled call once both sides are ready); stops at the
        outcome. Returns how many ran and the outcome."""
        if frames < 1:
            raise ValueError(f"frames must be at least 1, got {frames}")
        ran = 0
        if self.outcome is None:
            ran, ruling = self.engine.advance(frames)
            self.outcome = OUTCOMES[ruling]
        since = self._since_decision
        since[ATTACKER] += ran
        since[DEFENDER] += ran
        return ran, self.outcome

    def result(self) -> TrialResult:
        if self.outcome is None:
            raise ValueError("the trial has not ended")
        views = self.views
        return TrialResult(
            outcome=self.outcome,
            duration=self.world.time,
            attacker_return=discounted_return(self.outcome, self.world.time, self.config),
            decisions={side: views[side].decisions for side in SIDES},
            mean_entropy={
                side: float(np.mean(views[side].entropies)) if views[side].entropies else 0.0
                for side in SIDES
            },
        )
