"""Kalman tracking of robots and ball from delayed, noisy camera frames (§6.1.2, §7.1.1).

Each agent owns one :class:`Tracker`: the latency makes the game partially observable and
every player has a *separate* view. A robot's filter is a ``filterpy`` Kalman filter over
``[x, y, theta, vx, vy, omega]`` (field frame, m, rad, m/s, rad/s); the ball's is over
``[x, y, vx, vy]``. The latent estimates sit at the capture time of the last frame.

The asymmetry of the thesis lives here. For its *own* robot the tracker knows the commands
it has sent, so its filter predicts with them (through :class:`ResponseModel`), and
:meth:`Tracker.predict_own` replays the commands sent but not yet executed to give the state
when the next command lands. An *opponent*'s commands are unknown: its estimate can only be
extrapolated at constant velocity (:meth:`Tracker.extrapolate`), which lags a sudden change
of direction by about speed x latency -- what lets a robot fake its opponent.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numba
import numpy as np
from filterpy.kalman import KalmanFilter

from keepout.control.response import ResponseModel

if TYPE_CHECKING:
    from keepout.sim.robots import RobotKind

_TIME_EPS = 1e-9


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
    """A tracked state at a time: ``state`` (n,) and its covariance (n, n)."""

    time: float
    state: np.ndarray
    covariance: np.ndarray

    @property
    def position(self) -> np.ndarray:
        return self.state[:2]

    @property
    def velocity(self) -> np.ndarray:
        half = len(self.state) // 2
        return self.state[half : half + 2]


def _transition(dt: float, n_axes: int) -> np.ndarray:
    """Constant-velocity transition for ``n_axes`` positions followed by their rates."""
    f = np.eye(2 * n_axes)
    f[:n_axes, n_axes:] = dt * np.eye(n_axes)
    return f


def _process_noise(dt: float, sigmas: np.ndarray) -> np.ndarray:
    """Discrete white-acceleration noise, one standard deviation per axis."""
    n = len(sigmas)
    var = np.asarray(sigmas, dtype=float) ** 2
    q = np.zeros((2 * n, 2 * n))
    idx = np.arange(n)
    q[idx, idx] = var * dt**4 / 4
    q[idx, idx + n] = q[idx + n, idx] = var * dt**3 / 2
    q[idx + n, idx + n] = var * dt**2
    return q


@numba.njit(cache=True)
def predict_update(
    x: np.ndarray,
    p: np.ndarray,
    f: np.ndarray,
    q: np.ndarray,
    u: np.ndarray,
    h: np.ndarray,
    r: np.ndarray,
    z: np.ndarray,
) -> None:
    """One Kalman predict (``x = F x + u``) and update with ``z``, in place on ``x`` (n, 1)
    and ``P``; the same algebra as filterpy's ``predict(u, B=I)`` then ``update`` (Joseph
    form), compiled because it runs for every robot an agent tracks, every frame."""
    n = x.shape[0]
    xp = f @ x + u
    pp = f @ p @ f.T + q
    y = z - h @ xp
    pht = pp @ h.T
    s = h @ pht + r
    k = pht @ np.linalg.inv(s)
    i_kh = np.eye(n) - k @ h
    x[:, :] = xp + k @ y
    p[:, :] = i_kh @ pp @ i_kh.T + k @ r @ k.T


class _Track:
    """One filterpy filter, the time it stands at, and its noise model.

    With ``fast`` the filter's ``x`` and ``P`` are advanced by :func:`predict_update`;
    otherwise by filterpy's own ``predict`` and ``update`` (the reference).
    """

    def __init__(
        self,
        z: np.ndarray,
        time: float,
        sigmas: np.ndarray,
        r: np.ndarray,
        speed_std: float,
        angle_axis: int | None,
        fast: bool = True,
    ) -> None:
        n = len(z)
        self.kf = KalmanFilter(dim_x=2 * n, dim_z=n)
        self.kf.H = np.hstack([np.eye(n), np.zeros((n, n))])
        self.kf.R = np.diag(r**2)
        self.kf.x = np.concatenate([z, np.zeros(n)]).reshape(-1, 1)
        self.kf.P = np.diag(np.concatenate([r**2, np.full(n, speed_std**2)]))
        self.n = n
        self.sigmas = sigmas
        self.angle_axis = angle_axis
        self.time = time
        self.fast = fast
        self._zero_u = np.zeros((2 * n, 1))
        self._matrices: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    def matrices(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """F and Q for a step of ``dt`` s (cached: steps are almost always whole frames)."""
        key = round(dt, 9)
        found = self._matrices.get(key)
        if found is None:
            found = (_transition(dt, self.n), _process_noise(dt, self.sigmas))
            if len(self._matrices) < 16:
                self._matrices[key] = found
        return found

    def step(self, dt: float, z: np.ndarray, prior: np.ndarray | None = None) -> None:
        """Advance by ``dt`` and fold in measurement ``z``; ``prior`` (when known) replaces
        the constant-velocity prediction of the mean."""
        kf = self.kf
        f, q = self.matrices(dt)
        z = np.array(z, dtype=float).reshape(-1, 1)
        u = self._zero_u if prior is None else prior.reshape(-1, 1) - f @ kf.x
        if self.angle_axis is not None:
            a = self.angle_axis
            predicted = f[a] @ kf.x[:, 0] + u[a, 0]
            z[a, 0] = predicted + (z[a, 0] - predicted + np.pi) % (2 * np.pi) - np.pi
        if self.fast:
            predict_update(kf.x, kf.P, f, q, u, kf.H, kf.R, z)
        else:
            kf.predict(u=u, B=np.eye(2 * self.n), F=f, Q=q)
            kf.update(z)

    def estimate(self) -> Estimate:
        return Estimate(self.time, self.kf.x[:, 0].copy(), self.kf.P.copy())

    def extrapolate(self, time: float) -> Estimate:
        """Constant-velocity extrapolation to ``time``; the filter itself is left untouched."""
        dt = time - self.time
        if dt <= _TIME_EPS:
            return self.estimate()
        f, q = self.matrices(dt)
        return Estimate(time, f @ self.kf.x[:, 0], f @ self.kf.P @ f.T + q)


class Tracker:
    """One agent's view of the field: its own robot predicted, everything else latent.

    Feed it every observation that arrives (:meth:`observe`) and every command the agent
    sends (:meth:`record_command`, the body velocity the wheels were told to produce).
    """

    def __init__(
        self,
        own: str,
        kind: RobotKind,
        command_latency: float,
        config: TrackerConfig | None = None,
        response: ResponseModel | None = None,
        fast: bool = True,
    ) -> None:
        """``fast`` runs the filters through the compiled kernel; False uses filterpy's own
        predict and update (the reference, slower by about 15 us a filter)."""
        if not np.isfinite(command_latency) or command_latency < 0:
            raise ValueError(f"command_latency must be finite and >= 0, got {command_latency!r}")
        self.own = own
        self.kind = kind
        self.command_latency = float(command_latency)
        self.config = config if config is not None else TrackerConfig()
        self.response = response if response is not None else ResponseModel.of(kind)
        self.fast = fast
        c = self.config
        self._pose_r = np.array([c.position_noise, c.position_noise, c.angle_noise])
        self._tracks: dict[str, _Track] = {}
        self._ball: _Track | None = None
        self._command_times: list[float] = []  # when each command takes effect, s
        self._commands: list[np.ndarray] = []  # body velocities [vx, vy, omega]
        self.last_observation_time: float | None = None
        # The last own prediction: the task asks for it at a decision, the agent again for
        # the same instant when it plans; nothing it depends on changes in between.
        self._own_prediction: Estimate | None = None

    # -- input ---------------------------------------------------------------------------

    def record_command(self, time: float, body_velocity: np.ndarray) -> None:
        """Remember a command sent at ``time``; it will act ``command_latency`` later."""
        v = np.asarray(body_velocity, dtype=float)
        if v.shape != (3,) or not np.isfinite(v).all() or not np.isfinite(time):
            raise ValueError(f"command must be 3 finite numbers at a finite time, got {v!r}")
        self._command_times.append(float(time) + self.command_latency)
        self._commands.append(v)
        self._own_prediction = None

    def observe(self, observation: ObservationLike) -> None:
        """Fold in one camera frame; frames older than the last one are ignored."""
        t = float(observation.time)
        if self.last_observation_time is not None and t <= self.last_observation_time:
            return
        poses = np.asarray(observation.poses, dtype=float)
        for name, pose in zip(observation.names, poses, strict=True):
            if not np.isfinite(pose).all():
                continue  # a corrupt detection is a missed one
            track = self._tracks.get(name)
            if track is None:
                own = name == self.own
                sigmas = self._sigmas(own)
                self._tracks[name] = _Track(
                    pose, t, sigmas, self._pose_r, self.config.initial_speed_std, 2, self.fast
                )
                continue
            prior = None
            if name == self.own:
                prior = self._replay(track.kf.x[:, 0], track.time, t)
            track.step(t - track.time, pose, prior)
            track.time = t
        ball = observation.ball
        if ball is not None and np.isfinite(ball).all():
            if self._ball is None:
                c = self.config
                self._ball = _Track(
                    np.asarray(ball, dtype=float),
                    t,
                    np.full(2, c.ball_acceleration_noise),
                    np.full(2, c.position_noise),
                    c.initial_speed_std,
                    None,
                    self.fast,
                )
            else:
                self._ball.step(t - self._ball.time, ball)
                self._ball.time = t
        self.last_observation_time = t
        self._forget_commands(t)
        self._own_prediction = None

    # -- output --------------------------------------------------------------------------

    @property
    def names(self) -> tuple[str, ...]:
        """Robots seen so far."""
        return tuple(self._tracks)

    @property
    def opponents(self) -> tuple[str, ...]:
        return tuple(n for n in self._tracks if n != self.own)

    def has(self, name: str) -> bool:
        return name in self._tracks

    def estimate(self, name: str) -> Estimate:
        """Latent (filtered) estimate at the capture time of the last frame that showed it."""
        return self._track(name).estimate()

    def extrapolate(self, name: str, time: float) -> Estimate:
        """Constant-velocity extrapolation of a robot to ``time``: all one knows of an opponent."""
        return self._track(name).extrapolate(time)

    def predict_own(self, time: float) -> Estimate:
        """Own robot at ``time``, replaying the commands sent but not yet executed."""
        cached = self._own_prediction
        if cached is not None and cached.time == time:
            return cached
        track = self._track(self.own)
        state = self._replay(track.kf.x[:, 0], track.time, time)
        latent = track.extrapolate(time)  # covariance: the model's error grows like this
        self._own_prediction = Estimate(max(time, track.time), state, latent.covariance)
        return self._own_prediction

    def ball(self, time: float | None = None) -> Estimate | None:
        """The ball's latent estimate, extrapolated to ``time`` when given; None if unseen."""
        if self._ball is None:
            return None
        return self._ball.estimate() if time is None else self._ball.extrapolate(time)

    # -- internals -----------------------------------------------------------------------

    def _sigmas(self, own: bool) -> np.ndarray:
        c = self.config
        if own:
            return np.array([c.own_acceleration_noise] * 2 + [c.own_angular_noise])
        return np.array([c.opponent_acceleration_noise] * 2 + [c.opponent_angular_noise])

    def _track(self, name: str) -> _Track:
        track = self._tracks.get(name)
        if track is None:
            seen = ", ".join(self._tracks) or "none yet"
            raise ValueError(f"robot {name!r} has not been observed (seen: {seen})")
        return track

    def _replay(self, state: np.ndarray, start: float, end: float) -> np.ndarray:
        if end <= start + _TIME_EPS:
            return np.array(state, dtype=float)
        commands = np.array(self._commands) if self._commands else np.zeros((0, 3))
        return self.response.replay(state, start, end, np.array(self._command_times), commands)

    def _forget_commands(self, time: float) -> None:
        """Drop commands superseded before ``time``: keep the one in effect then and later."""
        times = self._command_times
        keep_from = 0
        for i in range(1, len(times)):
            if times[i] <= time + _TIME_EPS:
                keep_from = i
        if keep_from:
            del self._command_times[:keep_from]
            del self._commands[:keep_from]
