"""Paired timing for the benchmarks: a loop beside raw MuJoCo replaying the same motions.

This machine's speed drifts from minute to minute, so a ratio of two runs made minutes apart
says little. Instead, every ``chunk`` frames raw MuJoCo replays the motor set-points those
frames ran under, from the state they started in, straight after them.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from keepout.sim import World


def replay_raw(world: World, controls: Sequence[np.ndarray]) -> float:
    """Wall s of raw MuJoCo stepping one frame under each set-point vector, nothing else."""
    model, data, steps = world.model, world.data, world.config.steps_per_frame
    start = time.perf_counter()
    for ctrl in controls:
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data, nstep=steps)
    return time.perf_counter() - start


def paired(world: World, frames: int, run_frame: Callable[[int], None],
           chunk: int = 60) -> tuple[float, float]:
    """``run_frame(k)`` for ``k`` in ``range(frames)`` (it must advance the world one frame),
    each chunk paired with its raw replay; returns (loop, raw) wall s. The world ends where
    the loop left it."""
    model, data = world.model, world.data
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    start_state = np.empty(mujoco.mj_stateSize(model, spec))
    end_state = np.empty_like(start_state)
    loop_wall = raw_wall = 0.0
    for first in range(0, frames, chunk):
        mujoco.mj_getState(model, data, start_state, spec)
        controls = []
        start = time.perf_counter()
        for frame in range(first, min(first + chunk, frames)):
            controls.append(data.ctrl.copy())  # what this frame's steps run under
            run_frame(frame)
        loop_wall += time.perf_counter() - start
        mujoco.mj_getState(model, data, end_state, spec)
        mujoco.mj_setState(model, data, start_state, spec)
        raw_wall += replay_raw(world, controls)
        mujoco.mj_setState(model, data, end_state, spec)
    return loop_wall, raw_wall
