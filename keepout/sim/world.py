"""The world: a MuJoCo model composed from the assets, stepped one camera frame at a time.

Per frame: wheel commands enter the command delay line; the physics advances
``steps_per_frame`` steps, switching the motors' set-points at the exact step each
delayed command falls due; the camera captures the true state once, ``capture_offset``
steps before the frame's end; the observation delay line releases what has arrived. The
offset is the observation latency modulo a frame, so every frame arrives exactly at the end
of a frame -- when the agents next run -- and both delays are exact to a physics step (as
in a system whose control loop runs on the arrival of each vision frame). Everything random
draws from the one Generator made from the world's seed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import mujoco
import numba
import numpy as np
from dm_control import mjcf

from keepout.assets import BALL_XML, FIELD_XML, robot_xml
from keepout.sim.ball_handling import handle_ball_in_task
from keepout.sim.camera import Camera, Observation, capture_frame, wrap_angle
from keepout.sim.config import FieldGeometry, WorldConfig
from keepout.sim.latency import DelayLine, pop_due_row, push_row
from keepout.sim.motors import Motors, motors_of, restore_torque, set_speeds, share_torque
from keepout.sim.native import MJ_STEP1, MJ_STEP2, call_mj_step
from keepout.sim.robots import RobotKind, robot_kind

MAX_ROBOTS = 12  # 5 v 5 on the 2002 field, 6 v 6 on the Division B field
BALL_RADIUS = 0.0215  # m
Pose = Sequence[float]  # [x, y, theta] in m, m, rad


def build_model(robots: Sequence[tuple[str, str]], ball: bool,
                touch_pairs: Sequence[tuple[str, str]] = (),
                arena: mjcf.RootElement | None = None) -> mjcf.RootElement:
    """Compose the field (``arena``, default the bare 2002 field of ``field.xml``), the robots
    (each name-scoped as ``name/...``) and the ball, with a contact sensor per pair
    (``touch_<i>`` for pair ``i``: contacts found between the two)."""
    arena = mjcf.from_path(str(FIELD_XML)) if arena is None else arena
    bodies = {}
    for name, kind in robots:
        robot = mjcf.from_path(str(robot_xml(kind)))
        robot.model = name
        (bodies[name],) = robot.worldbody.body  # a robot is the subtree of one body
        arena.attach(robot)
    if ball:
        ball_model = mjcf.from_path(str(BALL_XML))
        ball_model.model = "ball"
        arena.attach(ball_model).add("freejoint", name="ball_free")
    for i, (a, b) in enumerate(touch_pairs):
        arena.sensor.add("contact", name=f"touch_{i}", subtree1=bodies[a], subtree2=bodies[b],
                         data="found")
    return arena


def default_poses(names: Sequence[str]) -> dict[str, tuple[float, float, float]]:
    """Robots evenly spaced on a 0.8 m circle round the centre, each facing it."""
    poses = {}
    for i, name in enumerate(names):
        angle = 2 * np.pi * i / len(names)
        poses[name] = (0.8 * np.cos(angle), 0.8 * np.sin(angle), float(wrap_angle(angle + np.pi)))
    return poses


@numba.njit(cache=True)
def gather_poses(qpos: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``qpos[index]`` as (n, 3) poses with the angles wrapped to (-pi, pi]."""
    out = np.empty((index.shape[0], 3))
    for i in range(index.shape[0]):
        for j in range(3):
            out[i, j] = qpos[index[i, j]]
        out[i, 2] = math.pi - (math.pi - out[i, 2]) % (2 * math.pi)
    return out


@numba.njit(cache=True)
def push_command(due: np.ndarray, rows: np.ndarray, ring: np.ndarray, at: int, robot: int,
                 wheels: np.ndarray) -> int:
    """Queue ``wheels`` (rad/s) for ``robot`` in the command delay line, due at step ``at``:
    1, or 0 when the line is full, -1 when a speed is not finite (nothing queued)."""
    for w in wheels:
        if not math.isfinite(w):
            return -1
    values = np.zeros(rows.shape[1])
    values[0] = robot
    values[1:1 + wheels.shape[0]] = wheels
    return 1 if push_row(due, rows, ring, at, values) else 0


@numba.njit(cache=True)
def apply_due_commands(due: np.ndarray, rows: np.ndarray, ring: np.ndarray, step: int,
                       motors: Motors) -> int:
    """Pop the commands due by ``step`` (rows ``[robot, wheel speeds...]``, zero-padded) into
    the motors' set-points (:func:`~keepout.sim.motors.set_speeds`), oldest first; returns the
    step the next one falls due, or -1 when none waits."""
    slot = pop_due_row(due, ring, step)
    while slot >= 0:
        set_speeds(motors, int(rows[slot, 0]), rows[slot, 1:])
        slot = pop_due_row(due, ring, step)
    return due[ring[0]] if ring[1] else -1


@numba.njit(cache=True)
def advance_steps(mj_step1: int, mj_step2: int, model: int, data: int, due: np.ndarray,
                  rows: np.ndarray, ring: np.ndarray, step: int, n_steps: int,
                  motors: Motors, ball: tuple | None = None) -> int:
    """The physics loop, the one every caller steps through (:meth:`World.advance`, a
    soccer world's, the engine's compiled frames): ``n_steps`` physics steps from ``step``
    (``mj_step1``, ``mj_step2`` are :data:`~keepout.sim.native.MJ_STEP1` and ``MJ_STEP2``,
    ``model`` and ``data`` the addresses of the world's: all ints), switching commands at
    the steps they fall due, the motor firmware between each step's halves
    (:func:`~keepout.sim.motors.share_torque`), then the ball hook: with ``ball`` (the
    arguments of :func:`~keepout.sim.ball_handling.handle_ball_in_task`: ``qpos``,
    ``qvel``, ``xfrc_applied``, ``qpos_index``, ``ball_qpos``, the command record, the
    task's parameters) the robots' kickers and dribblers act on the ball; ``None`` (a
    world without ball handling) compiles without it. Returns the step it ends at."""
    end = step + n_steps
    next_due = apply_due_commands(due, rows, ring, step, motors)
    while step < end:
        stop = end if next_due < 0 else min(next_due, end)
        while step < stop:
            call_mj_step(mj_step1, model, data)
            share_torque(motors)
            if ball is not None:
                handle_ball_in_task(ball[0], ball[1], ball[2], ball[3], ball[4], ball[5],
                                    ball[6])
            call_mj_step(mj_step2, model, data)
            step += 1
        next_due = apply_due_commands(due, rows, ring, step, motors)
    return step


class World:
    """Field, robots and (optionally) ball, seen through a noisy, latent camera.

    Args:
        robots: ``(name, kind)`` pairs, 1 to 10 of them; kind is ``"omni"`` or ``"diff"``.
        config: stepping, sensing and latency settings.
        ball: whether the golf ball is on the field.
        seed: seeds the one Generator behind camera noise and frame drops.
        poses: initial ``[x, y, theta]`` per robot (default: a circle round the centre).
        ball_position: initial ball ``[x, y]`` (default: the centre spot).
        touch_pairs: pairs of robots whose contact a sensor counts at every step
            (``sensordata[touch_sensors[frozenset(pair)]]``), for compiled callers that
            cannot read :meth:`contacts`.
        arena: the field's MJCF (default ``field.xml``); ``field`` its playable interior.
    """

    def __init__(
        self,
        robots: Sequence[tuple[str, str]],
        config: WorldConfig | None = None,
        *,
        ball: bool = True,
        seed: int | None = 0,
        poses: Mapping[str, Pose] | None = None,
        ball_position: Sequence[float] | None = None,
        touch_pairs: Sequence[tuple[str, str]] = (),
        arena: mjcf.RootElement | None = None,
        field: FieldGeometry | None = None,
    ) -> None:
        self.config = config if config is not None else WorldConfig()
        self.field = field if field is not None else FieldGeometry()
        robots = [tuple(r) for r in robots]
        if not 1 <= len(robots) <= MAX_ROBOTS:
            raise ValueError(f"a world holds 1 to {MAX_ROBOTS} robots, got {len(robots)}")
        names = [name for name, _ in robots]
        for name in names:
            if not isinstance(name, str) or not name or "/" in name or name in ("ball", "wall"):
                raise ValueError(f"invalid robot name {name!r} (non-empty, no '/', not ball/wall)")
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"duplicate robot names: {', '.join(duplicates)}")
        self.robot_names: tuple[str, ...] = tuple(names)
        self._default_poses = default_poses(self.robot_names)
        self._row = {name: row for row, name in enumerate(names)}
        self._kinds: dict[str, RobotKind] = {name: robot_kind(kind) for name, kind in robots}
        self._n_wheels = {name: kind.n_wheels for name, kind in self._kinds.items()}
        self.has_ball = ball
        touch_pairs = [tuple(pair) for pair in touch_pairs]
        for pair in touch_pairs:
            if len(pair) != 2 or pair[0] == pair[1] or not set(pair) <= set(names):
                raise ValueError(f"a touch pair is two robots of this world, got {pair!r}")

        self.mjcf_model = build_model(robots, ball, touch_pairs, arena)
        self._extend_model(self.mjcf_model)
        self.physics = mjcf.Physics.from_mjcf_model(self.mjcf_model)
        self.model: mujoco.MjModel = self.physics.model.ptr
        self.data: mujoco.MjData = self.physics.data.ptr
        self.model.opt.timestep = self.config.physics_dt
        self.qpos, self.ctrl = self.data.qpos, self.data.ctrl  # views, fetched once
        self.model_address, self.data_address = self.model._address, self.data._address
        self.sensordata = self.data.sensordata
        #: the sensordata address of each touch pair's contact count
        self.touch_sensors = {
            frozenset(pair): int(self.model.sensor(f"touch_{i}").adr[0])
            for i, pair in enumerate(touch_pairs)
        }
        self._resolve_ids()

        self.camera = Camera(
            self.robot_names,
            self.config.position_noise,
            self.config.angle_noise,
            self.config.drop_probability,
            np.random.default_rng(seed),
            ball=ball,
            config=self.config,
            field_length=self.field.length,
        )
        # rows [robot, wheel speeds (rad/s), zero-padded]
        self.commands = DelayLine(self.config.steps(self.config.command_latency),
                                  1 + self.wheel_ids.shape[1])
        # rows [capture time (s), x, y, theta of each robot, ball x, y]: a camera frame
        self.observations = DelayLine(self.config.steps(self.config.observation_latency),
                                      1 + 3 * len(names) + 2 * ball)
        self._frame = np.empty(self.observations.rows.shape[1])  # the camera's, scratch
        self.step_count = 0
        self.steps_per_frame = self.config.steps_per_frame
        #: steps before each frame's end at which the camera captures: its frames then fall
        #: due at frame ends, where step_frame hands them out
        self.capture_offset = self.observations.delay_steps % self.steps_per_frame
        self._initial_poses = dict(poses or {})
        self._initial_ball = ball_position
        self.reset()

    # -- set-up ---------------------------------------------------------------------------
    def _extend_model(self, model: mjcf.RootElement) -> None:
        """Add to the composed model before it compiles (a task's sensors); none here."""

    def _resolve_ids(self) -> None:
        """Look every named element up once; the per-frame code uses only index arrays."""
        model = self.model
        joints = [[model.joint(f"{n}/{j}") for j in ("x", "y", "yaw")] for n in self.robot_names]
        #: (robots, 3) qpos addresses of each robot's x, y, yaw
        self.qpos_index = np.array([[j.qposadr[0] for j in row] for row in joints])
        self._qvel_idx = np.array([[j.dofadr[0] for j in row] for row in joints])
        self._wheel_ids = {
            name: np.array(
                [model.actuator(f"{name}/wheel{i}").id for i in range(self._kinds[name].n_wheels)]
            )
            for name in self.robot_names
        }
        #: (robots, most wheels) actuator ids, -1 where a robot has fewer wheels
        self.wheel_ids = np.full((len(self.robot_names), max(self._n_wheels.values())), -1)
        for row, name in enumerate(self.robot_names):
            self.wheel_ids[row, : self._n_wheels[name]] = self._wheel_ids[name]
        #: the wheels' firmware (:mod:`keepout.sim.motors`): set-points, speeds, torque ranges
        self.motors = motors_of(model, self.data, self.wheel_ids)
        #: the qpos address of the ball's x (its y follows), -1 without a ball
        self.ball_qpos = -1
        if self.has_ball:
            joint = model.joint("ball/ball_free/")  # free joint on the attachment frame
            self.ball_qpos = int(joint.qposadr[0])
            self._ball_qvel = int(joint.dofadr[0])
        entity = []
        for geom_id in range(model.ngeom):
            name = model.geom(geom_id).name
            if name.startswith("wall_"):
                entity.append("wall")
            elif "/" in name:
                entity.append(name.split("/")[0])
            else:
                entity.append(name or "field")
        self._geom_entity = np.array(entity, dtype=object)

    def _check_poses(self, poses: Mapping[str, Pose]) -> dict[str, np.ndarray]:
        unknown = sorted(set(poses) - set(self.robot_names))
        if unknown:
            raise ValueError(f"poses given for unknown robots: {', '.join(unknown)}")
        full = {**self._default_poses, **poses}
        full = {name: np.asarray(pose, dtype=float) for name, pose in full.items()}
        for name, pose in full.items():
            if pose.shape != (3,) or not all(map(math.isfinite, pose.tolist())):
                raise ValueError(f"pose of {name!r} must be three finite numbers [x, y, theta]")
            if not self.field.contains(pose, margin=self._kinds[name].radius):
                raise ValueError(
                    f"robot {name!r} at ({pose[0]:.3f}, {pose[1]:.3f}) m is outside the field "
                    f"(|x| <= {self.field.half_length - self._kinds[name].radius:.3f}, "
                    f"|y| <= {self.field.half_width - self._kinds[name].radius:.3f})"
                )
        names = list(full)
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                gap = math.hypot(full[a][0] - full[b][0], full[a][1] - full[b][1])
                if gap < self._kinds[a].radius + self._kinds[b].radius:
                    raise ValueError(f"robots {a!r} and {b!r} overlap ({gap:.3f} m apart)")
        return full

    def reset(
        self,
        poses: Mapping[str, Pose] | None = None,
        ball_position: Sequence[float] | None = None,
        seed: int | Sequence[int] | np.random.Generator | None = None,
    ) -> list[Observation]:
        """Place robots (and ball) at rest, zero every command, empty both delay lines.

        Poses and ball position default to those the world was built with.

        ``seed`` (if given: a seed or a Generator, taken as ``default_rng`` takes it) restarts
        the camera's random stream, so that an episode can be replayed on its own (e.g.
        trial ``k`` of a resumed run). Returns the observations available at once: none,
        since the first frame has not been captured yet.
        """
        full = self._check_poses(self._initial_poses if poses is None else poses)
        if ball_position is None:
            ball_position = self._initial_ball
        if seed is not None:
            self.camera.rng = np.random.default_rng(seed)
        mujoco.mj_resetData(self.model, self.data)
        restore_torque(self.motors)
        for row, name in enumerate(self.robot_names):
            self.data.qpos[self.qpos_index[row]] = full[name]
        if self.has_ball:
            xy = np.zeros(2) if ball_position is None else np.asarray(ball_position, dtype=float)
            if xy.shape != (2,) or not self.field.contains(xy, margin=BALL_RADIUS):
                raise ValueError(f"ball position {ball_position!r} is not inside the field")
            self.data.qpos[self.ball_qpos : self.ball_qpos + 7] = [*xy, BALL_RADIUS, 1, 0, 0, 0]
        mujoco.mj_forward(self.model, self.data)
        self.commands.clear()
        self.observations.clear()
        self.step_count = 0
        return []

    # -- stepping -------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated seconds since the last reset."""
        return self.step_count * self.config.physics_dt

    @property
    def frame_dt(self) -> float:
        return self.config.frame_dt

    def kind(self, name: str) -> RobotKind:
        return self._kinds[self._check_name(name)]

    def _check_name(self, name: str) -> str:
        if name not in self._row:
            raise ValueError(f"no robot named {name!r}; robots: {', '.join(self.robot_names)}")
        return name

    def send(self, commands: Mapping[str, np.ndarray]) -> None:
        """Queue wheel speeds (rad/s) per robot; each takes effect ``command_latency`` later,
        scaled down as a whole if any wheel's exceeds the motors' limit
        (:mod:`keepout.sim.motors`)."""
        line, at = self.commands, self.step_count + self.commands.delay_steps
        for name, wheels in commands.items():
            n_wheels = self._n_wheels.get(name)
            if n_wheels is None:
                n_wheels = self._n_wheels[self._check_name(name)]
            wheels = np.asarray(wheels, dtype=float)
            queued = -1
            if wheels.shape == (n_wheels,):
                queued = push_command(line.due, line.rows, line.ring, at, self._row[name], wheels)
                if queued == 0:
                    line.grow()
                    queued = push_command(line.due, line.rows, line.ring, at, self._row[name],
                                          wheels)
            if queued < 0:
                kind = self._kinds[name]
                raise ValueError(
                    f"command for {name!r} ({kind.name}) must be {kind.n_wheels} finite wheel "
                    f"speeds in rad/s, got {wheels!r}"
                )

    def advance(self, n_steps: int) -> None:
        """Run the physics ``n_steps`` steps, switching commands at the steps they fall due."""
        line = self.commands
        self.step_count = advance_steps(MJ_STEP1, MJ_STEP2, self.model_address,
                                        self.data_address, line.due, line.rows, line.ring,
                                        self.step_count, n_steps, self.motors)

    def capture(self) -> None:
        """The camera takes a frame of the state now; it enters the observation delay line
        (unless lost)."""
        camera, line, frame = self.camera, self.observations, self._frame
        camera.ready()
        if capture_frame(self.qpos, self.qpos_index, self.ball_qpos, camera.noise,
                         camera.drops, camera.cursor, camera.sigma, camera.ball_sigma,
                         camera.drop_probability, self.time, frame, camera.strips, camera.seen):
            line.push(self.step_count, frame)

    def step_frame(self, commands: Mapping[str, np.ndarray] | None = None) -> list[Observation]:
        """Send ``commands``, advance one camera frame (the camera capturing
        ``capture_offset`` steps before its end), and return the observations whose
        observation latency elapses at its end (oldest first): each arrives exactly then."""
        if commands:
            self.send(commands)
        self.advance(self.steps_per_frame - self.capture_offset)
        self.capture()
        if self.capture_offset:
            self.advance(self.capture_offset)
        return [self.observation(row) for row in self.observations.pop_due(self.step_count)]

    def observation(self, row: np.ndarray) -> Observation:
        """The :class:`Observation` of one row of the observation delay line."""
        n = len(self.robot_names)
        return Observation(time=float(row[0]), names=self.robot_names,
                           poses=row[1 : 1 + 3 * n].reshape(n, 3),
                           ball=row[1 + 3 * n :].copy() if self.has_ball else None)

    # -- ground truth ---------------------------------------------------------------------
    def true_poses(self) -> np.ndarray:
        """(n, 3) true ``[x, y, theta]`` of every robot, in ``robot_names`` order."""
        return gather_poses(self.qpos, self.qpos_index)

    def true_pose(self, name: str) -> np.ndarray:
        return self.true_poses()[self._row[self._check_name(name)]]

    def true_velocities(self) -> np.ndarray:
        """(n, 3) true field-frame ``[vx, vy, omega]`` of every robot."""
        return self.data.qvel[self._qvel_idx]

    def true_velocity(self, name: str) -> np.ndarray:
        return self.true_velocities()[self._row[self._check_name(name)]]

    def true_ball(self) -> np.ndarray | None:
        if not self.has_ball:
            return None
        return self.data.qpos[self.ball_qpos : self.ball_qpos + 2].copy()

    def true_ball_velocity(self) -> np.ndarray | None:
        if not self.has_ball:
            return None
        return self.data.qvel[self._ball_qvel : self._ball_qvel + 2].copy()

    def wheel_commands(self, name: str) -> np.ndarray:
        """The wheel speeds (rad/s) the motors of ``name`` are executing right now (the last
        command in effect, as the speed limit scaled it)."""
        return self.data.ctrl[self._wheel_ids[self._check_name(name)]].copy()

    def contacts(self) -> set[frozenset[str]]:
        """Pairs of entities touching now: robot names, ``"ball"``, ``"wall"`` (floor excluded)."""
        ncon = self.data.ncon
        if ncon == 0:
            return set()
        contact = self.data.contact
        first = self._geom_entity[contact.geom1[:ncon]]
        second = self._geom_entity[contact.geom2[:ncon]]
        return {
            frozenset((a, b))
            for a, b in zip(first, second, strict=True)
            if a != b and "floor" not in (a, b)
        }
