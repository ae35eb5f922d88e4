"""The tracker's frame fold through filterpy's own ``predict`` and ``update``: the oracle for
:func:`keepout.control.tracker.observe_robots` and the ball's :func:`kalman_step`."""

from __future__ import annotations

from functools import partial

import numpy as np
from filterpy.kalman import KalmanFilter

from keepout.control.tracker import Tracker, constant_velocity, forget_commands

_ANGLE_AXIS = 2  # theta, in a robot's state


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
    """:meth:`Tracker._fold_robots` filter by filter, through ``tracker.filters``."""
    n = tracker.n_commands
    for name in tracker.names:
        i = tracker.row(name)
        hits = np.flatnonzero(rows == i)
        if not len(hits) or not np.isfinite(poses[hits[0]]).all():
            continue
        kf = tracker.filters[name]
        prior = None
        if i == tracker.own_row:
            prior = tracker.response.replay(tracker.means[i], float(tracker.times[i]), t,
                                            tracker.command_times[:n], tracker.commands[:n])
        filterpy_step(kf, t - tracker.times[i], tracker.process_sigmas[i], poses[hits[0]],
                      prior, _ANGLE_AXIS)
        tracker.means[i], tracker.covariances[i], tracker.times[i] = kf.x[:, 0], kf.P, t
        kf.x, kf.P = tracker.means[i, :, None], tracker.covariances[i]  # views again
    own_time = tracker.times[tracker.own_row] if tracker.own_row >= 0 else t
    tracker.n_commands = forget_commands(tracker.command_times, tracker.commands,
                                         tracker.n_commands, min(t, own_time))


def fold_ball(tracker: Tracker, ball: np.ndarray, t: float) -> None:
    """:meth:`Tracker._fold_ball` through the ball's filterpy filter."""
    filterpy_step(tracker._ball, t - tracker._ball_time, tracker._ball_sigmas, ball, None, -1)


def install(tracker: Tracker) -> Tracker:
    """Make ``tracker`` fold every frame through filterpy instead of the kernels; returns it."""
    tracker._fold_robots = partial(fold_robots, tracker)
    tracker._fold_ball = partial(fold_ball, tracker)
    return tracker
