"""Kalman tracking of robots and ball from delayed, noisy camera frames (§6.1.2, §7.1.1).

Each agent owns one :class:`Tracker`: the latency makes the game partially observable and
every player has a *separate* view. A robot's filter is a Kalman filter over
``[x, y, theta, vx, vy, omega]`` (field frame, m, rad, m/s, rad/s); the ball's is over
``[x, y, vx, vy]``. The latent estimates sit at the capture time of the last frame.

The asymmetry of the thesis lives here. For its *own* robot the tracker knows the commands
it has sent, so its filter predicts with them (through :class:`ResponseModel`), and
:meth:`Tracker.predict_own` replays the commands sent but not yet executed to give the state
when the next command lands. An *opponent*'s commands are unknown: its estimate can only be
extrapolated at constant velocity (:meth:`Tracker.extrapolate`), which lags a sudden change
of direction by about speed x latency -- what lets a robot fake its opponent.

Speed: every agent tracks every robot every frame, so the robots' filters are rows of
stacked arrays (a row's mean and covariance) and one compiled call folds a whole camera
frame into all of them. The tests hold that call to filterpy's own
``predict`` and ``update`` (``tests/oracles/tracker.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numba
import numpy as np
from numba.experimental import structref

from keepout.compiled import BundleType, define_bundle, held_bundle, hold_bundle, recurring_array
from keepout.control.response import ResponseModel, advance

if TYPE_CHECKING:
    from keepout.sim.robots import RobotKind

TIME_EPS = 1e-9  # s: times closer than this are the same instant
_POSE_AXES = 3  # x, y, theta
_ANGLE_AXIS = 2


class ObservationLike(Protocol):
    """What the tracker reads from a camera frame (``keepout.sim.camera.Observation``)."""

    time: float
    names: tuple[str, ...]
    poses: np.ndarray
    ball: np.ndarray | None


@dataclass(frozen=True)
class TrackerConfig:
    """Noise levels of the filters (SI units); the camera values match ``WorldConfig``.

    Attributes:
        position_noise: camera position standard deviation, m.
        angle_noise: camera orientation standard deviation, rad.
        own_acceleration_noise: white-acceleration standard deviation of the own robot,
            i.e. how far the real response departs from the response model, m/s^2 (default).
        opponent_acceleration_noise: the same for robots whose commands are unknown, m/s^2
            (default: about an omni robot's rated acceleration).
        own_angular_noise / opponent_angular_noise: angular counterparts, rad/s^2 (default).
        ball_acceleration_noise: the ball rolls and bounces, m/s^2 (default).
        initial_speed_std: velocity uncertainty of a freshly seen object, m/s (default).
    """

    position_noise: float = 0.002
    angle_noise: float = float(np.deg2rad(1.0))
    own_acceleration_noise: float = 0.5
    opponent_acceleration_noise: float = 4.0
    own_angular_noise: float = 10.0
    opponent_angular_noise: float = 20.0
    ball_acceleration_noise: float = 3.0
    initial_speed_std: float = 1.0

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"TrackerConfig.{name} must be positive and finite, got {value!r}")


@dataclass(frozen=True)
class Estimate:
    """A tracker's estimate at a time: the ``mean`` (n,) (a robot's ``[x, y, theta, vx, vy,
    omega]``, the ball's ``[x, y, vx, vy]``) and its ``covariance`` (n, n)."""

    time: float
    mean: np.ndarray
    covariance: np.ndarray

    @property
    def position(self) -> np.ndarray:
        return self.mean[:2]

    @property
    def velocity(self) -> np.ndarray:
        half = len(self.mean) // 2
        return self.mean[half : half + 2]


# -- kernels ---------------------------------------------------------------------------------


@numba.njit(cache=True)
def add_process_noise(dt: float, sigmas: np.ndarray, p: np.ndarray) -> None:
    """Add to ``p`` the discrete white-acceleration noise of ``dt``, one standard deviation
    per axis (positions first, then their rates)."""
    n = sigmas.shape[0]
    # dt**4 and dt**3 as numba computes them (by squaring), so that the kernel run as plain
    # Python (NUMBA_DISABLE_JIT) gives the same bits; Python's ** rounds once
    dt2 = dt * dt
    dt3, dt4 = dt * dt2, dt2 * dt2
    for i in range(n):
        var = sigmas[i] * sigmas[i]
        p[i, i] += var * dt4 / 4.0
        p[i, i + n] += var * dt3 / 2.0
        p[i + n, i] += var * dt3 / 2.0
        p[i + n, i + n] += var * dt * dt


@numba.njit(cache=True)
def constant_velocity(dt: float, sigmas: np.ndarray, f: np.ndarray, q: np.ndarray) -> None:
    """Fill ``F`` (constant velocity over ``dt``) and ``Q`` (:func:`add_process_noise`) for
    positions followed by their rates."""
    n = sigmas.shape[0]
    f[:, :] = 0.0
    q[:, :] = 0.0
    for i in range(2 * n):
        f[i, i] = 1.0
    for i in range(n):
        f[i, i + n] = dt
    add_process_noise(dt, sigmas, q)


@numba.njit(cache=True)
def spd_inverse_into(s: np.ndarray, a: np.ndarray, inv: np.ndarray) -> None:
    """Inverse of a small symmetric positive-definite matrix ``s`` into ``inv``, by
    Gauss-Jordan elimination on the scratch ``a`` (no pivoting needed: the pivots of an SPD
    matrix stay positive)."""
    m = s.shape[0]
    for i in range(m):
        for j in range(m):
            a[i, j] = s[i, j]
            inv[i, j] = 1.0 if i == j else 0.0
    for c in range(m):
        pivot = a[c, c]
        for j in range(m):
            a[c, j] /= pivot
            inv[c, j] /= pivot
        for i in range(m):
            if i != c:
                factor = a[i, c]
                for j in range(m):
                    a[i, j] -= factor * a[c, j]
                    inv[i, j] -= factor * inv[c, j]


@numba.njit(cache=True)
def leading_product_into(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """``out = a[:, :m] @ b`` for a small (m, m) ``b``, as plain loops (no BLAS call)."""
    m = b.shape[0]
    for i in range(a.shape[0]):
        for j in range(m):
            total = 0.0
            for c in range(m):
                total += a[i, c] * b[c, j]
            out[i, j] = total


@numba.njit(cache=True)
def predict_mean_into(
    means: np.ndarray, times: np.ndarray, row: int, time: float, command_times: np.ndarray,
    commands: np.ndarray, n_commands: int, response: np.ndarray, out: np.ndarray,
) -> None:
    """The own robot's mean (row ``row``) at ``time``, replaying the first ``n_commands``
    commands through the response model (``response``: its numbers) -- what
    :meth:`Tracker.predicted_own_state` returns, for compiled callers."""
    start = times[row]
    if time <= start + TIME_EPS:
        out[:] = means[row]
    else:
        advance(means[row], start, time, command_times[:n_commands], commands[:n_commands],
                response, out)


@numba.njit(cache=True)
def extrapolate_mean_into(means: np.ndarray, times: np.ndarray, row: int, time: float,
                          out: np.ndarray) -> None:
    """Row ``row``'s mean carried to ``time`` at constant velocity -- all one knows of an
    opponent (:meth:`Tracker.extrapolated_state`, for compiled callers)."""
    dt = time - times[row]
    if dt <= TIME_EPS:
        dt = 0.0
    for j in range(3):
        out[j] = means[row, j] + dt * means[row, j + 3]
        out[j + 3] = means[row, j + 3]


@numba.njit(cache=True)
def kalman_step(
    x: np.ndarray,
    p: np.ndarray,
    dt: float,
    sigmas: np.ndarray,
    r: np.ndarray,
    z: np.ndarray,
    prior: np.ndarray,
    use_prior: bool,
    angle_axis: int,
) -> None:
    """One predict and update, in place on ``x`` (2m,) and ``P`` (2m, 2m): the algebra of
    filterpy's ``predict(u, B=I)`` then ``update`` (Joseph form), written out for a
    constant-velocity ``F`` and an ``H`` that measures the m positions, because it runs for
    every robot an agent tracks, every frame (all its scratch is one allocation).

    The predicted mean is ``prior`` when ``use_prior`` (the own robot's replayed commands),
    else constant velocity. The measured angle (axis ``angle_axis``, -1 for none) is unwrapped
    to the prediction, so a heading is tracked continuously across the +-pi seam.
    """
    m = z.shape[0]
    n = 2 * m
    scratch = np.empty((4, n, n))
    pf, pp, a, small = scratch[0], scratch[1], scratch[2], scratch[3]
    # the innovation covariance S and its inverse side by side, later K R in their place
    s_mat, s_inv, kr = small[:m, :m], small[:m, m:], small[:, :m]
    xp = np.empty(n)
    for i in range(n):
        xp[i] = prior[i] if use_prior else x[i] + (dt * x[i + m] if i < m else 0.0)
    # P F^T, then F (P F^T) + Q, using F = I + dt (positions <- rates)
    for i in range(n):
        for j in range(n):
            pf[i, j] = p[i, j] + (dt * p[i, j + m] if j < m else 0.0)
    for i in range(n):
        for j in range(n):
            pp[i, j] = pf[i, j] + (dt * pf[i + m, j] if i < m else 0.0)
    add_process_noise(dt, sigmas, pp)
    # innovation covariance S = H pp H^T + R, its inverse, and the gain K = pp H^T S^-1
    for i in range(m):
        for j in range(m):
            s_mat[i, j] = pp[i, j] + r[i, j]
    spd_inverse_into(s_mat, pf[:m, :m], s_inv)  # pf is free again
    gain = pf[:, :m]
    leading_product_into(pp, s_inv, gain)
    y = np.empty(m)
    for i in range(m):
        y[i] = z[i] - xp[i]
    if angle_axis >= 0:
        y[angle_axis] = (y[angle_axis] + np.pi) % (2 * np.pi) - np.pi
    for i in range(n):
        total = xp[i]
        for j in range(m):
            total += gain[i, j] * y[j]
        x[i] = total
    # Joseph form: (I - K H) pp (I - K H)^T + K R K^T
    for i in range(n):
        for j in range(n):
            total = 0.0
            for c in range(m):
                total += gain[i, c] * pp[c, j]
            a[i, j] = pp[i, j] - total
    leading_product_into(gain, r, kr)
    for i in range(n):
        for j in range(n):
            total = a[i, j]
            for c in range(m):
                total += -a[i, c] * gain[j, c] + kr[i, c] * gain[j, c]
            p[i, j] = total


@numba.njit(cache=True)
def observe_robots(
    xs: np.ndarray,
    ps: np.ndarray,
    times: np.ndarray,
    sigmas: np.ndarray,
    r: np.ndarray,
    poses: np.ndarray,
    rows: np.ndarray,
    t: float,
    own_row: int,
    command_times: np.ndarray,
    commands: np.ndarray,
    n_commands: int,
    response: np.ndarray,
) -> int:
    """Fold one frame's poses, captured at ``t``, into the robots' filters: pose ``k`` goes
    to row ``rows[k]`` (-1: no filter yet). A non-finite pose is a missed detection. The own
    robot's prior is its replayed commands (the first ``n_commands``); ``response`` holds
    the :class:`ResponseModel` numbers. Then forgets the commands superseded before ``t``
    (:func:`forget_commands`) and returns how many remain."""
    prior = np.empty(xs.shape[1])
    in_flight_times, in_flight = command_times[:n_commands], commands[:n_commands]
    for k in range(poses.shape[0]):
        i = rows[k]
        if i < 0:
            continue
        z = poses[k]
        if not (np.isfinite(z[0]) and np.isfinite(z[1]) and np.isfinite(z[2])):
            continue
        use_prior = i == own_row
        if use_prior:
            advance(xs[i], times[i], t, in_flight_times, in_flight, response, prior)
        kalman_step(xs[i], ps[i], t - times[i], sigmas[i], r, z, prior, use_prior, _ANGLE_AXIS)
        times[i] = t
    # keep what the own filter will still replay: it stands at t unless its pose was missing
    own_time = times[own_row] if own_row >= 0 else t
    return forget_commands(command_times, commands, n_commands, min(t, own_time))


@numba.njit(cache=True)
def extrapolate_into(
    x: np.ndarray, p: np.ndarray, dt: float, sigmas: np.ndarray, state: np.ndarray,
    covariance: np.ndarray,
) -> None:
    """Constant-velocity extrapolation by ``dt``: ``F x`` and ``F P F^T + Q``."""
    n = x.shape[0]
    f = np.empty((n, n))
    q = np.empty((n, n))
    constant_velocity(dt, sigmas, f, q)
    state[:] = f @ x
    covariance[:, :] = f @ p @ f.T + q


@numba.njit(cache=True)
def forget_commands(times: np.ndarray, commands: np.ndarray, n: int, time: float) -> int:
    """Drop the commands superseded before ``time`` (keep the one in effect then, and later
    ones) from the first ``n``, in place; returns how many remain."""
    keep_from = 0
    for i in range(1, n):
        if times[i] > time + TIME_EPS:
            break
        keep_from = i
    if keep_from:
        for i in range(n - keep_from):
            times[i] = times[i + keep_from]
            commands[i, :] = commands[i + keep_from, :]
    return n - keep_from


@structref.register
class TrackerArraysType(BundleType):
    """numba's type of :class:`TrackerArrays`."""


class TrackerArrays(structref.StructRefProxy):
    """A tracker's stacked arrays as one argument of a compiled call
    (:mod:`keepout.compiled`), for the agent's frame and the fused keepout frames;
    :meth:`Tracker.arrays` builds it."""


define_bundle(TrackerArrays, TrackerArraysType, (
    "means", "covariances", "times", "process_sigmas", "pose_covariance", "response",
    "command_times", "commands", "opponent_rows",
))


@numba.njit(cache=True)
def tracker_arrays(
    means: np.ndarray, covariances: np.ndarray, times: np.ndarray, process_sigmas: np.ndarray,
    pose_covariance: np.ndarray, response: np.ndarray, command_times: np.ndarray,
    commands: np.ndarray, opponent_rows: np.ndarray,
) -> TrackerArrays:
    return TrackerArrays(means, covariances, times, process_sigmas, pose_covariance, response,
                         command_times, commands, opponent_rows)


class Tracker:
    """One agent's view of the field: its own robot predicted, everything else latent.

    Feed it every observation that arrives (:meth:`observe`) and every command the agent
    sends (:meth:`record_command`, the body velocity the wheels were told to produce).

    Each robot's filter is its rows of stacked arrays, public for the compiled agent frame, which
    reads them directly; they are reallocated as robots and commands are added, so read
    them afresh at every call and never keep them (or take them as one bundle,
    :meth:`arrays`, which is built again when they are): ``means`` (rows, 6),
    ``covariances`` (rows, 6, 6), ``times`` (the capture time each row stands at, s),
    ``process_sigmas`` (rows, 3), ``own_row``,
    ``opponent_rows``; the commands in flight are ``command_times[:n_commands]`` (when each
    takes effect, s) and ``commands[:n_commands]`` (body velocities); ``response_numbers``
    is the response model as one array (:attr:`ResponseModel.numbers`). The ball's filter
    is ``ball_mean`` [x, y, vx, vy], ``ball_covariance`` (4, 4) and ``ball_time`` (its
    capture time, s), with its measurement noise ``ball_noise`` (2, 2) and acceleration
    noise ``ball_sigmas`` (2,); ``ball_seen`` says whether it has been seen.

    A frame is folded in by :meth:`fold_robots` and :meth:`fold_ball` (the kernels); the
    tests install their filterpy oracle there (``tests/oracles/tracker.py``).
    """

    def __init__(
        self,
        own: str,
        kind: RobotKind,
        command_latency: float,
        config: TrackerConfig | None = None,
        response: ResponseModel | None = None,
    ) -> None:
        if not np.isfinite(command_latency) or command_latency < 0:
            raise ValueError(f"command_latency must be finite and >= 0, got {command_latency!r}")
        self.own = own
        self.kind = kind
        self.command_latency = float(command_latency)
        self.config = config if config is not None else TrackerConfig()
        self.response = response if response is not None else ResponseModel.of(kind)
        c = self.config
        self._pose_r = np.array([c.position_noise, c.position_noise, c.angle_noise])
        self.pose_covariance = np.diag(self._pose_r**2)
        self.response_numbers = self.response.numbers
        # one array per set of rows (opponents' rows, a frame's layout), kept across trials
        # so that bundles holding them are too
        self._row_arrays: dict[tuple[int, ...], np.ndarray] = {}
        self.opponent_rows = self._rows_array(())
        self._row: dict[str, int] = {}
        self.own_row = -1
        self.means = np.zeros((4, 2 * _POSE_AXES))  # stacked filter means, one row a robot
        self.covariances = np.zeros((4, 2 * _POSE_AXES, 2 * _POSE_AXES))
        self.times = np.zeros(4)  # the capture time each filter stands at, s
        self.process_sigmas = np.zeros((4, _POSE_AXES))  # process noise per robot
        self._rows_by_names: dict[tuple[str, ...], np.ndarray] = {}
        self._initial_covariance = np.diag(
            np.concatenate([self._pose_r**2, np.full(_POSE_AXES, c.initial_speed_std**2)])
        )
        self._ball_r = np.full(2, c.position_noise)
        self.ball_noise = np.diag(self._ball_r**2)
        self.ball_sigmas = np.full(2, c.ball_acceleration_noise)
        self.ball_mean = np.zeros(4)
        self.ball_covariance = np.zeros((4, 4))
        self.ball_time = 0.0
        self.ball_seen = False
        self.command_times = np.zeros(16)  # when each command takes effect, s
        self.commands = np.zeros((16, 3))  # body velocities [vx, vy, omega]
        self.n_commands = 0
        self.last_observation_time: float | None = None
        self._bundle: list[tuple] | None = None  # arrays(), and what each was built from
        # The last own prediction, for callers that ask again for the same instant (the
        # reference agent frame after a recording, say); any new input clears it.
        self._own_prediction: Estimate | None = None

    def reset(self) -> None:
        """Forget every robot, the ball and the commands (a new trial), as if new."""
        self._row = {}
        self.own_row = -1
        self.opponent_rows = self._rows_array(())
        self._rows_by_names = {}
        self.ball_seen = False
        self.n_commands = 0
        self.last_observation_time = None
        self._own_prediction = None

    # -- input ---------------------------------------------------------------------------

    def record_command(self, time: float, body_velocity: np.ndarray) -> None:
        """Remember a command sent at ``time``; it will act ``command_latency`` later."""
        v = np.asarray(body_velocity, dtype=float)
        if v.shape != (3,):
            raise ValueError(f"command must be 3 finite numbers at a finite time, got {v!r}")
        vx, vy, w = v.tolist()
        if not math.isfinite(vx + vy + w + time):
            raise ValueError(f"command must be 3 finite numbers at a finite time, got {v!r}")
        slot = self.reserve_command()
        self.command_times[slot] = time + self.command_latency
        self.commands[slot] = v
        self.commit_command(slot)

    def reserve_command(self) -> int:
        """The row of ``command_times`` and ``commands`` where the next command goes (the
        buffers grow when full). A compiled caller writes the command's landing time and
        body velocity there itself, then calls :meth:`commit_command`."""
        n = self.n_commands
        if n == len(self.command_times):
            self.command_times = np.concatenate([self.command_times, np.zeros(n)])
            self.commands = np.concatenate([self.commands, np.zeros((n, 3))])
        return n

    def commit_command(self, slot: int) -> None:
        """Count the command written at ``slot`` (from :meth:`reserve_command`)."""
        self.n_commands = slot + 1
        self._own_prediction = None

    def observe(self, observation: ObservationLike) -> None:
        """Fold in one camera frame; frames older than the last one are ignored."""
        t = float(observation.time)
        if self.last_observation_time is not None and t <= self.last_observation_time:
            return
        poses = np.asarray(observation.poses, dtype=float)
        rows = self._rows_by_names.get(observation.names)
        if rows is None:
            rows = self._admit(observation.names, poses, t)
        self.fold_robots(poses, rows, t)
        if observation.ball is not None:
            self._observe_ball(np.asarray(observation.ball, dtype=float), t)
        self.last_observation_time = t
        self._own_prediction = None

    def arrays(self) -> TrackerArrays:
        """The stacked arrays and the commands in flight as one bundle, built again once
        the tracker has replaced them (rows for more robots, a command buffer that grew, a
        new opponent, a reset). ``means`` stands for the rows' arrays and ``commands`` for
        the command buffers: each set is replaced together."""
        sources = (self.means, self.commands, self.opponent_rows)
        bundle = held_bundle(self._bundle, *sources)
        if bundle is None:
            bundle = tracker_arrays(
                self.means, self.covariances, self.times, self.process_sigmas,
                self.pose_covariance, self.response_numbers, self.command_times, self.commands,
                self.opponent_rows)
            self._bundle = hold_bundle(self._bundle, bundle, *sources)
        return bundle

    def layout(self, names: tuple[str, ...]) -> np.ndarray | None:
        """The rows of a frame's robots (``names``, in order) in the stacked arrays, once
        every one of them has a filter; None before. For compiled callers of
        :func:`observe_robots`, which follow their fold with :meth:`folded`."""
        return self._rows_by_names.get(names)

    def folded(self, time: float | None, n_commands: int) -> None:
        """Take in a compiled fold of frames (:func:`observe_robots` on these arrays): the
        capture time of the last frame folded in, and the commands left in flight."""
        self.n_commands = n_commands
        self.last_observation_time = time
        self._own_prediction = None

    # -- output --------------------------------------------------------------------------

    @property
    def names(self) -> tuple[str, ...]:
        """Robots seen so far."""
        return tuple(self._row)

    @property
    def opponents(self) -> tuple[str, ...]:
        return tuple(n for n in self._row if n != self.own)

    def has(self, name: str) -> bool:
        return name in self._row

    def row(self, name: str) -> int:
        """The row of ``name`` in the stacked arrays (``means``, ``times`` ...)."""
        i = self._row.get(name)
        if i is None:
            seen = ", ".join(self._row) or "none yet"
            raise ValueError(f"robot {name!r} has not been observed (seen: {seen})")
        return i

    def estimate(self, name: str) -> Estimate:
        """Latent (filtered) estimate at the capture time of the last frame that showed it."""
        i = self.row(name)
        return Estimate(float(self.times[i]), self.means[i].copy(), self.covariances[i].copy())

    def extrapolate(self, name: str, time: float) -> Estimate:
        """Constant-velocity extrapolation of a robot to ``time``: all one knows of an opponent."""
        i = self.row(name)
        dt = time - self.times[i]
        if dt <= TIME_EPS:
            return self.estimate(name)
        state, covariance = np.empty(6), np.empty((6, 6))
        extrapolate_into(self.means[i], self.covariances[i], dt, self.process_sigmas[i], state,
                         covariance)
        return Estimate(time, state, covariance)

    def extrapolated_state(self, name: str, time: float) -> np.ndarray:
        """The mean of :meth:`extrapolate` alone, for callers that need no covariance."""
        out = np.empty(6)
        extrapolate_mean_into(self.means, self.times, self.row(name), time, out)
        return out

    def predict_own(self, time: float) -> Estimate:
        """Own robot at ``time``, replaying the commands sent but not yet executed."""
        cached = self._own_prediction
        if cached is not None and cached.time == time:
            return cached
        i = self.row(self.own)
        start = float(self.times[i])
        if time <= start + TIME_EPS:
            prediction = Estimate(start, self.means[i].copy(), self.covariances[i].copy())
        else:
            # covariance: the model's error grows like a constant-velocity extrapolation's
            covariance = np.empty((6, 6))
            extrapolate_into(self.means[i], self.covariances[i], time - start,
                             self.process_sigmas[i], np.empty(6), covariance)
            prediction = Estimate(time, self.predicted_own_state(time), covariance)
        self._own_prediction = prediction
        return prediction

    def predicted_own_state(self, time: float) -> np.ndarray:
        """The mean of :meth:`predict_own` alone, for callers that need no covariance."""
        out = np.empty(6)
        predict_mean_into(self.means, self.times, self.row(self.own), time, self.command_times,
                          self.commands, self.n_commands, self.response_numbers, out)
        return out

    def ball(self, time: float | None = None) -> Estimate | None:
        """The ball's latent estimate, extrapolated to ``time`` when given; None if unseen."""
        if not self.ball_seen:
            return None
        x, p = self.ball_mean, self.ball_covariance
        dt = 0.0 if time is None else time - self.ball_time
        if dt <= TIME_EPS:
            return Estimate(self.ball_time, x.copy(), p.copy())
        state, covariance = np.empty(4), np.empty((4, 4))
        extrapolate_into(x, p, dt, self.ball_sigmas, state, covariance)
        return Estimate(time, state, covariance)

    # -- internals -----------------------------------------------------------------------

    def _admit(self, names: tuple[str, ...], poses: np.ndarray, t: float) -> np.ndarray:
        """Start a filter for each robot seen (finitely) for the first time; the rows of
        ``names``, -1 for robots still without one (their first pose starts it now)."""
        rows = np.full(len(names), -1, dtype=np.int64)
        for k, (name, pose) in enumerate(zip(names, poses, strict=True)):
            if name in self._row:
                rows[k] = self._row[name]
            elif np.isfinite(pose).all():
                self._start_filter(name, pose, t)
        if all(name in self._row for name in names):  # from now on this frame layout is known
            self._rows_by_names[tuple(names)] = self._rows_array(
                tuple(self._row[n] for n in names))
        return rows

    def _rows_array(self, rows: tuple[int, ...]) -> np.ndarray:
        """The array of ``rows``, the same one each time they recur."""
        return recurring_array(self._row_arrays, rows, np.int64)

    def _start_filter(self, name: str, pose: np.ndarray, t: float) -> None:
        i = len(self._row)
        if i == len(self.times):
            self._grow()
        self.means[i, :_POSE_AXES], self.means[i, _POSE_AXES:] = pose, 0.0
        self.covariances[i] = self._initial_covariance
        self.times[i] = t
        c = self.config
        own = name == self.own
        self.process_sigmas[i] = (
            [c.own_acceleration_noise] * 2 + [c.own_angular_noise] if own
            else [c.opponent_acceleration_noise] * 2 + [c.opponent_angular_noise]
        )
        self._row[name] = i
        if own:
            self.own_row = i
        else:
            self.opponent_rows = self._rows_array((*self.opponent_rows.tolist(), i))

    def _grow(self) -> None:
        def doubled(a: np.ndarray) -> np.ndarray:
            return np.concatenate([a, np.zeros_like(a)])

        self.means, self.covariances = doubled(self.means), doubled(self.covariances)
        self.times, self.process_sigmas = doubled(self.times), doubled(self.process_sigmas)

    def fold_robots(self, poses: np.ndarray, rows: np.ndarray, t: float) -> None:
        """Fold a frame's poses, captured at ``t`` (``rows``: each pose's row in the stacked
        arrays, -1 for none), into the robots' filters and forget the commands that are no
        longer in flight (:func:`observe_robots`); :meth:`observe` calls it."""
        self.n_commands = observe_robots(
            self.means, self.covariances, self.times, self.process_sigmas, self.pose_covariance,
            poses, rows, t, self.own_row, self.command_times, self.commands,
            self.n_commands, self.response_numbers,
        )

    def _observe_ball(self, ball: np.ndarray, t: float) -> None:
        if not np.isfinite(ball).all():
            return  # a corrupt detection is a missed one
        if not self.ball_seen:
            r2 = self._ball_r**2
            self.ball_mean[:2], self.ball_mean[2:] = ball, 0.0
            self.ball_covariance[:, :] = np.diag(np.concatenate(
                [r2, np.full(2, self.config.initial_speed_std**2)]))
            self.ball_seen = True
        else:
            self.fold_ball(ball, t)
        self.ball_time = t

    def fold_ball(self, ball: np.ndarray, t: float) -> None:
        """Fold the ball measured at ``ball`` (m), captured at ``t`` (s), into the ball's
        filter (:func:`kalman_step`); :meth:`observe` calls it once the ball was seen."""
        kalman_step(self.ball_mean, self.ball_covariance, t - self.ball_time, self.ball_sigmas,
                    self.ball_noise, ball, self.ball_mean, False, -1)
