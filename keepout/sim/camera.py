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
def add_noise(true_poses: np.ndarray, noise: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """``true_poses + noise[:n] * sigma`` (``n`` poses) with the angles wrapped to (-pi, pi],
    as :func:`wrap_angle` does (compiled: the camera runs every frame)."""
    out = np.empty_like(true_poses)
    for i in range(true_poses.shape[0]):
        for j in range(3):
            out[i, j] = true_poses[i, j] + noise[i, j] * sigma[j]
        out[i, 2] = math.pi - (math.pi - out[i, 2]) % (2 * math.pi)
    return out


class Camera:
    """Noise and frame loss of the overhead vision system.

    Each frame takes one row of a block of standard normals (the robots' poses, then the
    ball's position) and one uniform (the drop), drawn ``BLOCK`` frames at a time from the
    Generator; setting :attr:`rng` starts a new block.
    """

    BLOCK = 128  # frames of random numbers drawn at once

    def __init__(
        self,
        names: tuple[str, ...],
        position_noise: float,
        angle_noise: float,
        drop_probability: float,
        rng: np.random.Generator,
    ) -> None:
        self.names = names
        self._sigma = np.array([position_noise, position_noise, angle_noise])
        self._ball_sigma = position_noise
        self.drop_probability = drop_probability
        self.rng = rng

    @property
    def rng(self) -> np.random.Generator:
        return self._rng

    @rng.setter
    def rng(self, rng: np.random.Generator) -> None:
        self._rng = rng
        self._next = self.BLOCK  # the next frame draws a new block

    def _draw_block(self, n_rows: int) -> None:
        self._drops = self._rng.random(self.BLOCK)
        self._noise = self._rng.standard_normal((self.BLOCK, n_rows, 3))
        self._next = 0

    def capture(
        self, time: float, true_poses: np.ndarray, true_ball: np.ndarray | None
    ) -> Observation | None:
        """Observe the true state; None when this frame is lost."""
        n_rows = len(true_poses) + (true_ball is not None)
        if self._next == self.BLOCK or self._noise.shape[1] != n_rows:
            self._draw_block(n_rows)
        k = self._next
        self._next = k + 1
        if self._drops[k] < self.drop_probability:
            return None
        noise = self._noise[k]
        poses = add_noise(true_poses, noise, self._sigma)
        ball = None
        if true_ball is not None:
            ball = true_ball + noise[-1, :2] * self._ball_sigma
        return Observation(time=time, names=self.names, poses=poses, ball=ball)
