"""Each view's ball filter (:mod:`keepout.engine.ball`): it follows a rolling ball through
the latency, and its innovation gate restarts it after a kick, which a plain filter follows
only over many frames."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from keepout.engine import BallFilterConfig, Engine, controllers_for
from keepout.sim import World

RADIUS = 0.0215  # m, the golf ball's


def _engine(gate: float) -> tuple[World, Engine]:
    world = World([("keeper", "omni")], ball=True, seed=4, poses={"keeper": (1.1, 0.9, 0.0)},
                  ball_position=(-1.0, -0.5))
    engine = Engine(world, controllers_for(world, 1), ball_filter=BallFilterConfig(gate=gate))
    return world, engine


def _roll(world: World, vx: float, vy: float) -> None:
    """Set the ball rolling (without slipping) at ``(vx, vy)`` m/s: its spin, in the
    world's frame, turned into the ball's own (a free joint's angular velocity is there)."""
    at, quat = world._ball_qvel, world.qpos[world.ball_qpos + 3:world.ball_qpos + 7]
    world.data.qvel[at:at + 2] = vx, vy
    inverse, spin = np.empty(4), np.empty(3)
    mujoco.mju_negQuat(inverse, quat)
    mujoco.mju_rotVecQuat(spin, np.array([-vy / RADIUS, vx / RADIUS, 0.0]), inverse)
    world.data.qvel[at + 3:at + 6] = spin


def _error(world: World, engine: Engine) -> tuple[float, float]:
    """The view's position and velocity error now (extrapolated through the latency)."""
    view = engine.ball(0)
    return (float(np.hypot(*(view[:2] - world.true_ball()))),
            float(np.hypot(*(view[2:] - world.true_ball_velocity()))))


def test_a_rolling_ball_is_tracked_through_the_latency():
    world, engine = _engine(gate=6.0)
    _roll(world, 0.8, 0.3)
    errors = []
    for _ in range(45):
        engine.sense()
        engine.advance(1)
        errors.append(_error(world, engine) if engine.ball(0) is not None else (np.inf, np.inf))
    position, velocity = np.max(errors[15:], axis=0)  # after half a second
    assert position < 0.01 and velocity < 0.08, (position, velocity)  # 5.7 mm, 0.045 m/s
    assert engine.ball_status[0, 2] == 0  # no restart without a kick


@pytest.mark.parametrize("gate", [6.0, 1e6])
def test_a_kick_restarts_the_estimate_within_frames(gate):
    """A kick across the ball's path (to 1.2 m/s across): with the gate the view's velocity
    is within 0.15 m/s of the true one two frames after the kicked frame arrives (0.02 to
    0.08 m/s over six seeds); without it (an infinite gate) the filter still lags by over
    0.3 m/s (0.39 to 0.42)."""
    world, engine = _engine(gate)
    _roll(world, 0.5, 0.0)
    for _ in range(30):
        engine.sense()
        engine.advance(1)
    _roll(world, 0.2, 1.2)
    arrival = round(world.config.observation_latency / world.frame_dt) + 1  # frames
    for _ in range(arrival + 2):
        engine.sense()
        engine.advance(1)
    _, velocity = _error(world, engine)
    if gate < 1e3:
        assert velocity < 0.15, velocity
        assert engine.ball_status[0, 2] >= 1
    else:
        assert velocity > 0.3, velocity
