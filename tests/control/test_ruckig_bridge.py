"""The compiled agent frame's door to ruckig agrees with ruckig's Python binding."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from numba.core.errors import TypingError
from ruckig import InputParameter, OutputParameter, Result, Ruckig, Synchronization

from keepout.control.ruckig_bridge import (
    BAD_AXES,
    FINISHED,
    SHORT_INPUT,
    WORKING,
    result_name,
    trapezoid,
)

CYCLE = 0.04  # s


def python_ruckig(inputs: np.ndarray, dofs: int, phase: bool) -> tuple[int, list[float]]:
    """What MotionController asks of the binding: a fresh solve, sampled one cycle along."""
    otg, inp, out = Ruckig(dofs, CYCLE), InputParameter(dofs), OutputParameter(dofs)
    if phase:
        inp.synchronization = Synchronization.Phase
    (inp.current_position, inp.current_velocity, inp.target_position, inp.target_velocity,
     inp.max_velocity, inp.max_acceleration) = inputs.reshape(6, dofs).tolist()
    inp.current_acceleration = inp.target_acceleration = [0.0] * dofs
    return int(otg.update(inp, out)), list(out.new_velocity)


def random_inputs(rng: np.random.Generator, dofs: int) -> np.ndarray:
    return np.concatenate([
        rng.uniform(-1.5, 1.5, dofs),  # current position, m
        rng.uniform(-1.5, 1.5, dofs),  # current velocity, m/s
        rng.uniform(-1.5, 1.5, dofs),  # target position, m
        rng.uniform(-0.5, 0.5, dofs) * rng.integers(0, 2),  # target velocity (often 0)
        rng.uniform(0.5, 2.0, dofs),  # maximum speed (below some current speeds)
        rng.uniform(0.5, 4.0, dofs),  # maximum acceleration
    ])


def test_bridge_solves_as_the_python_binding_does():
    rng = np.random.default_rng(0)
    finished = 0
    for dofs, phase in ((2, True), (2, False), (1, False)):
        for _ in range(2000):
            inputs = random_inputs(rng, dofs)
            expected_result, expected = python_ruckig(inputs, dofs, phase)
            velocity = np.full(dofs, np.nan)
            result = trapezoid(inputs, CYCLE, phase, velocity)
            assert result == expected_result
            np.testing.assert_allclose(velocity, expected, rtol=0, atol=1e-12)
            finished += result == FINISHED
    assert 0 < finished < 6000  # both kinds of success were exercised


def test_bridge_reports_ruckig_errors_and_bad_sizes():
    inputs = random_inputs(np.random.default_rng(1), 2)
    inputs[8] = 0.0  # no speed allowed on x
    velocity = np.empty(2)
    result = trapezoid(inputs, CYCLE, True, velocity)
    assert result not in (WORKING, FINISHED) and Result(result).name.startswith("Error")
    assert result_name(result) == Result(result).name
    assert trapezoid(inputs[:11], CYCLE, True, velocity) == SHORT_INPUT
    assert trapezoid(np.zeros(18), CYCLE, True, np.empty(3)) == BAD_AXES
    assert trapezoid(np.zeros(18), CYCLE, True, np.empty(0)) == BAD_AXES
    assert result_name(BAD_AXES) == "BridgeBadAxes"


def test_bridge_refuses_buffers_it_cannot_use_safely():
    """Only 1-D, C-contiguous float64 arrays, the velocity writable, reach the C side."""
    inputs, velocity = np.zeros(12), np.empty(2)
    read_only = np.empty(2)
    read_only.flags.writeable = False
    for bad in (
        (inputs.reshape(12, 1), velocity),  # 2-D inputs
        (inputs, velocity.reshape(2, 1)),  # 2-D velocity
        (np.zeros(24)[::2], velocity),  # not contiguous
        (inputs.astype(np.float32), velocity),  # wrong dtype
        (inputs, read_only),  # not writable
    ):
        with pytest.raises(TypingError):
            trapezoid(bad[0], CYCLE, True, bad[1])


def test_a_missing_build_is_a_clear_error():
    """Without the compiled extension (a source tree never installed), the import says how
    to build it instead of failing deep in numba."""
    snippet = (
        "import sys; sys.modules['keepout.control._ruckig'] = None\n"
        "try:\n"
        "    import keepout.control.ruckig_bridge\n"
        "except ImportError as error:\n"
        "    print(error)\n"
    )
    out = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True,
                         timeout=120, check=True).stdout
    assert "not built" in out and "pip install -e ." in out
