"""The tracker's frame fold through filterpy's own ``predict`` and ``update``: the oracle for
:func:`keepout.control.tracker.observe_robots` and the ball's :func:`kalman_step`. Each fold
builds a filterpy ``KalmanFilter`` from a row of the tracker's public arrays, runs it, and
writes its mean and covariance back."""

from __future__ import annotations

from functools import partial

import numpy as np
from filterpy.kalman import KalmanFilter

from keepout.control.tracker import Tracker, constant_velocity, forget_commands

_ANGLE_AXIS = 2  # theta, in a robot's state


def filterpy_filter(mean: np.ndarray, covariance: np.ndarray, noise: np.ndarray) -> KalmanFilter:
    """filterpy's filter standing where a tracker's row does: ``mean`` (2m,), ``covariance``
    (2m, 2m), measuring the m positions with covariance ``noise`` (m, m)."""
    m = len(noise)
    kf = KalmanFilter(dim_x=2 * m, dim_z=m)
    kf.H = np.hstack([np.eye(m), np.zeros((m, m))])
    kf.R = np.array(noise, dtype=float)
    kf.x = np.array(mean, dtype=float).reshape(-1, 1)
    kf.P = np.array(covariance, dtype=float)
    return kf


def filterpy_step(
    kf: KalmanFilter, dt: float, sigmas: np.ndarray, z: np.ndarray, prior: np.ndarray | None,
    angle_axis: int,
) -> None:
    """filterpy's own predict and update: what :func:`kalman_step` compiles. ``prior`` (the
    own robot's mean replayed through its commands) replaces the constant-velocity mean."""
    n = len(sigmas)
    f, q = np.empty((2 * n, 2 * n)), np.empty((2 * n, 2 * n))
    constant_velocity.py_func(dt, sigmas, f, q)
    z = np.array(z, dtype=float).reshape(-1, 1)
    u = np.zeros((2 * n, 1)) if prior is None else prior.reshape(-1, 1) - f @ kf.x
    if angle_axis >= 0:
        a = angle_axis
        predicted = f[a] @ kf.x[:, 0] + u[a, 0]
        z[a, 0] = predicted + (z[a, 0] - predicted + np.pi) % (2 * np.pi) - np.pi
    kf.predict(u=u, B=np.eye(2 * n), F=f, Q=q)
    kf.update(z)


def fold_robots(tracker: Tracker, poses: np.ndarray, rows: np.ndarray, t: float) -> None:
    """:meth:`Tracker.fold_robots` filter by filter, through filterpy."""
    n = tracker.n_commands
    for name in tracker.names:
        i = tracker.row(name)
        hits = np.flatnonzero(rows == i)
        if not len(hits) or not np.isfinite(poses[hits[0]]).all():
            continue
        kf = filterpy_filter(tracker.means[i], tracker.covariances[i], tracker.pose_covariance)
        prior = None
        if i == tracker.own_row:
            prior = tracker.response.replay(tracker.means[i], float(tracker.times[i]), t,
                                            tracker.command_times[:n], tracker.commands[:n])
        filterpy_step(kf, t - tracker.times[i], tracker.process_sigmas[i], poses[hits[0]],
                      prior, _ANGLE_AXIS)
        tracker.means[i], tracker.covariances[i], tracker.times[i] = kf.x[:, 0], kf.P, t
    own_time = tracker.times[tracker.own_row] if tracker.own_row >= 0 else t
    tracker.n_commands = forget_commands(tracker.command_times, tracker.commands,
                                         tracker.n_commands, min(t, own_time))


def fold_ball(tracker: Tracker, ball: np.ndarray, t: float) -> None:
    """:meth:`Tracker.fold_ball` through filterpy."""
    kf = filterpy_filter(tracker.ball_mean, tracker.ball_covariance, tracker.ball_noise)
    filterpy_step(kf, t - tracker.ball_time, tracker.ball_sigmas, ball, None, -1)
    tracker.ball_mean[:], tracker.ball_covariance[:] = kf.x[:, 0], kf.P


def install(tracker: Tracker) -> Tracker:
    """Make ``tracker`` fold every frame through filterpy instead of the kernels; returns it."""
    tracker.fold_robots = partial(fold_robots, tracker)
    tracker.fold_ball = partial(fold_ball, tracker)
    return tracker
