"""The overhead camera: samples true poses once a frame, adds Gaussian noise, sometimes
loses a frame. Randomness comes only from the Generator it is handed, drawn a block of
frames at a time (one draw of a few hundred numbers costs about what one of six does).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np


class Observation(NamedTuple):
    """One camera frame as the vision system reports it (a named tuple: one is made every
    frame, and it builds in about half the time of a frozen dataclass).

    Attributes:
        time: when the frame was captured (simulated s), not when it arrived.
        names: robot names, in the order of ``poses``' rows.
        poses: (n, 3) noisy ``[x, y, theta]`` (m, m, rad), theta wrapped to (-pi, pi].
        ball: (2,) noisy ball position (m), or None when the world has no ball.
    """

    time: float
    names: tuple[str, ...]
    poses: np.ndarray
    ball: np.ndarray | None

    def pose(self, name: str) -> np.ndarray:
        try:
            return self.poses[self.names.index(name)]
        except ValueError:
            raise ValueError(f"no robot named {name!r} in this observation") from None


def wrap_angle(theta: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - theta, 2 * np.pi)


@numba.njit(cache=True)
def capture_frame(
    qpos: np.ndarray,
    qpos_index: np.ndarray,
    ball_qpos: int,
    noise: np.ndarray,
    drops: np.ndarray,
    cursor: np.ndarray,
    sigma: np.ndarray,
    ball_sigma: float,
    drop_probability: float,
    time: float,
    out: np.ndarray,
) -> int:
    """One camera frame of the true state in ``qpos``: the next row of the block
    (``cursor[0]``, advanced), its drop number, then the noisy poses (the true pose, its angle
    wrapped to (-pi, pi], plus ``noise * sigma``, wrapped again) and, when
    ``ball_qpos`` >= 0, the noisy ball, written as ``[time, x, y, theta, ..., ball x, y]``
    into ``out``. Returns 1, or 0 when the frame is lost (compiled: the camera runs every
    frame, and the fused training frame calls it too)."""
    k = cursor[0]
    cursor[0] = k + 1
    if drops[k] < drop_probability:
        return 0
    out[0] = time
    n = qpos_index.shape[0]
    for i in range(n):
        true_theta = qpos[qpos_index[i, 2]]
        true_theta = math.pi - (math.pi - true_theta) % (2 * math.pi)  # as World.true_poses
        for j in range(2):
            out[1 + 3 * i + j] = qpos[qpos_index[i, j]] + noise[k, i, j] * sigma[j]
        theta = true_theta + noise[k, i, 2] * sigma[2]
        out[3 + 3 * i] = math.pi - (math.pi - theta) % (2 * math.pi)
    if ball_qpos >= 0:
        for j in range(2):
            out[1 + 3 * n + j] = qpos[ball_qpos + j] + noise[k, n, j] * ball_sigma
    return 1


class Camera:
    """Noise and frame loss of the overhead vision system.

    Each frame takes one row of a block of standard normals (the robots' poses, then the
    ball's position) and one uniform (the drop), drawn ``BLOCK`` frames at a time from the
    Generator; setting :attr:`rng` starts a new block. ``noise``, ``drops`` and ``cursor``
    (the next row) are what :func:`capture_frame` reads; :meth:`ready` refills them.
    """

    BLOCK = 128  # frames of random numbers drawn at once

    def __init__(
        self,
        names: tuple[str, ...],
        position_noise: float,
        angle_noise: float,
        drop_probability: float,
        rng: np.random.Generator,
        ball: bool = False,
    ) -> None:
        self.names = names
        self.sigma = np.array([position_noise, position_noise, angle_noise])
        self.ball_sigma = float(position_noise)
        self.drop_probability = float(drop_probability)
        self._rows = len(names) + ball
        self.cursor = np.zeros(1, dtype=np.int64)
        self.noise = np.zeros((self.BLOCK, self._rows, 3))
        self.drops = np.zeros(self.BLOCK)
        self.rng = rng

    @property
    def rng(self) -> np.random.Generator:
        return self._rng

    @rng.setter
    def rng(self, rng: np.random.Generator) -> None:
        self._rng = rng
        self.cursor[0] = self.BLOCK  # the next frame draws a new block

    def ready(self) -> None:
        """Make sure a row is left for the next frame (call before :func:`capture_frame`)."""
        if self.cursor[0] == self.BLOCK:
            self.drops = self._rng.random(self.BLOCK)
            self.noise = self._rng.standard_normal((self.BLOCK, self._rows, 3))
            self.cursor[0] = 0
