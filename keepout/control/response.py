"""How a robot's velocity follows its wheel command: the model the tracker replays.

The wheels are velocity servos whose firmware saturates them as one vector
(:mod:`keepout.sim.motors`): each wheel's torque is the servo gain times its speed error,
all scaled by one factor so that none exceeds the torque limit. So in the robot frame each
velocity component ``j`` (forward, sideways, turn) closes its error at a rate
``s * rate[j]``, where ``rate[j] = kv * (W^T W)[j, j] / M[j, j]`` is the servo's own
(``W`` the wheel matrix, ``M`` the body's mass and yaw inertia) and ``s <= 1`` the shared
saturation factor: a robot braking while it turns shares one torque budget between the two,
and brakes less hard than one that only brakes. A diff robot's sideways component follows
its grip instead, never saturated here. The joints' damping slows the body a little
throughout, which brakes harder than it accelerates; and as the body turns, its momentum
stays put in the field, so its velocity turns in the robot frame. The tracker uses this
model to predict its own robot through the latency from the commands it has sent but that
have not yet been executed (§6.1.2, §7.1.1).

States are ``[x, y, theta, vx, vy, omega]`` in the field frame (m, rad, m/s, rad/s); commands
are body velocities ``[vx, vy, omega]`` in the robot frame. The kernel is compiled with numba
(it runs several times per agent and frame); ``advance.py_func`` is the plain-Python
reference the tests compare against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numba
import numpy as np

if TYPE_CHECKING:
    from keepout.sim.robots import RobotKind

#: layout of :attr:`ResponseModel.numbers`: substep, effort limit, rates (3), drags (3),
#: wheel count, wheel matrix (3 x 3, zero rows past the wheel count)
_SUBSTEP, _LIMIT, _RATES, _DRAGS, _N_WHEELS, _WHEELS = 0, 1, 2, 5, 8, 9
N_NUMBERS = _WHEELS + 9


@dataclass(frozen=True, eq=False)
class ResponseModel:
    """The wheels' saturating servo response of a robot's body velocity (SI units)."""

    wheel_matrix: np.ndarray  # (n, 3): wheel speeds (rad/s) = W @ body velocity
    rates: np.ndarray  # (3,) unsaturated servo rate of vx, vy, omega in the robot frame, 1/s
    effort_limit: float  # wheel-speed error at which a servo reaches its torque limit, rad/s
    drags: np.ndarray  # (3,) joint damping over mass (inertia) of vx, vy, omega, 1/s
    max_substep: float = 1.0 / 240.0  # integration step of the replay, s (default)

    @classmethod
    def of(cls, kind: RobotKind, *, max_substep: float = 1.0 / 240.0) -> ResponseModel:
        """The model of a robot kind, from its wheels, servos, mass and joints (the MJCF's)."""
        w = np.asarray(kind.wheel_matrix, dtype=float)
        inertia = np.array([kind.mass, kind.mass, kind.yaw_inertia])
        coupling = w.T @ w
        if np.abs(coupling - np.diag(np.diag(coupling))).max() > 1e-9 * np.abs(coupling).max():
            raise ValueError(f"{kind.name}: the wheels couple the body's velocity components "
                             "(W^T W is not diagonal); this response model needs them apart")
        rates = kind.servo_gain * np.diag(coupling) / inertia
        if kind.grip_gain > 0:
            rates[1] = kind.grip_gain / kind.mass  # the grip holds what the wheels cannot
        drags = np.array([kind.linear_damping, kind.linear_damping,
                          kind.angular_damping]) / inertia
        return cls(w, rates, kind.max_wheel_torque / kind.servo_gain, drags, max_substep)

    @property
    def numbers(self) -> np.ndarray:
        """The model as one array, the compiled kernel's argument (layout: ``N_NUMBERS``)."""
        out = np.zeros(N_NUMBERS)
        out[_SUBSTEP], out[_LIMIT] = self.max_substep, self.effort_limit
        out[_RATES:_RATES + 3], out[_DRAGS:_DRAGS + 3] = self.rates, self.drags
        n = len(self.wheel_matrix)
        out[_N_WHEELS] = n
        out[_WHEELS:_WHEELS + 3 * n] = np.asarray(self.wheel_matrix, dtype=float).ravel()
        return out

    def replay(
        self,
        state: np.ndarray,
        start: float,
        end: float,
        command_times: np.ndarray,
        commands: np.ndarray,
    ) -> np.ndarray:
        """State at ``end`` from ``state`` at ``start`` under the commands in effect meanwhile.

        ``command_times[i]`` is when ``commands[i]`` takes effect (ascending); a command holds
        until the next one; before the first, the command is zero.
        """
        out = np.empty(6)
        advance(
            np.asarray(state, dtype=float),
            start,
            end,
            np.asarray(command_times, dtype=float),
            np.asarray(commands, dtype=float).reshape(-1, 3),
            self.numbers,
            out,
        )
        return out


@numba.njit(cache=True)
def advance(
    state: np.ndarray,
    start: float,
    end: float,
    command_times: np.ndarray,
    commands: np.ndarray,
    response: np.ndarray,
    out: np.ndarray,
) -> None:
    """Integrate the response model (``response``: :attr:`ResponseModel.numbers`) from
    ``start`` to ``end``; write the final state to ``out``."""
    x, y, th = state[0], state[1], state[2]
    c, s = math.cos(th), math.sin(th)
    # velocity in the robot frame, where the servos act
    v = np.array([c * state[3] + s * state[4], -s * state[3] + c * state[4], state[5]])
    max_substep, limit = response[_SUBSTEP], response[_LIMIT]
    rates, drags = response[_RATES:_RATES + 3], response[_DRAGS:_DRAGS + 3]
    n_wheels = int(response[_N_WHEELS])
    wheels = response[_WHEELS:_WHEELS + 3 * n_wheels].reshape((n_wheels, 3))
    driven = np.zeros(3, dtype=np.bool_)  # components the wheels move (saturate)
    for i in range(n_wheels):
        for j in range(3):
            if wheels[i, j] != 0.0:
                driven[j] = True
    error, step = np.empty(3), np.empty(3)
    n_commands = command_times.shape[0]
    t = start
    while t < end - 1e-12:
        # command in effect at t and the time it is replaced
        k = -1
        for i in range(n_commands):
            if command_times[i] <= t + 1e-9:
                k = i
        segment_end = end
        if k + 1 < n_commands and command_times[k + 1] < segment_end:
            segment_end = command_times[k + 1]
        n_sub = int(math.ceil((segment_end - t) / max_substep - 1e-9))
        if n_sub < 1:
            n_sub = 1
        h = (segment_end - t) / n_sub
        for j in range(3):
            # the servo's exact decay over h, when it does not saturate
            step[j] = 1.0 - math.exp(-h * rates[j])
        for _ in range(n_sub):
            for j in range(3):
                error[j] = (commands[k, j] if k >= 0 else 0.0) - v[j]
            peak = 0.0
            for i in range(n_wheels):
                e = wheels[i, 0] * error[0] + wheels[i, 1] * error[1] + wheels[i, 2] * error[2]
                peak = max(peak, abs(e))
            scale = 1.0 if peak <= limit else limit / peak
            u0, s0, w0 = v[0], v[1], v[2]
            for j in range(3):
                gain = step[j]
                if driven[j]:
                    gain = min(gain, h * scale * rates[j])
                v[j] += error[j] * gain - drags[j] * v[j] * h
            mid_th = th + 0.25 * (w0 + v[2]) * h
            mc, ms = math.cos(mid_th), math.sin(mid_th)
            mu, mv = 0.5 * (u0 + v[0]), 0.5 * (s0 + v[1])
            x += (mc * mu - ms * mv) * h
            y += (ms * mu + mc * mv) * h
            turn = 0.5 * (w0 + v[2]) * h
            th += turn
            # the field keeps the body's momentum as the body turns under it
            tc, ts = math.cos(turn), math.sin(turn)
            v[0], v[1] = tc * v[0] + ts * v[1], -ts * v[0] + tc * v[1]
        t = segment_end
    c, s = math.cos(th), math.sin(th)
    out[0] = x
    out[1] = y
    out[2] = th
    out[3] = c * v[0] - s * v[1]
    out[4] = s * v[0] + c * v[1]
    out[5] = v[2]
