"""The overhead camera: samples true poses once a frame, adds Gaussian noise, sometimes
loses a frame. Randomness comes only from the Generator it is handed, drawn a block of
frames at a time (one draw of a few hundred numbers costs about what one of six does).

Off by default (the thesis's one camera), the multi-camera effects of recent small-size
vision (:class:`~keepout.sim.config.WorldConfig`'s ``cameras`` ... ``outage_duration``):
several cameras tile the field along x, neighbours overlapping; each has a systematic
offset, so an object in an overlap is reported by one or the other camera, 2 cm apart, as
the frames come; and outages, of one robot or the ball, or of a whole camera, leave an
object missing (NaN in its row) for a run of frames. Which camera sees an object is decided
from its true position at capture. With every effect off nothing more is drawn, so the
random stream (and every result) is the single camera's.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from keepout.sim.config import FieldGeometry, WorldConfig


class Observation(NamedTuple):
    """One camera frame as the vision system reports it (a named tuple: one is made every
    frame, and it builds in about half the time of a frozen dataclass).

    Attributes:
        time: when the frame was captured (simulated s), not when it arrived.
        names: robot names, in the order of ``poses``' rows.
        poses: (n, 3) noisy ``[x, y, theta]`` (m, m, rad), theta wrapped to (-pi, pi]; a
            row of NaN for a robot no camera saw (an outage).
        ball: (2,) noisy ball position (m; NaN when unseen), or None when the world has no
            ball.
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
def through_cameras(x: float, strips: np.ndarray, seen: np.ndarray) -> tuple[bool, float, float]:
    """Which camera reports an object at true ``x`` (m): of the cameras whose strip holds
    it and which see it this frame (``seen[c] > 0``), the one ``seen[-1]`` (a uniform in
    [0, 1)) picks; (False, 0, 0) when none does, else (True, its offset x, y)."""
    m = 0
    for c in range(strips.shape[0]):
        if strips[c, 0] <= x <= strips[c, 1] and seen[c] > 0.0:
            m += 1
    pick = int(seen[strips.shape[0]] * m)
    for c in range(strips.shape[0]):
        if strips[c, 0] <= x <= strips[c, 1] and seen[c] > 0.0:
            if pick == 0:
                return True, strips[c, 2], strips[c, 3]
            pick -= 1
    return False, 0.0, 0.0


@numba.njit(cache=True)
def outage_runs(u: np.ndarray, probability: float, left: np.ndarray, length: int) -> np.ndarray:
    """(frames, m) 1.0 where each of ``m`` things is up, 0.0 in an outage: one starts on a
    frame whose uniform ``u`` is below ``probability`` and lasts ``length`` frames;
    ``left`` (frames still out, per thing) carries runs from block to block."""
    up = np.ones(u.shape)
    for j in range(u.shape[1]):
        for k in range(u.shape[0]):
            if left[j] > 0:
                up[k, j] = 0.0
                left[j] -= 1
            elif u[k, j] < probability:
                up[k, j] = 0.0
                left[j] = length - 1
    return up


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
    strips: np.ndarray,
    seen: np.ndarray,
) -> int:
    """One camera frame of the true state in ``qpos``: the next row of the block
    (``cursor[0]``, advanced), its drop number, then the noisy poses (the true pose, its angle
    wrapped to (-pi, pi], plus ``noise * sigma``, wrapped again) and, when
    ``ball_qpos`` >= 0, the noisy ball, written as ``[time, x, y, theta, ..., ball x, y]``
    into ``out``. With cameras in ``strips`` (rows ``[x min, x max, offset x, offset y]``;
    none: one perfect camera) each object goes :func:`through_cameras` with its row of
    ``seen[k]``: the reporting camera's offset added, or NaN when none sees it. Returns 1,
    or 0 when the frame is lost (compiled: the camera runs every frame, and the engine's
    frame calls it too)."""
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
        if strips.shape[0]:
            ok, dx, dy = through_cameras(qpos[qpos_index[i, 0]], strips, seen[k, i])
            out[1 + 3 * i] += dx if ok else math.nan
            out[2 + 3 * i] += dy if ok else math.nan
            out[3 + 3 * i] += 0.0 if ok else math.nan
    if ball_qpos >= 0:
        for j in range(2):
            out[1 + 3 * n + j] = qpos[ball_qpos + j] + noise[k, n, j] * ball_sigma
        if strips.shape[0]:
            ok, dx, dy = through_cameras(qpos[ball_qpos], strips, seen[k, n])
            out[1 + 3 * n] += dx if ok else math.nan
            out[2 + 3 * n] += dy if ok else math.nan
    return 1


class Camera:
    """Noise and frame loss of the overhead vision system, and (``config``'s camera effects,
    on a field ``field_length`` m long) its cameras' disagreement and outages.

    Each frame takes one row of a block of standard normals (the robots' poses, then the
    ball's position) and one uniform (the drop), drawn ``BLOCK`` frames at a time from the
    Generator; setting :attr:`rng` starts a new block (and ends every outage). ``noise``,
    ``drops`` and ``cursor`` (the next row) are what :func:`capture_frame` reads, with
    ``strips`` (the cameras) and ``seen`` (per frame and object, whether each camera sees it
    and the uniform that picks one); :meth:`ready` refills them. The cameras' offsets are
    drawn once, when the camera is made (their calibration).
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
        *,
        config: WorldConfig | None = None,
        field_length: float = FieldGeometry().length,
    ) -> None:
        self.names = names
        self.sigma = np.array([position_noise, position_noise, angle_noise])
        self.ball_sigma = float(position_noise)
        self.drop_probability = float(drop_probability)
        self._rows = len(names) + ball
        self.cursor = np.zeros(1, dtype=np.int64)
        self.noise = np.zeros((self.BLOCK, self._rows, 3))
        self.drops = np.zeros(self.BLOCK)
        self.config = config if config is not None and config.camera_effects else None
        self.strips = np.zeros((0, 4))
        n = 0 if self.config is None else self.config.cameras
        self.seen = np.zeros((self.BLOCK, self._rows, n + 1))
        self._object_left = np.zeros(self._rows, dtype=np.int64)
        self._camera_left = np.zeros(n, dtype=np.int64)
        if self.config is not None:
            self.strips = camera_strips(self.config, field_length, rng)
        self.rng = rng

    @property
    def rng(self) -> np.random.Generator:
        return self._rng

    @rng.setter
    def rng(self, rng: np.random.Generator) -> None:
        self._rng = rng
        self.cursor[0] = self.BLOCK  # the next frame draws a new block
        self._object_left[:] = 0
        self._camera_left[:] = 0

    def ready(self) -> None:
        """Make sure a row is left for the next frame (call before :func:`capture_frame`)."""
        if self.cursor[0] == self.BLOCK:
            # in place, the same numbers as new arrays: a bundle holding them stays good
            self._rng.random(out=self.drops)
            self._rng.standard_normal(out=self.noise)
            if self.config is not None:
                self.seen[...] = self._draw_seen(self.config)
            self.cursor[0] = 0

    def _draw_seen(self, config: WorldConfig) -> np.ndarray:
        """The next block of ``seen``: outage runs of every object and camera, and the
        uniforms that pick a camera in an overlap."""
        rng, block, n = self._rng, self.BLOCK, config.cameras
        length = config.outage_frames
        objects = np.ones((block, self._rows))
        if config.outage_rate:
            objects = outage_runs(rng.random((block, self._rows)),
                                  -math.expm1(-config.outage_rate * config.frame_dt),
                                  self._object_left, length)
        cameras = np.ones((block, n))
        if config.camera_outage_rate:
            cameras = outage_runs(rng.random((block, n)),
                                  -math.expm1(-config.camera_outage_rate * config.frame_dt),
                                  self._camera_left, length)
        seen = np.empty((block, self._rows, n + 1))
        seen[:, :, :n] = objects[:, :, None] * cameras[:, None, :]
        seen[:, :, n] = rng.random((block, self._rows)) if n > 1 else 0.0
        return seen


def camera_strips(config: WorldConfig, field_length: float,
                  rng: np.random.Generator) -> np.ndarray:
    """(cameras, 4) rows ``[x min, x max, offset x, offset y]`` (m): equal strips of the
    field's length, each reaching ``camera_overlap / 2`` into its neighbours' (the end
    ones without bound, past the walls), offset by +-``disagreement / 2`` in turn along one
    direction drawn from ``rng`` (none for a single camera, or without disagreement)."""
    n = config.cameras
    width = field_length / n
    strips = np.zeros((n, 4))
    for c in range(n):
        strips[c, 0] = -math.inf if c == 0 else -field_length / 2 + c * width \
            - config.camera_overlap / 2
        strips[c, 1] = math.inf if c == n - 1 else -field_length / 2 + (c + 1) * width \
            + config.camera_overlap / 2
    if n > 1 and config.disagreement:
        angle = rng.uniform(-math.pi, math.pi)
        half = config.disagreement / 2 * np.array([math.cos(angle), math.sin(angle)])
        for c in range(n):
            strips[c, 2:] = half if c % 2 == 0 else -half
    return strips
