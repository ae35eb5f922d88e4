"""Robot kinds: wheel geometry, limits and the body-velocity <-> wheel-speed maps.

A kind is read once from its MJCF file (``keepout/assets/<kind>.xml``), so the physics and
the controllers share one description. Velocities in the robot frame are ``[vx, vy, omega]``
(m/s, m/s, rad/s); wheel speeds are rad/s. Whether a kind can strafe is not a flag: it is
the rank of its wheel matrix (three wheels at 120 degrees span all body velocities, two
wheels on one axle do not).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from dm_control import mjcf

from keepout.assets import ASSETS_DIR, robot_xml

ROBOT_KINDS: tuple[str, ...] = ("omni", "diff")


@dataclass(frozen=True, eq=False)
class RobotKind:
    """One kind of robot, as its MJCF file describes it (SI units)."""

    name: str
    radius: float  # hull radius, m
    mass: float  # kg
    wheel_positions: np.ndarray  # (n, 2) contact points in the robot frame, m
    wheel_directions: np.ndarray  # (n, 2) unit drive directions in the robot frame
    wheel_radius: float  # m
    max_wheel_speed: float  # motor speed limit, rad/s
    max_wheel_torque: float  # motor torque limit, N m
    rated_speed: float  # top speed the controllers may ask for, m/s
    rated_acceleration: float  # m/s^2
    rated_angular_speed: float  # rad/s
    rated_angular_acceleration: float  # rad/s^2
    servo_gain: float  # wheel servo's kv: torque per wheel-speed error, N m s/rad
    yaw_inertia: float  # about the vertical axis, kg m^2
    linear_damping: float  # of the planar slide joints, N s/m
    angular_damping: float  # of the yaw hinge, N m s/rad
    grip_gain: float  # lateral grip's damping, N s/m (0: none, the robot may strafe)

    @functools.cached_property
    def wheel_matrix(self) -> np.ndarray:
        """``W`` with ``wheel_speeds = W @ [vx, vy, omega]``: rim speed along each drive / r."""
        d, p = self.wheel_directions, self.wheel_positions
        lever = d[:, 0] * -p[:, 1] + d[:, 1] * p[:, 0]  # d . (z x p)
        return np.column_stack([d[:, 0], d[:, 1], lever]) / self.wheel_radius

    @functools.cached_property
    def wheel_pinv(self) -> np.ndarray:
        """Least-squares inverse of :attr:`wheel_matrix`: body velocity from wheel speeds
        (in plain arithmetic, not LAPACK's: the same bits on every machine)."""
        from keepout.sim.exact import pseudo_inverse

        return pseudo_inverse(self.wheel_matrix)

    @property
    def holonomic(self) -> bool:
        """True when the wheels can produce any body velocity (the robot can strafe)."""
        return bool(np.linalg.matrix_rank(self.wheel_matrix) == 3)

    @property
    def n_wheels(self) -> int:
        return len(self.wheel_positions)

    def body_to_wheels(self, v_body: np.ndarray) -> np.ndarray:
        """Wheel speeds (rad/s) for a body velocity ``[vx, vy, omega]`` in the robot frame.

        A diff robot's wheels simply ignore ``vy``: no wheel command can produce it.
        """
        return self.wheel_matrix @ np.asarray(v_body, dtype=float)

    def wheels_to_body(self, wheel_speeds: np.ndarray) -> np.ndarray:
        """Body velocity the wheels produce when they do not slip (least squares)."""
        return self.wheel_pinv @ np.asarray(wheel_speeds, dtype=float)

    def saturate(self, wheel_speeds: np.ndarray) -> np.ndarray:
        """Scale wheel speeds down uniformly so none exceeds the motor limit (keeps direction)."""
        wheel_speeds = np.asarray(wheel_speeds, dtype=float)
        peak = float(np.max(np.abs(wheel_speeds))) if wheel_speeds.size else 0.0
        if peak <= self.max_wheel_speed:
            return wheel_speeds
        return wheel_speeds * (self.max_wheel_speed / peak)


def world_to_body(v_world: np.ndarray, theta: float) -> np.ndarray:
    """Rotate a field-frame 2-vector into the frame of a robot facing ``theta`` (rad)."""
    c, s = np.cos(theta), np.sin(theta)
    x, y = v_world[0], v_world[1]
    return np.array([c * x + s * y, -s * x + c * y])


def body_to_world(v_body: np.ndarray, theta: float) -> np.ndarray:
    """Rotate a robot-frame 2-vector into the field frame."""
    c, s = np.cos(theta), np.sin(theta)
    x, y = v_body[0], v_body[1]
    return np.array([c * x - s * y, s * x + c * y])


def robot_kind(name: str) -> RobotKind:
    """The kind called ``name`` (``"omni"`` or ``"diff"``); ValueError for any other."""
    if name not in ROBOT_KINDS:
        raise ValueError(f"unknown robot kind {name!r}; known kinds: {', '.join(ROBOT_KINDS)}")
    return _load_kind(name)


@functools.cache
def _load_kind(name: str) -> RobotKind:
    model = mjcf.from_path(str(robot_xml(name)))
    hull = model.find("geom", "hull")
    wheels = sorted(
        (a for a in model.find_all("actuator") if a.name.startswith("wheel")),
        key=lambda a: a.name,
    )
    if not wheels:
        raise ValueError(f"robot file {robot_xml(name)} has no wheel actuators")
    positions, directions = [], []
    for actuator in wheels:
        site = actuator.site
        yaw = 0.0 if site.euler is None else float(site.euler[2])
        positions.append(np.asarray(site.pos[:2], dtype=float))
        directions.append([np.cos(yaw), np.sin(yaw)])
    first = wheels[0]
    numeric = {n.name: float(n.data[0]) for n in model.custom.numeric}
    grip = model.find("actuator", "grip")
    mass, radius = float(hull.mass), float(hull.size[0])
    return RobotKind(
        name=name,
        radius=radius,
        mass=mass,
        wheel_positions=np.array(positions),
        wheel_directions=np.array(directions),
        wheel_radius=1.0 / float(first.gear[0]),
        max_wheel_speed=float(first.ctrlrange[1]),
        max_wheel_torque=float(first.forcerange[1]),
        rated_speed=numeric["rated_speed"],
        rated_acceleration=numeric["rated_acceleration"],
        rated_angular_speed=numeric["rated_angular_speed"],
        rated_angular_acceleration=numeric["rated_angular_acceleration"],
        servo_gain=float(np.ravel(first.kv)[0]),
        yaw_inertia=mass * radius**2 / 2,  # the hull, a solid cylinder, carries all the mass
        linear_damping=float(np.ravel(model.find("joint", "x").damping)[0]),
        angular_damping=float(np.ravel(model.find("joint", "yaw").damping)[0]),
        grip_gain=0.0 if grip is None else float(np.ravel(grip.kv)[0]),
    )


__all__ = ["ASSETS_DIR", "ROBOT_KINDS", "RobotKind", "body_to_world", "robot_kind", "world_to_body"]
