"""The defaults the README states, measured where they can be: the circle's radius, the
attacker's random start bearing, the camera's rate and noise, the keepout tile widths."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from keepout.sim import World, WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.geometry import make_tile_coder
from keepout.task.training import TrainConfig
from keepout.task.trial import ATTACKER, DEFENDER, KeepoutMatch


def test_the_circle_is_035_m_and_the_run_uses_the_task_defaults():
    assert KeepoutConfig().circle_radius == 0.35
    assert TrainConfig().keepout == KeepoutConfig()
    world = TrainConfig().world_config()
    assert world.position_noise == 0.002 and world.camera_rate == 30.0


def test_the_attacker_starts_1_m_out_at_a_uniformly_random_bearing():
    """Over 2,000 trial seeds (a trial's set-up takes about a millisecond) the bearings pass
    a Kolmogorov-Smirnov test against the uniform law on (-pi, pi]; each trial puts the
    attacker 1 m out at its bearing and the defender half-way."""
    match = KeepoutMatch()
    bearings = []
    for k in range(2000):
        trial = match.begin([0, k])
        bearings.append(trial.bearing)
        if k < 5:
            attacker, defender = (trial.world.true_pose(side)[:2] for side in (ATTACKER,
                                                                               DEFENDER))
            np.testing.assert_allclose(attacker, [np.cos(trial.bearing), np.sin(trial.bearing)],
                                       atol=1e-6)
            np.testing.assert_allclose(defender, attacker / 2, atol=1e-6)
    assert stats.kstest(bearings, stats.uniform(-np.pi, 2 * np.pi).cdf).pvalue > 0.01
    assert len(set(bearings)) == 2000


def test_the_camera_frames_come_at_30_hz_with_2_mm_and_1_degree_of_noise():
    """A parked robot seen by the default camera: frames captured 1/30 s apart, position
    errors of standard deviation 2 mm on each axis and heading errors of 1 degree (within
    10%: about 3 standard errors of the estimate from 400 frames)."""
    pose = (0.3, -0.2, 0.5)
    world = World([("robot", "omni")], config=WorldConfig(), ball=False, poses={"robot": pose})
    times, errors = [], []
    for _ in range(420):
        for observation in world.step_frame():
            times.append(observation.time)
            errors.append(observation.pose("robot") - world.true_pose("robot"))
    assert len(times) >= 400
    np.testing.assert_allclose(np.diff(times), 1 / 30, atol=1e-9)
    errors = np.array(errors)
    assert errors[:, 0].std() == pytest.approx(0.002, rel=0.1)
    assert errors[:, 1].std() == pytest.approx(0.002, rel=0.1)
    assert errors[:, 2].std() == pytest.approx(np.deg2rad(1.0), rel=0.1)


def test_the_keepout_tiles_are_08_m_and_16_m_per_s_wide():
    """Three distance dimensions, four velocity ones and the action line: 16 tilings."""
    (group,) = make_tile_coder(KeepoutConfig()).groups
    assert group.widths == (0.8, 0.8, 0.8, 1.6, 1.6, 1.6, 1.6, 1.0)
    assert group.tilings == 16
