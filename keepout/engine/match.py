"""A match of N robots on the engine: the Python side of :mod:`keepout.engine.frame`.

A task plugs in with three things, in the shape of dm_control's ``composer.Task``:

* the arena: the :class:`~keepout.sim.world.World` it builds (robots, ball or not, MuJoCo
  contact sensors for the touches it rules on: ``touch_pairs``);
* a compiled referee over the true state and the sensors (:mod:`keepout.engine.referee`),
  with its parameters, given to :class:`Engine`;
* its own Python at decision rate around :meth:`Engine.advance`: start an episode
  (reset the world and the controllers, then :meth:`Engine.reset`), before each decision
  read the views (each robot's tracker, :meth:`Engine.ball`) and write the command record
  (:attr:`Engine.record`), and after each run of frames turn the ruling into rewards.

Each frame every robot runs its whole stack (its :class:`RobotController`, one per robot of
the world, in the world's order): until every robot's tracker has seen every robot the
frames run through the objects (:meth:`RobotController.step`, :meth:`World.step_frame`),
then as compiled calls of many frames (:func:`~keepout.engine.frame.run_frames`) that stop
only for a ruling, for what needs Python (a random pool or the camera's noise to refill, a
buffer to grow), or after the frames asked for (the next decision).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from operator import is_
from typing import NamedTuple

import numpy as np
from numba.typed import List

from keepout.compiled import entry_point, numba_type
from keepout.control.agent import RobotController
from keepout.engine.ball import BallFilterConfig, ball_extrapolate_into, ball_observe
from keepout.engine.command import CommandMode, CommandRecord
from keepout.engine.frame import (
    EngineArrays,
    RobotArrays,
    Stepping,
    engine_arrays,
    put_robot,
    robot_arrays,
    rule,
    run_frames,
)
from keepout.engine.referee import no_referee
from keepout.sim.camera import Camera
from keepout.sim.native import MJ_STEP1, MJ_STEP2
from keepout.sim.world import World


def controllers_for(world: World, seed: int | Sequence[int] | None = None,
                    **options: object) -> list[RobotController]:
    """One :class:`RobotController` per robot of ``world``, in its order, each knowing every
    other robot's radius and planning from its own Generator (spawned from ``seed``);
    ``options`` go to every controller (``errt_config``, ``tracker_config`` ...)."""
    names = world.robot_names
    radii = {name: world.kind(name).radius for name in names}
    seeds = np.random.SeedSequence(seed).spawn(len(names))
    return [RobotController(name, world.kind(name), world.config, world.field,
                            np.random.default_rng(s), radii=radii, **options)
            for name, s in zip(names, seeds, strict=True)]


_POSE, _VELOCITY = int(CommandMode.POSE), int(CommandMode.VELOCITY)  # the record's modes


class FramesRun(NamedTuple):
    """What :meth:`Engine.advance` did: frames run and the referee's ruling (0: none)."""

    frames: int
    ruling: int


class Engine:
    """N robots, each with its whole control stack, in one world, frame after frame.

    ``controllers`` holds one :class:`RobotController` per robot of ``world``, in its order.
    ``referee`` is a compiled referee's address (``cfunc.address``, default: none) and
    ``referee_params`` its parameters. ``ball_filter`` sets the views' ball filters.
    """

    #: test hook: True runs every frame through the objects, not only the first ones (the
    #: path the tests hold the compiled frames to)
    _objects_only = False

    def __init__(self, world: World, controllers: Sequence[RobotController], *,
                 referee: int | None = None, referee_params: Sequence[float] = (),
                 ball_filter: BallFilterConfig | None = None) -> None:
        names = tuple(c.name for c in controllers)
        if names != world.robot_names:
            raise ValueError(f"an engine needs one controller per robot in the world's order "
                             f"{list(world.robot_names)}, got {list(names)}")
        self.world = world
        self.controllers = tuple(controllers)
        n = len(controllers)
        self.record = CommandRecord(n)
        self.referee = no_referee.address if referee is None else int(referee)
        self.referee_params = np.ascontiguousarray(referee_params, dtype=float)
        self.ball_filter = ball_filter if ball_filter is not None else BallFilterConfig()
        self._ball_numbers = self.ball_filter.numbers(max(world.config.tracking_noise, 1e-4))
        self.ball_means = np.zeros((n, 4))
        self.ball_covariances = np.zeros((n, 4, 4))
        self.ball_status = np.zeros((n, 3))  # [time, seen, restarts], :mod:`.ball`
        self.n_commands = np.zeros(n, dtype=np.int64)
        self.last_seen = np.full(n, -math.inf)
        self.refill_after = np.zeros(n, dtype=np.int64)
        self.latency = np.array([c.command_latency for c in controllers])
        self.world_row = np.arange(n, dtype=np.int64)
        self.own_row = np.zeros(n, dtype=np.int64)
        self._buffers = [(np.empty(6), np.empty(len(c.kind.wheel_matrix)), np.empty(3))
                         for c in controllers]
        self._frame = np.empty(world.observations.rows.shape[1])  # the camera's, scratch
        self._robots: List | None = None  # each robot's RobotArrays, kept across episodes
        self._held: list = []  # what each was built from
        self._bundle: tuple | None = None  # engine_arrays(), and what it was built from
        self._run: tuple | None = None  # (the bundle's type, run_frames's entry point)
        self._put: tuple | None = None  # (its bundles' types, put_robot's entry point)
        self._build: object = None  # engine_arrays's entry point (its arguments' types hold)
        self._stale = True  # an array the bundle holds, or a counter, may have been replaced
        self._obstacles: list = []  # each controller's extra obstacles the bundle holds
        config = world.config
        self.stepping = Stepping(
            MJ_STEP1, MJ_STEP2, world.model_address, world.data_address, world.steps_per_frame,
            config.physics_dt, world.commands.delay_steps, world.observations.delay_steps,
            world.capture_offset, Camera.BLOCK, world.camera.drop_probability, self.referee,
            world.has_ball)
        self.reset()

    # -- episodes ------------------------------------------------------------------------

    def reset(self) -> None:
        """A new episode: call after resetting the world and the controllers."""
        self._observations: list = []
        self._compiled = False
        self._fresh = True  # the robots' rows in their trackers are to be read again
        self._stale = True
        self.ball_status[:] = 0.0
        self.record.clear()

    @property
    def compiled(self) -> bool:
        """Whether the frames run as compiled calls (every robot's tracker has seen every
        robot): what a task's own compiled loop round :func:`run_frames` waits for."""
        return self._compiled

    # -- views ---------------------------------------------------------------------------

    def ball(self, robot: int, time: float | None = None) -> np.ndarray | None:
        """Robot ``robot``'s view of the ball ``[x, y, vx, vy]`` (m, m/s), carried to
        ``time`` (default: the world's now); None before it has seen it."""
        if not self.ball_status[robot, 1]:
            return None
        out = np.empty(4)
        ball_extrapolate_into(self.ball_means[robot], self.ball_status[robot],
                              self.world.time if time is None else time,
                              self.ball_filter.rolling_deceleration, out)
        return out

    # -- frames --------------------------------------------------------------------------

    def sense(self) -> None:
        """Fold the camera frames that have arrived into every robot's tracker (while the
        frames run through the objects; compiled frames fold them in themselves)."""
        if self._compiled:
            return
        self._stale = True  # the trackers may replace their arrays
        world = self.world
        for observation in self._observations:
            for i, controller in enumerate(self.controllers):
                tracker = controller.tracker
                seen_before = tracker.last_observation_time
                tracker.observe(observation)
                if (observation.ball is not None
                        and (seen_before is None or observation.time > seen_before)):
                    ball_observe(self.ball_means[i], self.ball_covariances[i],
                                 self.ball_status[i], observation.time, observation.ball,
                                 self._ball_numbers)
        self._observations = []
        if all(c.tracker.layout(world.robot_names) is not None for c in self.controllers):
            self._compiled = not self._objects_only
            if self._compiled:  # what the first compiled frame would stop for at once (its
                self._prepare()  # navigators' first pools, the opponents' radii)

    def advance(self, frames: int = 1) -> FramesRun:
        """Up to ``frames`` frames (stopping at a ruling), each robot executing its row of
        the command record. Call :meth:`sense` before each decision."""
        if frames < 1:
            raise ValueError(f"frames must be at least 1, got {frames}")
        self.apply_record()
        done = 0
        while done < frames:
            if not self._compiled:
                if done:
                    self.sense()
                if not self._compiled:
                    ruling = self._object_frame()
                    done += 1
                    if ruling:
                        return FramesRun(done, ruling)
                    continue
            ran, ruling = self._compiled_frames(frames - done)
            done += ran
            if ruling:
                return FramesRun(done, ruling)
        return FramesRun(done, 0)

    def apply_record(self) -> None:
        """Hand each row of the command record written since the last frame to its
        controller (which checks a target against its robot's reach); :meth:`advance` does
        this first."""
        record = self.record
        if not record.written:
            return
        written = record.written
        # every row at once when most were written (a decision writes every robot's)
        rows = record.array.tolist() if 2 * len(written) > len(record) else None
        for i in sorted(written) if len(written) > 1 else written:
            controller = self.controllers[i]
            mode, x, y, heading, vx, vy, omega, *_ = (  # COMMAND_DTYPE's order
                record.array[i].item() if rows is None else rows[i])
            if mode == _POSE:  # (the record's writes checked x, y are finite)
                controller.aim(x, y, None if math.isnan(heading) else heading)
            elif mode == _VELOCITY:
                controller.hold_velocity(vx, vy, omega)
            else:
                controller.set_target(None)
        written.clear()

    def _object_frame(self) -> int:
        """One frame through the objects' methods (before every tracker is ready)."""
        self._stale = True  # the frame's own preparation may replace arrays
        world = self.world
        time = world.time
        commands = {c.name: c.step((), time) for c in self.controllers}
        self._observations = world.step_frame(commands)
        return rule(self.referee, world.time, world.qpos, world.qpos_index, world.ball_qpos,
                    world.sensordata, self.referee_params)

    def _compiled_frames(self, frames: int) -> tuple[int, int]:
        prepared = False
        while True:
            bundle = self._current_bundle()
            if self._run is None or self._run[0] is not numba_type(bundle):
                self._run = (numba_type(bundle),
                             entry_point(run_frames, self.stepping, bundle, 1, 0))
            ran, step, ruling, robot, failed, result = self._run[1](
                self.stepping, bundle, int(frames), int(self.world.step_count))
            self.world.step_count = step
            if ran or prepared:
                break
            self._prepare()  # the next frame needs Python first
            prepared = True
        if not ran:
            raise AssertionError("run_frames still needs Python after _prepare")
        self._import()
        if robot >= 0:
            self._fail(robot, failed, result)
        return ran, ruling

    def _current_bundle(self) -> EngineArrays:
        """The bundle for the next compiled call. After a new episode, a frame through the
        objects or :meth:`_prepare` (``_stale``: an array may have been replaced, a counter
        changed) it is checked against everything it holds and the counters are exported;
        between two compiled calls only the engine changes the trackers, navigators and
        delay lines, so only what a task may replace there is checked: a controller's extra
        obstacles (:meth:`RobotController.set_obstacles`)."""
        if not self._stale:
            for controller, obstacles in zip(self.controllers, self._obstacles, strict=True):
                if controller.obstacles is not obstacles:
                    break
            else:
                return self._bundle[0]
        bundle = self._engine_arrays()
        self._export()
        self._obstacles = [c.obstacles for c in self.controllers]
        self._stale = False
        return bundle

    def _export(self) -> None:
        """The controllers' scalars into the engine's per-robot arrays."""
        for i, controller in enumerate(self.controllers):
            tracker = controller.tracker
            self.n_commands[i] = tracker.n_commands
            last = tracker.last_observation_time
            self.last_seen[i] = -math.inf if last is None else last
            self.refill_after[i] = controller.navigator.refill_after

    def _import(self) -> None:
        """The engine's per-robot results back into the controllers' objects."""
        for controller, (predicted, _, executed), last, n_commands in zip(
                self.controllers, self._buffers, self.last_seen.tolist(),
                self.n_commands.tolist(), strict=True):
            controller.frame_done(0, 0, predicted, executed)
            controller.tracker.folded(None if last == -math.inf else last, n_commands)

    def _prepare(self) -> None:
        """What the next frame needs of Python: room in both delay lines, each robot's
        command slot and random pool, the camera's noise."""
        world = self.world
        line, arrivals = world.commands, world.observations
        while len(line) + len(self.controllers) > len(line.due):
            line.grow()
        if len(arrivals) == len(arrivals.due):
            arrivals.grow()
        world.camera.ready()
        for controller in self.controllers:
            controller.prepare_frame()
        self._stale = True

    def _engine_arrays(self) -> EngineArrays:
        """The bundle, built again when an array in it has been replaced."""
        world, camera = self.world, self.world.camera
        line, arrivals = world.commands, world.observations
        self._robot_list()
        robots = self._robots
        key = (robots, camera.noise, camera.seen, line.due, arrivals.due)
        held = self._bundle
        if held is None or not all(map(is_, key, held[1])):
            arguments = (
                robots, self.n_commands, self.last_seen, self.refill_after, self.latency,
                self.own_row, self.world_row, self.ball_means, self.ball_covariances,
                self.ball_status, self._ball_numbers, line.due, line.rows, line.ring,
                world.qpos, world.data.qvel, world.data.xfrc_applied, world.qpos_index,
                world.ball_qpos, world.motors, world.sensordata, camera.noise, camera.drops,
                camera.cursor, camera.sigma, camera.ball_sigma, camera.strips, camera.seen,
                self._frame, arrivals.due,
                arrivals.rows, arrivals.ring, self.record.array, self.referee_params)
            if self._build is None:  # every argument keeps its type: the engine's own arrays
                self._build = entry_point(engine_arrays, *arguments)
            self._bundle = held = (self._build(*arguments), key)
        return held[0]

    def _robot_list(self) -> None:
        """Each robot's :class:`~keepout.engine.frame.RobotArrays`, built again when its
        tracker's or controller's bundle, or its tracker's layout, is new."""
        if self._robots is None:
            self._robots = List([self._robot(i) for i in range(len(self.controllers))])
            self._held = [self._sources(i) for i in range(len(self.controllers))]
        if self._fresh:
            for i, controller in enumerate(self.controllers):
                self.own_row[i] = controller.tracker.own_row
            self._fresh = False
        for i in range(len(self.controllers)):
            sources = self._sources(i)
            if not all(map(is_, sources, self._held[i])):
                self._put_robot(i, sources)
                self._held[i] = sources

    def _put_robot(self, i: int, sources: tuple) -> None:
        """Robot ``i``'s :class:`~keepout.engine.frame.RobotArrays` built again from
        ``sources`` into the typed list, in one compiled call (:func:`put_robot`'s entry
        point, resolved again when its bundles' types change)."""
        tracked, arrays, layout = sources
        arguments = (self._robots, i, tracked, arrays, *self._buffers[i], layout)
        types = (numba_type(tracked), numba_type(arrays))
        if self._put is None or self._put[0] != types:
            self._put = (types, entry_point(put_robot, *arguments))
        self._put[1](*arguments)

    def _sources(self, i: int) -> tuple:
        tracker = self.controllers[i].tracker
        return (tracker.arrays(), self.controllers[i].frame_arrays(),
                tracker.layout(self.world.robot_names))

    def _robot(self, i: int) -> RobotArrays:
        tracked, arrays, layout = self._sources(i)
        predicted, wheels, executed = self._buffers[i]
        return robot_arrays(tracked, arrays, predicted, wheels, executed, layout)

    def _fail(self, robot: int, failed: int, result: int) -> None:
        """Raise what the object path raises for the failure :func:`run_frames` reported."""
        culprit, (predicted, wheels, _) = self.controllers[robot], self._buffers[robot]
        if failed:
            culprit.frame_done(failed, result, predicted, wheels)
        self.world.send({culprit.name: wheels})
        raise AssertionError("the object path accepted a command the compiled frame refused")
