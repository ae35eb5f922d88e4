"""How a robot's velocity follows its wheel command: the model the tracker replays.

The wheels are velocity servos with a torque limit, so a commanded body velocity is reached
after a short first-order lag, never faster than a bounded acceleration. The tracker uses
this model to predict its own robot through the latency from the commands it has sent but
that have not yet been executed (§6.1.2, §7.1.1). The model works in the robot frame, where
a diff robot's sideways velocity stays zero.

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


@dataclass(frozen=True)
class ResponseModel:
    """Acceleration-limited first-order response of a robot's body velocity (SI units)."""

    acceleration: float  # bound on the body's linear acceleration, m/s^2
    angular_acceleration: float  # bound on the body's angular acceleration, rad/s^2
    time_constant: float = 0.01  # servo lag below the torque limit, s (fitted here)
    max_substep: float = 1.0 / 120.0  # integration step of the replay, s (default)

    @classmethod
    def of(
        cls, kind: RobotKind, *, margin: float = 1.18, time_constant: float = 0.01
    ) -> ResponseModel:
        """Model of a robot kind: its rated accelerations times the servos' physical margin.

        The defaults were fitted to the world's wheel servos: ramped commands are followed
        with about 10 ms lag, and both kinds saturate near 1.18x their rated acceleration.
        """
        return cls(
            acceleration=margin * float(kind.rated_acceleration),
            angular_acceleration=margin * float(kind.rated_angular_acceleration),
            time_constant=time_constant,
        )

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
            self.acceleration,
            self.angular_acceleration,
            self.time_constant,
            self.max_substep,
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
    acceleration: float,
    angular_acceleration: float,
    time_constant: float,
    max_substep: float,
    out: np.ndarray,
) -> None:
    """Integrate the response model from ``start`` to ``end``; write the final state to ``out``."""
    x, y, th = state[0], state[1], state[2]
    c, s = math.cos(th), math.sin(th)
    # velocity in the robot frame, where the servos act
    bu = c * state[3] + s * state[4]
    bv = -s * state[3] + c * state[4]
    w = state[5]
    n_commands = command_times.shape[0]
    t = start
    while t < end - 1e-12:
        # command in effect at t and the time it is replaced
        k = -1
        for i in range(n_commands):
            if command_times[i] <= t + 1e-9:
                k = i
        cu, cv, cw = 0.0, 0.0, 0.0
        if k >= 0:
            cu, cv, cw = commands[k, 0], commands[k, 1], commands[k, 2]
        segment_end = end
        if k + 1 < n_commands and command_times[k + 1] < segment_end:
            segment_end = command_times[k + 1]
        n_sub = int(math.ceil((segment_end - t) / max_substep - 1e-9))
        if n_sub < 1:
            n_sub = 1
        h = (segment_end - t) / n_sub
        gain = 1.0 - math.exp(-h / time_constant) if time_constant > 0.0 else 1.0
        linear_cap = acceleration * h
        angular_cap = angular_acceleration * h
        for _ in range(n_sub):
            du = (cu - bu) * gain
            dv = (cv - bv) * gain
            norm = math.sqrt(du * du + dv * dv)
            if norm > linear_cap:
                du *= linear_cap / norm
                dv *= linear_cap / norm
            dw = (cw - w) * gain
            if dw > angular_cap:
                dw = angular_cap
            elif dw < -angular_cap:
                dw = -angular_cap
            nu, nv, nw = bu + du, bv + dv, w + dw
            mid_th = th + 0.5 * (w + nw) * h * 0.5
            mc, ms = math.cos(mid_th), math.sin(mid_th)
            mu, mv = 0.5 * (bu + nu), 0.5 * (bv + nv)
            x += (mc * mu - ms * mv) * h
            y += (ms * mu + mc * mv) * h
            th += 0.5 * (w + nw) * h
            bu, bv, w = nu, nv, nw
        t = segment_end
    c, s = math.cos(th), math.sin(th)
    out[0] = x
    out[1] = y
    out[2] = th
    out[3] = c * bu - s * bv
    out[4] = s * bu + c * bv
    out[5] = w
