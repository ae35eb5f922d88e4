"""The simulated world: MuJoCo physics of the field, ball and robots, an overhead camera
with noise and dropped frames, and the observation and command delay lines.

``sim`` knows nothing of control, learning or tasks.
"""

import os

# We never open a window; stop dm_control from probing for an OpenGL display on import.
os.environ.setdefault("MUJOCO_GL", "disable")

from keepout.sim.camera import Observation  # noqa: E402
from keepout.sim.config import FieldGeometry, WorldConfig  # noqa: E402
from keepout.sim.robots import ROBOT_KINDS, RobotKind, robot_kind  # noqa: E402
from keepout.sim.world import World  # noqa: E402

__all__ = [
    "FieldGeometry",
    "Observation",
    "ROBOT_KINDS",
    "RobotKind",
    "World",
    "WorldConfig",
    "robot_kind",
]
