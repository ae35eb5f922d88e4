"""The ball: each robot's compiled filter of it.

Each robot's view tracks the ball from the camera's frames with a constant-velocity Kalman
filter whose prediction rolls the ball down at the floor's rolling deceleration (a rolling
golf ball slows at a near-constant rate until it stops). A kick or a bounce changes the
velocity in one step, which a smooth filter would follow only over many frames; so an
innovation gate restarts the estimate when a measurement lies more than ``gate`` standard
deviations from the prediction: at the measured position, moving with the displacement since
the last estimate, that velocity as uncertain as a new ball's (the frame may have caught
the kick part way), so the next frames set it.

Each view's filter is ``mean`` [x, y, vx, vy] (m, m/s), ``covariance`` (4, 4) and ``status``
[time of the last frame folded in (s), seen (0/1), restarts so far].

Where robots handle the ball (kickers, dribblers) is the physics loop's ball hook
(:func:`~keepout.sim.world.advance_steps`), between ``mj_step1`` and ``mj_step2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from keepout.compiled import hypot
from keepout.control.tracker import TIME_EPS, kalman_step

_TIME, _SEEN, _RESTARTS = range(3)


@dataclass(frozen=True)
class BallFilterConfig:
    """How every view filters the ball (SI units).

    Attributes:
        rolling_deceleration: the floor's rolling deceleration of the ball, m/s^2.
        acceleration_noise: white-acceleration standard deviation of the ball, m/s^2.
        gate: innovations beyond this many standard deviations restart the estimate.
        initial_speed_std: velocity uncertainty of a freshly seen ball, m/s.
    """

    # measured with ball.xml's rolling friction: a ball rolled at 0.5 and 2 m/s slows by
    # 0.36 m/s in a second (tests/soccer/test_ball_physics.py)
    rolling_deceleration: float = 0.36
    acceleration_noise: float = 0.5  # a rolling ball is well modelled: kicks pass the gate
    gate: float = 6.0
    initial_speed_std: float = 1.0

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"BallFilterConfig.{name} must be positive and finite, "
                                 f"got {value!r}")

    def numbers(self, position_noise: float) -> np.ndarray:
        """``[rolling_deceleration, acceleration_noise, gate, initial_speed_std,
        position_noise]`` for the kernels."""
        return np.array([self.rolling_deceleration, self.acceleration_noise, self.gate,
                         self.initial_speed_std, position_noise])


@numba.njit(cache=True)
def roll_into(mean: np.ndarray, dt: float, deceleration: float, out: np.ndarray) -> None:
    """The ball ``dt`` later rolling to a stop at ``deceleration`` (m/s^2)."""
    vx, vy = mean[2], mean[3]
    speed = hypot(vx, vy)
    if speed <= deceleration * dt:  # stops within dt, after speed / deceleration
        t = speed / deceleration
        out[0], out[1] = mean[0] + 0.5 * vx * t, mean[1] + 0.5 * vy * t
        out[2], out[3] = 0.0, 0.0
        return
    slow = 1.0 - deceleration * dt / speed  # the velocity's factor after dt
    grow = dt - 0.5 * deceleration * dt * dt / speed  # the distance's factor
    out[0], out[1] = mean[0] + vx * grow, mean[1] + vy * grow
    out[2], out[3] = vx * slow, vy * slow


@numba.njit(cache=True)
def ball_observe(mean: np.ndarray, covariance: np.ndarray, status: np.ndarray, t: float,
                 z: np.ndarray, numbers: np.ndarray) -> None:
    """Fold the ball measured at ``z`` (m), captured at ``t`` (s), into one view's filter
    (``numbers``: :meth:`BallFilterConfig.numbers`). A non-finite ``z`` is a missed
    detection; a frame no newer than the last is skipped."""
    if not (math.isfinite(z[0]) and math.isfinite(z[1])):
        return
    deceleration, sigma, gate, speed_std, noise = (numbers[0], numbers[1], numbers[2],
                                                   numbers[3], numbers[4])
    r = noise * noise
    if status[_SEEN] == 0.0:
        _restart(mean, covariance, z, 0.0, 0.0, r, speed_std * speed_std)
        status[_TIME], status[_SEEN] = t, 1.0
        return
    dt = t - status[_TIME]
    if dt <= TIME_EPS:
        return
    prior = np.empty(4)
    roll_into(mean, dt, deceleration, prior)
    # the innovation's covariance: H (F P F^T + Q) H^T + R, F constant velocity over dt
    dt2 = dt * dt
    q_pos = sigma * sigma * (dt2 * dt2) / 4.0  # dt**4 as numba computes it (add_process_noise)
    s = np.empty((2, 2))
    for i in range(2):
        for j in range(2):
            s[i, j] = (covariance[i, j] + dt * (covariance[i + 2, j] + covariance[i, j + 2])
                       + dt * dt * covariance[i + 2, j + 2])
        s[i, i] += q_pos + r
    det = s[0, 0] * s[1, 1] - s[0, 1] * s[1, 0]
    yx, yy = z[0] - prior[0], z[1] - prior[1]
    distance2 = (s[1, 1] * yx * yx - (s[0, 1] + s[1, 0]) * yx * yy + s[0, 0] * yy * yy) / det
    if distance2 > gate * gate:  # a kick or a bounce: start again from here
        vx, vy = (z[0] - mean[0]) / dt, (z[1] - mean[1]) / dt
        _restart(mean, covariance, z, vx, vy, r, speed_std * speed_std + 2.0 * r / (dt * dt))
        status[_RESTARTS] += 1.0
    else:
        sigmas = np.array([sigma, sigma])
        kalman_step(mean, covariance, dt, sigmas, np.diag(np.array([r, r])), z, prior, True,
                    -1)
    status[_TIME] = t


@numba.njit(cache=True)
def _restart(mean: np.ndarray, covariance: np.ndarray, z: np.ndarray, vx: float, vy: float,
             position_var: float, speed_var: float) -> None:
    mean[0], mean[1], mean[2], mean[3] = z[0], z[1], vx, vy
    covariance[:, :] = 0.0
    covariance[0, 0] = covariance[1, 1] = position_var
    covariance[2, 2] = covariance[3, 3] = speed_var


@numba.njit(cache=True)
def ball_extrapolate_into(mean: np.ndarray, status: np.ndarray, time: float,
                          deceleration: float, out: np.ndarray) -> None:
    """One view's ball carried to ``time`` (s), rolling; NaN when it has not been seen."""
    if status[_SEEN] == 0.0:
        out[:] = math.nan
        return
    dt = time - status[_TIME]
    if dt <= TIME_EPS:
        out[:] = mean
        return
    roll_into(mean, dt, deceleration, out)
