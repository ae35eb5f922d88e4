"""The soccer world: :class:`~keepout.sim.world.World` on a soccer field, with the kicker and
dribbler acting inside the compiled physics loop and the goal sensors the referee reads.

Robots are named ``home0, home1, ...`` and ``away0, ...``; the home team defends the goal at
-x. The kick and dribble requests are the command record's columns
(:data:`~keepout.engine.command.COMMAND_DTYPE`): :attr:`SoccerWorld.record` is the record
the tactics write, and every physics step reads its ``kick_speed`` and ``dribble``.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
from dm_control import mjcf

from keepout.engine.command import CommandRecord
from keepout.sim.ball_handling import (
    HANDLING_MARKER,
    T_BALL_BODY,
    T_BALL_QVEL,
    T_GOALS,
    T_HANDLING,
    T_REFEREE,
    T_REFEREE_STATE,
    T_ROBOTS,
    BallHandling,
    check_kicks,
    handling_parameters,
    task_layout,
)
from keepout.sim.config import WorldConfig
from keepout.sim.latency import DelayLine
from keepout.sim.native import MJ_STEP1, MJ_STEP2
from keepout.sim.world import BALL_RADIUS, World, advance_steps
from keepout.soccer.field import FieldPreset, arena, field_preset
from keepout.soccer.referee import referee_check, referee_parameters, referee_state

BALL_MASS = 0.046  # kg
NOISE_POOL = 1024  # kick direction errors drawn ahead


def team_names(n_home: int, n_away: int) -> tuple[str, ...]:
    """The robots' names: ``home0 ... away0 ...``."""
    return tuple([f"home{i}" for i in range(n_home)] + [f"away{i}" for i in range(n_away)])


class SoccerWorld(World):
    """Two teams, the ball, the kicker and dribbler, and the goals' sensors.

    Args:
        home, away: each robot's kind (``"omni"`` or ``"diff"``), one per robot.
        field: a preset name or :class:`FieldPreset` (default the 2002 field).
        config: sensing and latency (a realism preset's).
        handling: the kicker's and dribbler's settings.
        seed: seeds the camera and (independently) the kick direction errors.
        time_limit: when the referee calls time, s.
    """

    def __init__(self, home: Sequence[str], away: Sequence[str] = (), *,
                 field: str | FieldPreset = "2002", config: WorldConfig | None = None,
                 handling: BallHandling | None = None, seed: int = 0,
                 time_limit: float = 600.0, poses: dict | None = None,
                 ball_position: Sequence[float] | None = None) -> None:
        self.preset = field_preset(field)
        for team, kinds in (("home", home), ("away", away)):
            if len(kinds) > self.preset.robots_per_side:
                raise ValueError(f"the {self.preset.name} field takes at most "
                                 f"{self.preset.robots_per_side} robots a side, {team} has "
                                 f"{len(kinds)}")
        self.n_home, self.n_away = len(home), len(away)
        names = team_names(self.n_home, self.n_away)
        self.handling = handling if handling is not None else BallHandling()
        if poses is None:
            poses = self.kickoff_poses(kicking_home=True)
        super().__init__(list(zip(names, [*home, *away], strict=True)), config, ball=True,
                         seed=seed, poses=poses, ball_position=ball_position,
                         arena=arena(self.preset), field=self.preset.geometry)
        model = self.model
        n = len(names)
        #: the task's one parameter array (:func:`~keepout.sim.ball_handling.task_layout`):
        #: the referee's and the ball handling's numbers, the robots' layout, the kick
        #: counts and the kick noise; the engine's ``referee_params``
        layout = task_layout(n, NOISE_POOL)
        self.layout = layout
        p = self.task_params = np.zeros(layout["size"])
        #: sensordata addresses of the goal sensors (1 while the ball is inside)
        self.goal_west = int(model.sensor("goal_west_sensor").adr[0])
        self.goal_east = int(model.sensor("goal_east_sensor").adr[0])
        self.robot_bodies = np.array([model.body(f"{name}/chassis").id for name in names])
        self.ball_body = int(model.body("ball/").id)
        self.radii = np.array([self.kind(name).radius for name in names])
        p[T_REFEREE:T_REFEREE_STATE] = referee_parameters(
            self.preset.half_length, self.preset.half_width, self.preset.walls, time_limit)
        p[T_GOALS], p[T_GOALS + 1] = self.goal_west, self.goal_east
        p[T_HANDLING:T_BALL_BODY] = handling_parameters(self.handling, BALL_RADIUS, BALL_MASS,
                                                        self.config.physics_dt)
        p[T_BALL_BODY], p[T_BALL_QVEL], p[T_ROBOTS] = self.ball_body, self._ball_qvel, n
        p[layout["bodies"]], p[layout["radii"]] = self.robot_bodies, self.radii
        p[layout["qvel"]] = np.asarray(self._qvel_idx).ravel()
        p[-1] = HANDLING_MARKER
        #: the referee's parameters and state, views of the task's array
        self.referee_params = p[T_REFEREE:T_REFEREE_STATE]
        self.referee_state = p[T_REFEREE_STATE:T_GOALS]
        #: times each robot's kicker has fired (a view of the task's array)
        self.kicks = p[layout["kicks"]]
        self.record = CommandRecord(n)
        self._kick_rng = np.random.default_rng([seed, 7])
        self._refill()

    def _refill(self) -> None:
        """A fresh pool of kick direction errors from the kick Generator."""
        self.task_params[self.layout["noise"]] = self._kick_rng.standard_normal(NOISE_POOL)
        self.task_params[self.layout["cursor"]] = 0

    def prepare_ball_handling(self) -> None:
        """Before stepping: the kicks asked are within the kicker's range (else a clear
        error), and the kick noise has room for the kicks to come."""
        check_kicks(self.record.array["kick_speed"], self.robot_names,
                    self.handling.kick_limit)
        if self.task_params[self.layout["cursor"]] > NOISE_POOL - 64:
            self._refill()

    def use_record(self, record: CommandRecord) -> None:
        """Read kicks and dribbles from ``record`` (the engine's) from now on."""
        self.record = record

    def reset(self, poses: dict | None = None, ball_position: Sequence[float] | None = None,
              seed: int | Sequence[int] | None = None) -> list:
        """:meth:`World.reset`, and no kick or dribble asked, none counted, the referee's
        state afresh."""
        out = super().reset(poses, ball_position, seed)
        if hasattr(self, "record"):  # (the first reset runs inside World.__init__)
            self.record.array["kick_speed"] = 0.0
            self.record.array["dribble"] = 0.0
            self.kicks[:] = 0
            self.referee_state[:] = referee_state(self.true_ball(), 0.0)
        return out

    def _extend_model(self, model: mjcf.RootElement) -> None:
        ball = model.find("geom", "ball/ball")
        for name in ("west", "east"):
            model.sensor.add("insidesite", name=f"goal_{name}_sensor", objtype="geom",
                             objname=ball, site=model.find("site", f"goal_{name}"))

    def kickoff_poses(self, kicking_home: bool) -> dict[str, tuple[float, float, float]]:
        """Every robot's kick-off pose, the home team kicking or not."""
        home = self.preset.kickoff_poses(self.n_home, away=False, kicking=kicking_home) \
            if self.n_home else []
        away = self.preset.kickoff_poses(self.n_away, away=True, kicking=not kicking_home) \
            if self.n_away else []
        return dict(zip(team_names(self.n_home, self.n_away), home + away, strict=True))

    @property
    def names_home(self) -> tuple[str, ...]:
        return self.robot_names[: self.n_home]

    @property
    def names_away(self) -> tuple[str, ...]:
        return self.robot_names[self.n_home:]

    def advance(self, n_steps: int) -> None:
        """The physics ``n_steps`` steps with the ball handling reading :attr:`record`."""
        self.prepare_ball_handling()
        line: DelayLine = self.commands
        self.step_count = advance_steps(
            MJ_STEP1, MJ_STEP2, self.model_address, self.data_address, line.due, line.rows,
            line.ring, self.step_count, n_steps, self.motors,
            (self.qpos, self.data.qvel, self.data.xfrc_applied, self.qpos_index,
             self.ball_qpos, self.record.array, self.task_params))

    def referee(self, time: float) -> int:
        """The referee's :class:`~keepout.soccer.referee.Call` at match time ``time``."""
        return int(referee_check(self.sensordata, self.goal_west, self.goal_east,
                                 self.qpos[self.ball_qpos: self.ball_qpos + 2], time,
                                 self.referee_state, self.referee_params))

    def place(self, poses: dict[str, Sequence[float]] | None = None,
              ball: Sequence[float] | None = None, time: float = 0.0) -> None:
        """Put robots (at rest) and/or the ball (at rest) where given, without resetting
        the clock or the delay lines (a kick-off or a restart during a match)."""
        if poses:
            full = self._check_poses({**dict(zip(self.robot_names, self.true_poses(),
                                                 strict=True)), **poses})
            for row, name in enumerate(self.robot_names):
                if name in poses:
                    self.data.qpos[self.qpos_index[row]] = full[name]
                    self.data.qvel[self._qvel_idx[row]] = 0.0
        if ball is not None:
            xy = np.asarray(ball, dtype=float)
            self.data.qpos[self.ball_qpos: self.ball_qpos + 7] = [*xy, BALL_RADIUS, 1, 0, 0, 0]
            self.data.qvel[self._ball_qvel: self._ball_qvel + 6] = 0.0
            self.referee_state[:] = referee_state(xy, time)
        mujoco.mj_forward(self.model, self.data)


__all__ = ["SoccerWorld", "team_names"]
