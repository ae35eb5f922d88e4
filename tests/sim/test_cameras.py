"""Multi-camera effects of the camera model (issue 20 item 7): disagreement between
overlapping cameras, outages of a robot, the ball or a camera, and tracking through them."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from keepout.control.tracker import Tracker, TrackerConfig
from keepout.sim import World, WorldConfig
from keepout.sim.camera import Camera

#: Two cameras over the 2.8 m field, a 0.4 m overlap about x = 0, no latency (a frame
#: arrives at the end of the frame it was captured in).
TWO_CAMERAS = WorldConfig(position_noise=0.0005, angle_noise=0.0, observation_latency=0.0,
                          command_latency=0.0, cameras=2, camera_overlap=0.4,
                          disagreement=0.02)
#: Robots at rest: left of the overlap, in it, right of it.
POSES = {"left": (-0.9, 0.5, 0.0), "middle": (0.05, 0.6, 0.0), "right": (0.9, 0.5, 0.0)}


def observed(config: WorldConfig, frames: int, seed: int = 0,
             poses: dict = POSES) -> tuple[World, np.ndarray, np.ndarray]:
    """(world, (frames, robots, 3) poses, (frames, 2) ball) seen of robots at rest."""
    world = World([(name, "omni") for name in poses], config, seed=seed, poses=poses,
                  ball_position=(0.0, -0.5))
    rows = [obs for _ in range(frames) for obs in world.step_frame()]
    return world, np.array([o.poses for o in rows]), np.array([o.ball for o in rows])


def split(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two clusters of 2-D points, split across their principal axis at the mean."""
    centred = points - points.mean(axis=0)
    axis = np.linalg.svd(centred, full_matrices=False)[2][0]
    side = centred @ axis > 0
    return points[side], points[~side]


def test_overlapping_cameras_disagree_in_the_overlap_and_nowhere_else():
    frames = 300
    world, poses, ball = observed(TWO_CAMERAS, frames)
    truth = world.true_poses()
    for name, row in (("left", 0), ("right", 2)):  # one camera: its noise, its offset
        spread = np.linalg.norm(poses[:, row, :2] - poses[:, row, :2].mean(axis=0), axis=1)
        assert spread.max() < 5 * 0.0005 * math.sqrt(2), name
    bias_left = poses[:, 0, :2].mean(axis=0) - truth[0, :2]
    bias_right = poses[:, 2, :2].mean(axis=0) - truth[2, :2]
    assert np.linalg.norm(bias_left - bias_right) == pytest.approx(0.02, abs=0.001)
    for points in (poses[:, 1, :2], ball):  # both cameras, in turn: two clusters 2 cm apart
        a, b = split(points)
        assert np.linalg.norm(a.mean(axis=0) - b.mean(axis=0)) == pytest.approx(0.02,
                                                                                  abs=0.001)
        assert 0.4 < len(a) / frames < 0.6
        for cluster in (a, b):
            assert np.linalg.norm(cluster - cluster.mean(axis=0), axis=1).max() < 0.0035


def test_camera_effects_off_leave_the_single_camera_unchanged():
    """Several cameras without disagreement or outages are one camera: the same draws, the
    same frames as the default."""
    one = observed(dataclasses.replace(TWO_CAMERAS, disagreement=0.0), 50)[1]
    plain = observed(dataclasses.replace(TWO_CAMERAS, cameras=1, camera_overlap=0.0,
                                         disagreement=0.0), 50)[1]
    np.testing.assert_array_equal(one, plain)
    world = World([("a", "omni")], WorldConfig())
    assert world.camera.strips.shape == (0, 4)


def test_the_same_seed_gives_the_same_frames_with_every_effect_on():
    config = dataclasses.replace(TWO_CAMERAS, outage_rate=1.0, camera_outage_rate=0.5,
                                 outage_duration=0.1, drop_probability=0.05)
    first, again, other = (observed(config, 200, seed)[1] for seed in (4, 4, 5))
    np.testing.assert_array_equal(first, again)  # NaNs in the same places too
    assert np.isnan(first).any()
    assert not np.array_equal(first, other, equal_nan=True)


def runs_of(missing: np.ndarray) -> list[int]:
    """Lengths of the runs of True in a 1-D array (a run cut by its end left out)."""
    runs, length = [], 0
    for flag in missing:
        if flag:
            length += 1
        elif length:
            runs.append(length)
            length = 0
    return runs


@pytest.mark.parametrize("rate, duration", [(0.5, 0.2), (2.0, 0.1)])
def test_outages_come_at_the_configured_rate_and_last_the_configured_frames(rate, duration):
    """Camera draws alone (no physics): each object's outages are runs of a whole number
    of ``outage_frames``, started at ``rate`` per second of being seen, within a 99%
    interval of the Poisson count."""
    config = WorldConfig(outage_rate=rate, outage_duration=duration)
    camera = Camera(("a", "b", "c"), 0.0, 0.0, 0.0, np.random.default_rng(7), ball=True,
                    config=config)
    blocks = []
    for _ in range(60):
        camera.ready()
        blocks.append(camera.seen[:, :, 0] == 0.0)
        camera.cursor[0] = Camera.BLOCK
    missing = np.concatenate(blocks)  # (frames, objects)
    length = config.outage_frames
    assert length == round(duration * 30)
    starts, up_frames = 0, 0
    for column in missing.T:
        runs = runs_of(column)
        assert runs and all(r % length == 0 for r in runs)
        starts += sum(r // length for r in runs)
        up_frames += int((~column).sum())
    expected = rate * up_frames * config.frame_dt
    assert abs(starts - expected) < 2.58 * math.sqrt(expected) + 1


def test_a_camera_outage_hides_only_what_that_camera_alone_sees():
    config = dataclasses.replace(TWO_CAMERAS, disagreement=0.0, camera_outage_rate=3.0,
                                 outage_duration=0.1)
    _, poses, _ = observed(config, 600)
    missing = np.isnan(poses[:, :, 0])
    assert (np.isnan(poses[:, :, :]) == missing[:, :, None]).all()  # a whole row
    left, middle, right = missing.T
    assert 0.05 < left.mean() < 0.5 and 0.05 < right.mean() < 0.5
    np.testing.assert_array_equal(middle, left & right)  # the overlap: both must be out


def test_outages_leave_the_ball_missing_too():
    config = WorldConfig(outage_rate=2.0, outage_duration=0.2)
    _, poses, ball = observed(config, 300, poses={"a": (0.5, 0.5, 0.0)})
    assert np.isnan(ball).any(axis=1).mean() > 0.1
    assert (np.isnan(ball[:, 0]) == np.isnan(ball[:, 1])).all()
    assert np.isnan(poses).any()


def test_the_tracker_tracks_a_robot_through_the_overlap_and_the_outages():
    """A robot driven across the overlap at 0.6 m/s, seen through 2 cm of disagreement and
    frequent outages: another robot's tracker (noise widened by
    :attr:`WorldConfig.tracking_noise`) keeps it within a few cm and picks it up again after
    every outage."""
    config = dataclasses.replace(TWO_CAMERAS, outage_rate=1.5, outage_duration=0.2)
    world = World([("watcher", "omni"), ("runner", "omni")], config, seed=3,
                  poses={"watcher": (-1.0, -0.8, 0.0), "runner": (-1.0, 0.3, 0.0)})
    tracker = Tracker("watcher", world.kind("watcher"), 0.0,
                      TrackerConfig(position_noise=config.tracking_noise, angle_noise=0.01))
    wheels = world.kind("runner").body_to_wheels(np.array([0.6, 0.0, 0.0]))
    world.send({"runner": wheels})
    errors, gaps = [], 0
    for _ in range(round(3.2 * config.camera_rate)):
        for observation in world.step_frame():
            tracker.observe(observation)
            gaps += not np.isfinite(observation.pose("runner")).all()
        if world.time > 0.8 and tracker.has("runner"):  # past the start-up
            estimate = tracker.extrapolated_state("runner", world.time)[:2]
            errors.append(np.linalg.norm(estimate - world.true_pose("runner")[:2]))
    assert world.true_pose("runner")[0] > 0.3  # it crossed the overlap
    assert gaps >= 6  # and lost frames on the way
    errors = np.array(errors)
    assert math.sqrt(np.mean(errors**2)) < 0.02  # 0.047 m with the camera's noise alone
    assert errors.max() < 0.07  # 0.23 m with it
    assert errors[-10:].max() < 0.03  # still with it at the end
