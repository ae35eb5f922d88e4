"""The per-robot command record: what decision-rate Python asks each robot to do.

Tactics and learners write it, at decision rate; only the engine's compiled frame executes
it, every frame. It is one numpy structured array with a leading robot axis, so the frame
reads ``record[i].mode``, ``record[i].x`` ... by name (numba reads structured arrays).
:class:`CommandRecord` is the thin object that validates what is written.

Modes:

* ``STOP``: brake to rest and hold the current heading.
* ``POSE``: drive to ``(x, y)`` around every other robot (ERRT), arriving facing
  ``heading`` (rad) or, when ``heading`` is NaN, in no particular heading.
* ``VELOCITY``: hold the field-frame velocity ``(vx, vy)`` (m/s) and turn rate ``omega``
  (rad/s), ramped by the motion limits, without planning.

``kick_speed`` (m/s, 0: none) and ``dribble`` (0: off, 1: full back-spin) are for the ball:
the soccer task wires them to the kicker and dribbler; keepout leaves them 0.
"""

from __future__ import annotations

import enum
import math

import numpy as np


class CommandMode(enum.IntEnum):
    """What the frame does with a robot's command (the record's ``mode``)."""

    STOP = 0
    POSE = 1
    VELOCITY = 2


COMMAND_DTYPE = np.dtype([
    ("mode", np.int64),
    ("x", np.float64),  # POSE: target, field frame, m
    ("y", np.float64),
    ("heading", np.float64),  # POSE: final heading, rad (NaN: none)
    ("vx", np.float64),  # VELOCITY: field frame, m/s
    ("vy", np.float64),
    ("omega", np.float64),  # VELOCITY: rad/s
    ("kick_speed", np.float64),  # m/s, 0: do not kick
    ("dribble", np.float64),  # 0..1
    ("serial", np.int64),  # bumped by every write: the engine applies a row once per write
])


def _finite(name: str, *values: float) -> None:
    for value in values:
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")


class CommandRecord:
    """Every robot's command, ``array`` of :data:`COMMAND_DTYPE` with one row per robot
    (all ``STOP`` at first). The setters check what they are given; the engine checks what
    depends on the robot (a target it cannot reach, a kick above its kicker's limit).

    Every setter bumps the row's ``serial`` and notes the robot in ``written``: a command
    repeated is still a new command (it restarts what the robot holds), and the engine hands
    each written row to its robot once (:meth:`Engine.apply_record`)."""

    def __init__(self, n_robots: int) -> None:
        if n_robots < 1:
            raise ValueError(f"a command record needs at least one robot, got {n_robots}")
        self.array = np.zeros(n_robots, dtype=COMMAND_DTYPE)
        self.array["heading"] = math.nan
        #: each field as a view of ``array`` (a write through one is a write to the row)
        self.fields = {name: self.array[name] for name in COMMAND_DTYPE.names}
        self.written: set[int] = set()

    def __len__(self) -> int:
        return len(self.array)

    def clear(self) -> None:
        """Every robot back to ``STOP`` with nothing written (a new episode)."""
        serials = self.array["serial"].copy()
        self.array[:] = np.zeros(1, dtype=COMMAND_DTYPE)
        self.array["heading"] = math.nan
        self.array["serial"] = serials
        self.written.clear()

    def _write(self, robot: int) -> dict[str, np.ndarray]:
        """The fields, for a write to ``robot``'s row (noted, its serial bumped)."""
        if not 0 <= robot < len(self.array):
            raise IndexError(f"robot {robot} is not in a record of {len(self.array)} robots")
        fields = self.fields
        fields["serial"][robot] += 1
        self.written.add(robot)
        return fields

    def command(self, robot: int, mode: CommandMode, x: float = 0.0, y: float = 0.0,
                heading: float | None = None, vx: float = 0.0, vy: float = 0.0,
                omega: float = 0.0, kick_speed: float = 0.0, dribble: float = 0.0) -> None:
        """A whole command in one write (one serial bump, checked before anything is
        written), for a caller that sets every robot every decision: ``mode``'s own fields
        (``POSE``: x, y, heading; ``VELOCITY``: vx, vy, omega), then the ball's. The fields
        another mode uses keep their values, as after the setters."""
        if not 0.0 <= kick_speed < math.inf:
            raise ValueError(f"kick speed must be finite and >= 0 m/s, got {kick_speed!r}")
        if not 0.0 <= dribble <= 1.0:
            raise ValueError(f"dribble must be in [0, 1], got {dribble!r}")
        if mode == CommandMode.POSE:
            _finite("target", x, y)
            if heading is not None:
                _finite("heading", heading)
        elif mode == CommandMode.VELOCITY:
            _finite("velocity", vx, vy, omega)
        f = self._write(robot)
        f["mode"][robot] = mode
        if mode == CommandMode.POSE:
            f["x"][robot], f["y"][robot] = x, y
            f["heading"][robot] = math.nan if heading is None else heading
        elif mode == CommandMode.VELOCITY:
            f["vx"][robot], f["vy"][robot], f["omega"][robot] = vx, vy, omega
        else:
            f["heading"][robot] = math.nan
        f["kick_speed"][robot], f["dribble"][robot] = kick_speed, dribble

    def stop(self, robot: int) -> None:
        """Brake ``robot`` to rest."""
        f = self._write(robot)
        f["mode"][robot], f["heading"][robot] = CommandMode.STOP, math.nan

    def go_to(self, robot: int, x: float, y: float, heading: float | None = None) -> None:
        """Send ``robot`` to ``(x, y)`` (m), arriving facing ``heading`` (rad) if given."""
        _finite("target", x, y)
        if heading is not None:
            _finite("heading", heading)
        f = self._write(robot)
        f["mode"][robot], f["x"][robot], f["y"][robot] = CommandMode.POSE, x, y
        f["heading"][robot] = math.nan if heading is None else heading

    def hold_velocity(self, robot: int, vx: float, vy: float, omega: float = 0.0) -> None:
        """Hold ``robot`` at field velocity ``(vx, vy)`` (m/s) turning at ``omega`` (rad/s)."""
        _finite("velocity", vx, vy, omega)
        f = self._write(robot)
        f["mode"][robot], f["vx"][robot], f["vy"][robot] = CommandMode.VELOCITY, vx, vy
        f["omega"][robot] = omega

    def kick(self, robot: int, speed: float) -> None:
        """Ask ``robot`` to kick at ``speed`` (m/s) once the ball is at its kicker (0: no)."""
        _finite("kick speed", speed)
        if speed < 0:
            raise ValueError(f"kick speed must be >= 0 m/s, got {speed!r}")
        self._write(robot)["kick_speed"][robot] = speed

    def dribble(self, robot: int, level: float) -> None:
        """Run ``robot``'s dribbler at ``level`` (0: off, 1: full back-spin)."""
        _finite("dribble", level)
        if not 0.0 <= level <= 1.0:
            raise ValueError(f"dribble must be in [0, 1], got {level!r}")
        self._write(robot)["dribble"][robot] = level
