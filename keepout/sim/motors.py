"""The robots' motor firmware: each robot's wheels saturate together, as one vector.

MuJoCo's servos saturate one by one: ``ctrlrange`` clips each wheel's speed set-point and
``forcerange`` each wheel's torque. A robot whose wheels do not all saturate alike then
pushes in a direction nobody asked for: an omni robot stepped to a reachable set-point at
the wheel speed limit turned by up to 110 degrees, because its one wheel with twice the
others' share clipped while they did not. Robot firmware limits the wheels as a whole, and
so does this:

* a robot's speed set-points are scaled down together until none exceeds its limit
  (:func:`set_speeds`), so the body velocity keeps its direction and turn rate;
* before each physics step's actuation (between ``mj_step1`` and ``mj_step2``), when any
  wheel's servo effort ``kv * (set-point - speed)`` would exceed its torque limit, every
  wheel's torque range is narrowed to the same fraction of its effort (:func:`share_torque`),
  so that all the robot's wheels deliver their efforts in proportion, the largest at the
  limit. Clamped servos also drop out of the implicit integrator's damping together, so the
  step treats the whole robot alike.

The arrays live in one bundle (:class:`Motors`, :mod:`keepout.compiled`), views of MuJoCo's
own ``ctrl``, ``actuator_velocity`` and ``actuator_forcerange``.
"""

from __future__ import annotations

import mujoco
import numba
import numpy as np
from numba.experimental import structref

from keepout.compiled import BundleType, define_bundle


@structref.register
class MotorsType(BundleType):
    """numba's type of :class:`Motors`."""


class Motors(structref.StructRefProxy):
    """The wheels' set-points (``ctrl``), speeds (``velocity``, rad/s) and torque ranges
    (``forcerange``, N m) as MuJoCo holds them; ``wheel_ids`` (robots, most wheels) their
    actuator ids, -1 padding; per actuator its speed limit, torque limit and servo gain."""


define_bundle(Motors, MotorsType, (
    "ctrl", "velocity", "forcerange", "wheel_ids", "speed_limit", "torque_limit", "kv",
))


@numba.njit(cache=True)
def _motors(ctrl: np.ndarray, velocity: np.ndarray, forcerange: np.ndarray,
            wheel_ids: np.ndarray, speed_limit: np.ndarray, torque_limit: np.ndarray,
            kv: np.ndarray) -> Motors:
    return Motors(ctrl, velocity, forcerange, wheel_ids, speed_limit, torque_limit, kv)


def motors_of(model: mujoco.MjModel, data: mujoco.MjData, wheel_ids: np.ndarray) -> Motors:
    """The bundle for the wheels ``wheel_ids`` of ``model``/``data``, its limits read from the
    model as built (call before any step narrows ``forcerange``)."""
    ids = wheel_ids[wheel_ids >= 0]
    if np.any(model.actuator_biasprm[ids, 2] != -model.actuator_gainprm[ids, 0]):
        raise ValueError("wheel actuators must be velocity servos (bias -kv times speed)")
    speed_limit = np.abs(model.actuator_ctrlrange[:, 1]).copy()
    torque_limit = np.abs(model.actuator_forcerange[:, 1]).copy()
    return _motors(data.ctrl, data.actuator_velocity, model.actuator_forcerange,
                   np.ascontiguousarray(wheel_ids, dtype=np.int64), speed_limit, torque_limit,
                   model.actuator_gainprm[:, 0].copy())


@numba.njit(cache=True)
def set_speeds(motors: Motors, robot: int, speeds: np.ndarray) -> None:
    """Set ``robot``'s wheel set-points to ``speeds`` (rad/s), all scaled by one factor so
    that none exceeds its wheel's speed limit."""
    ids = motors.wheel_ids[robot]
    scale = 1.0
    for j in range(ids.shape[0]):
        if ids[j] >= 0:
            limit = motors.speed_limit[ids[j]]
            if abs(speeds[j]) * scale > limit:
                scale = limit / abs(speeds[j])
    for j in range(ids.shape[0]):
        if ids[j] >= 0:
            motors.ctrl[ids[j]] = speeds[j] * scale


@numba.njit(cache=True)
def share_torque(motors: Motors) -> None:
    """Narrow each robot's wheel torque ranges so its wheels saturate as one vector: when
    the largest servo effort exceeds its limit, every wheel's range becomes that same
    fraction of its own effort; otherwise each wheel has its full range. Reads the speeds
    ``mj_step1`` has just computed."""
    ids_all, ctrl, velocity = motors.wheel_ids, motors.ctrl, motors.velocity
    kv, limit, forcerange = motors.kv, motors.torque_limit, motors.forcerange
    for robot in range(ids_all.shape[0]):
        ids = ids_all[robot]
        scale = 1.0
        for j in range(ids.shape[0]):
            a = ids[j]
            if a >= 0:
                effort = kv[a] * abs(ctrl[a] - velocity[a])
                if effort * scale > limit[a]:
                    scale = limit[a] / effort
        for j in range(ids.shape[0]):
            a = ids[j]
            if a >= 0:
                bound = limit[a] if scale >= 1.0 else scale * kv[a] * abs(ctrl[a] - velocity[a])
                forcerange[a, 0] = -bound
                forcerange[a, 1] = bound


@numba.njit(cache=True)
def restore_torque(motors: Motors) -> None:
    """Give every wheel its full torque range again (at a reset)."""
    ids_all, limit, forcerange = motors.wheel_ids, motors.torque_limit, motors.forcerange
    for robot in range(ids_all.shape[0]):
        for a in ids_all[robot]:
            if a >= 0:
                forcerange[a, 0] = -limit[a]
                forcerange[a, 1] = limit[a]


__all__ = ["Motors", "motors_of", "restore_torque", "set_speeds", "share_torque"]
