"""Keepout's state features, action points and tile coding (worked by hand)."""

import numpy as np
import pytest

from keepout.task.config import KeepoutConfig
from keepout.task.geometry import (
    action_coordinates,
    action_points,
    decision_geometry,
    defender_target,
    make_tile_coder,
    state_action_points,
    state_features,
    unit_offsets,
)


def rotate(v, angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def test_state_is_expressed_about_the_attackers_bearing():
    attacker = np.array([0.0, 1.0, 0.5, -0.2])  # on +y, moving +x and inwards
    defender = np.array([0.1, 0.5, 0.0, 0.3])
    state = state_features(attacker, defender)
    # u = +y, p = u turned +90 deg = -x
    assert np.allclose(state, [1.0, 0.5, -0.1, -0.2, -0.5, 0.3, 0.0])


def test_state_does_not_depend_on_the_attackers_radial_angle():
    attacker = np.array([0.3, 0.8, 0.4, -1.0])
    defender = np.array([0.1, 0.3, -0.6, 0.2])
    base = state_features(attacker, defender)
    for angle in np.linspace(-3, 3, 7):
        turned = [np.concatenate([rotate(s[:2], angle), rotate(s[2:], angle)])
                  for s in (attacker, defender)]
        assert np.allclose(state_features(*turned), base)
    assert base.shape == (7,)


def test_action_points_span_three_attacker_distances_across_the_centre():
    config = KeepoutConfig()
    attacker = np.array([0.0, -0.8])
    points = action_points(attacker, config)
    assert points.shape == (7, 2)
    assert np.allclose(points[3], 0.0)  # the centre of the line is the circle's centre
    assert np.linalg.norm(points[-1] - points[0]) == pytest.approx(3 * 0.8)
    assert np.allclose(points @ attacker, 0.0)  # perpendicular to the attacker-centre line
    assert np.allclose(np.diff(points, axis=0), points[1] - points[0])  # evenly spaced


def test_defender_drives_to_the_bisecting_point():
    attacker = np.array([0.0, 1.0])
    assert np.allclose(defender_target(attacker, (0.0, 0.0)), (0.0, 0.5))
    assert np.allclose(defender_target(attacker, (-1.5, 0.0)), (-0.75, 0.5))


def test_tiles_share_most_between_neighbouring_actions_and_separate_the_far_ends():
    config = KeepoutConfig()
    coder = make_tile_coder(config)
    state = np.array([0.9, 0.45, 0.0, -0.5, 0.1, 0.2, 0.0])
    tiles = coder.tiles(state_action_points(state, config.n_actions))
    assert tiles.shape == (7, 16)
    shared_neighbours = len(set(tiles[0]) & set(tiles[1]))
    shared_ends = len(set(tiles[0]) & set(tiles[6]))
    assert shared_neighbours > 8  # a great deal of generalisation between actions ...
    assert shared_ends < shared_neighbours  # ... but actions are distinguishable
    assert len({tuple(row) for row in tiles}) == 7


@pytest.mark.parametrize(
    "spec, message",
    [
        ({"attacker_kind": "hover"}, "attacker_kind must be one of omni, diff, got 'hover'"),
        ({"circle_radius": 0.6}, "under half the start distance"),
        ({"discount": 1.5}, "discount"),
        ({"n_actions": 1}, "n_actions"),
        ({"time_limit": 0}, "time_limit"),
    ],
)
def test_bad_task_settings_are_named(spec, message):
    with pytest.raises(ValueError, match=message):
        KeepoutConfig(**spec)


def test_config_round_trips_and_rejects_unknown_settings():
    config = KeepoutConfig(circle_radius=0.33, defender_kind="diff")
    assert KeepoutConfig.from_dict(config.to_dict()) == config
    with pytest.raises(ValueError, match="unknown keepout settings: radius"):
        KeepoutConfig.from_dict({"radius": 0.3})


def test_compiled_decision_geometry_matches_the_functions():
    config = KeepoutConfig()
    rng = np.random.default_rng(4)
    n = config.n_actions
    for attacker, defender in [(rng.normal(size=4), rng.normal(size=4)) for _ in range(50)] + [
        (np.zeros(4), np.ones(4))  # attacker on the centre: the bearing is undefined
    ]:
        state, points, tiled = np.empty(7), np.empty((n, 2)), np.empty((n, 8))
        decision_geometry(attacker, defender, config.line_factor, unit_offsets(n),
                          action_coordinates(n), state, points, tiled)
        np.testing.assert_allclose(state, state_features(attacker, defender), atol=1e-12)
        np.testing.assert_allclose(points, action_points(attacker[:2], config), atol=1e-12)
        np.testing.assert_allclose(tiled, state_action_points(state, n), atol=1e-12)
