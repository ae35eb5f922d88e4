"""The overhead camera: samples true poses once a frame, adds Gaussian noise, sometimes
loses a frame. Randomness comes only from the Generator it is handed.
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
    """``true_poses + noise * sigma`` with the angles wrapped to (-pi, pi], as
    :func:`wrap_angle` does (compiled: the camera runs every frame)."""
    out = np.empty_like(true_poses)
    for i in range(true_poses.shape[0]):
        for j in range(3):
            out[i, j] = true_poses[i, j] + noise[i, j] * sigma[j]
        out[i, 2] = math.pi - (math.pi - out[i, 2]) % (2 * math.pi)
    return out


class Camera:
    """Noise and frame loss of the overhead vision system."""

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

    def capture(
        self, time: float, true_poses: np.ndarray, true_ball: np.ndarray | None
    ) -> Observation | None:
        """Observe the true state; None when this frame is lost."""
        rng = self.rng
        if self.drop_probability > 0.0 and rng.random() < self.drop_probability:
            return None
        poses = add_noise(true_poses, rng.normal(size=true_poses.shape), self._sigma)
        ball = None
        if true_ball is not None:
            ball = true_ball + rng.normal(size=2) * self._ball_sigma
        return Observation(time=time, names=self.names, poses=poses, ball=ball)
