"""Wheel kinematics of the two robot kinds, read from their MJCF files."""

import numpy as np
import pytest

from keepout.sim import robot_kind


def test_omni_is_holonomic_and_diff_is_not():
    assert robot_kind("omni").holonomic
    assert not robot_kind("diff").holonomic
    assert robot_kind("omni").n_wheels == 3
    assert robot_kind("diff").n_wheels == 2


@pytest.mark.parametrize("name", ["omni", "diff"])
def test_wheels_to_body_inverts_body_to_wheels_for_reachable_velocities(name):
    kind = robot_kind(name)
    rng = np.random.default_rng(0)
    for _ in range(20):
        v = rng.normal(size=3)
        if not kind.holonomic:
            v[1] = 0.0
        assert np.allclose(kind.wheels_to_body(kind.body_to_wheels(v)), v)


def test_diff_wheels_cannot_express_sideways_motion():
    kind = robot_kind("diff")
    assert np.allclose(kind.body_to_wheels([0.0, 1.0, 0.0]), 0.0)


def test_omni_wheels_at_120_degrees():
    kind = robot_kind("omni")
    angles = np.sort(np.arctan2(kind.wheel_positions[:, 1], kind.wheel_positions[:, 0]))
    assert np.allclose(np.diff(angles), 2 * np.pi / 3)
    # each wheel drives along the tangent of its mounting circle
    radial = kind.wheel_positions / np.linalg.norm(kind.wheel_positions, axis=1, keepdims=True)
    assert np.allclose(np.sum(radial * kind.wheel_directions, axis=1), 0.0, atol=1e-9)


def test_saturate_keeps_direction_and_respects_the_limit():
    kind = robot_kind("omni")
    wheels = kind.body_to_wheels([5.0, 0.0, 0.0])
    limited = kind.saturate(wheels)
    assert np.max(np.abs(limited)) == pytest.approx(kind.max_wheel_speed)
    assert np.allclose(limited / np.linalg.norm(limited), wheels / np.linalg.norm(wheels))


def test_unknown_kind_is_named():
    with pytest.raises(ValueError, match="unknown robot kind 'legged'.*omni, diff"):
        robot_kind("legged")
