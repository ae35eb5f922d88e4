"""Tracker: filtering, latency prediction of the own robot v. extrapolation of an opponent."""

from __future__ import annotations

import numpy as np
import pytest
from oracles import tracker as oracle_tracker

from keepout.control.response import ResponseModel, advance
from keepout.control.tracker import Tracker, TrackerConfig, spd_inverse_into
from keepout.sim import World, WorldConfig
from keepout.sim.robots import robot_kind


def _run(commands, config, frames, *, drop=()):
    """Two omni robots run the same open-loop body-velocity schedule; robot "me" is tracked
    as own (its commands recorded), robot "other" as an opponent. Returns per-frame records."""
    kind = robot_kind("omni")
    poses = {"me": (-0.8, 0.5, 0.0), "other": (-0.8, -0.5, 0.0)}
    world = World(
        [("me", "omni"), ("other", "omni")], config=config, ball=False, seed=3, poses=poses
    )
    observations = world.reset(poses=poses)
    tracker = Tracker(
        "me",
        kind,
        config.command_latency,
        TrackerConfig(position_noise=max(config.position_noise, 1e-4)),
    )
    truth, records = {}, []
    body = np.zeros(3)
    for f in range(frames):
        now = world.time
        if f not in drop:
            for ob in observations:
                tracker.observe(ob)
        # ramp the command at the rated acceleration, as the motion controller would
        step = np.asarray(commands(now), dtype=float) - body
        body = body + np.clip(step, -kind.rated_acceleration / 30, kind.rated_acceleration / 30)
        land = now + config.command_latency
        if tracker.has("me"):
            records.append(
                (
                    land,
                    tracker.predict_own(land),
                    tracker.extrapolate("other", land),
                    tracker.estimate("me"),
                )
            )
        tracker.record_command(now, body)
        wheels = kind.body_to_wheels(body)
        observations = world.step_frame({"me": wheels, "other": wheels})
        truth[round(world.time, 6)] = (
            world.true_pose("me").copy(),
            world.true_pose("other").copy(),
            world.true_velocity("me").copy(),
        )
    return records, truth, tracker


def test_filter_beats_camera_noise_on_steady_motion():
    cfg = WorldConfig(position_noise=0.004)
    records, truth, _ = _run(lambda t: (0.6, 0.0, 0.0), cfg, 60)
    errors = [
        np.hypot(*(latent.mean[:2] - truth[round(latent.time, 6)][0][:2]))
        for _, _, _, latent in records[20:]
    ]
    raw_rms = cfg.position_noise * np.sqrt(2)
    assert np.sqrt(np.mean(np.square(errors))) < 0.6 * raw_rms


def test_own_prediction_survives_reversal_opponent_lags():
    """Both robots reverse at once. The own prediction tracks the reversal; the opponent's
    estimate turns round about one latency later (what a fake exploits)."""
    speed, flip = 1.0, 1.0
    cfg = WorldConfig()
    records, truth, _ = _run(lambda t: (speed if t < flip else -speed, 0.0, 0.0), cfg, 70)
    own_err, opp_err, own_v, opp_v, true_v = [], [], [], [], []
    for land, own, other, _ in records:
        key = round(land, 6)
        if key in truth:
            own_err.append(np.hypot(*(own.mean[:2] - truth[key][0][:2])))
            opp_err.append(np.hypot(*(other.mean[:2] - truth[key][1][:2])))
            own_v.append((land, own.mean[3]))
            opp_v.append((land, other.mean[3]))
            true_v.append((land, truth[key][2][0]))

    def turn(series):
        return next(t for t, v in series if t > flip - 0.2 and v < 0.0)

    frame = 1 / 30
    # prediction through the latency: 6 mm at worst here, where extrapolating the same
    # motion (the opponent's estimate of a twin robot) is 35 mm off at the reversal
    assert max(own_err) < 0.015
    assert max(opp_err) > 2 * 0.015
    assert abs(turn(own_v) - turn(true_v)) <= 1.5 * frame
    assert turn(opp_v) - turn(true_v) >= 0.8 * cfg.total_latency
    # position lag of the opponent estimate while the robots run back at full speed
    back = [
        np.hypot(*(o.mean[:2] - truth[round(t, 6)][1][:2]))
        for t, _, o, _ in records
        if flip + 0.2 < t < flip + 0.6 and round(t, 6) in truth
    ]
    assert max(back) > 4 * max(own_err[-20:])


def test_dropped_frames_prediction_continues_covariance_grows():
    cfg = WorldConfig()
    gap = set(range(30, 40))
    records, truth, _ = _run(lambda t: (0.5, 0.3, 0.0), cfg, 55, drop=gap)
    by_frame = {round(land, 6): (own, other) for land, own, other, _ in records}
    traces = []
    for f in range(30, 40):
        land = round(f / 30 + cfg.command_latency, 6)
        own, other = by_frame[land]
        traces.append(np.trace(other.covariance[:2, :2]))
        assert np.hypot(*(own.mean[:2] - truth[land][0][:2])) < 0.03
    assert all(b > a for a, b in zip(traces, traces[1:], strict=False))
    last_land, last_own, _, _ = records[-1]
    assert np.hypot(*(last_own.mean[:2] - truth[round(last_land, 6)][0][:2])) < 0.01


def test_compiled_filter_matches_filterpy():
    kind = robot_kind("omni")
    rng = np.random.default_rng(1)
    fast, ref = Tracker("me", kind, 0.03), oracle_tracker.install(Tracker("me", kind, 0.03))

    class Ob:
        def __init__(self, t, poses, ball):
            self.time, self.names, self.poses, self.ball = t, ("me", "op"), poses, ball

    for f in range(40):
        t = f / 30
        poses = np.array([[0.02 * f, 0.0, 3.1 + 0.05 * f], [0.5, -0.01 * f, 0.0]])
        poses += rng.normal(scale=0.002, size=poses.shape)
        ob = Ob(t, poses, np.array([0.01 * f, 0.2]))
        for tr in (fast, ref):
            tr.observe(ob)
            tr.record_command(t, np.array([0.6, 0.0, 1.5]))
    for name in ("me", "op"):
        np.testing.assert_allclose(fast.estimate(name).mean, ref.estimate(name).mean, atol=1e-9)
        np.testing.assert_allclose(
            fast.estimate(name).covariance, ref.estimate(name).covariance, atol=1e-12
        )
    np.testing.assert_allclose(fast.ball().mean, ref.ball().mean, atol=1e-9)
    # the heading was tracked continuously across the +-pi seam
    assert fast.estimate("me").mean[2] > np.pi


@pytest.mark.parametrize("kind_name", ["omni", "diff"])
def test_response_kernel_matches_reference(kind_name):
    model = ResponseModel.of(robot_kind(kind_name))
    state = np.array([0.1, -0.2, 0.4, 0.3, 0.1, -1.0])
    times = np.array([0.01, 0.03, 0.07])
    cmds = np.array([[1.0, 0.4, 2.0], [-0.5, 0.0, 0.0], [0.2, -0.3, -3.0]])
    args = (state, 0.0, 0.1, times, cmds, model.numbers)
    fast, slow = np.empty(6), np.empty(6)
    advance(*args, fast)
    advance.py_func(*args, slow)
    np.testing.assert_allclose(fast, slow, atol=1e-12)
    assert not np.allclose(fast, state)  # it moved


def test_bad_input():
    tracker = Tracker("me", robot_kind("omni"), 0.03)
    with pytest.raises(ValueError, match="not been observed"):
        tracker.predict_own(0.1)
    with pytest.raises(ValueError, match="finite"):
        tracker.record_command(0.0, np.array([np.nan, 0, 0]))
    with pytest.raises(ValueError):
        TrackerConfig(position_noise=-1.0)


def test_own_prediction_is_reused_only_until_a_command_or_frame_changes_it():
    kind = robot_kind("omni")
    tracker = Tracker("me", kind, 0.1 / 3)

    class Frame:
        def __init__(self, time, x):
            self.time, self.names, self.ball = time, ("me",), None
            self.poses = np.array([[x, 0.0, 0.0]])

    tracker.observe(Frame(0.0, 0.0))
    first = tracker.predict_own(0.1)
    assert tracker.predict_own(0.1) is first  # asked twice for one instant: computed once
    tracker.record_command(0.0, np.array([1.0, 0.0, 0.0]))
    commanded = tracker.predict_own(0.1)
    assert commanded is not first and commanded.mean[0] > first.mean[0]
    tracker.observe(Frame(1 / 30, 0.01))
    assert tracker.predict_own(0.1) is not commanded


def test_state_only_shortcuts_match_the_estimates():
    """``predicted_own_state`` and ``extrapolated_state`` (the hot paths, no covariance) are
    the means of ``predict_own`` and ``extrapolate``; the compiled SPD inverse is exact."""
    _, _, tracker = _run(lambda t: (0.7, -0.3, 1.0), WorldConfig(), 30)
    t = tracker.last_observation_time + 0.1
    np.testing.assert_allclose(tracker.predicted_own_state(t), tracker.predict_own(t).mean,
                               atol=1e-12)
    np.testing.assert_allclose(tracker.extrapolated_state("other", t),
                               tracker.extrapolate("other", t).mean, atol=1e-12)
    rng = np.random.default_rng(0)
    for m in (2, 3):
        a = rng.normal(size=(m, m))
        s = a @ a.T + m * np.eye(m)
        inverse = np.empty((m, m))
        spd_inverse_into(s, np.empty((m, m)), inverse)
        np.testing.assert_allclose(inverse, np.linalg.inv(s), atol=1e-12)


def test_a_missing_own_pose_keeps_the_commands_its_replay_needs():
    """A frame whose own pose is missing leaves the own filter at the previous frame: the
    commands since then must survive, or the next replay would start with the robot still."""
    kind = robot_kind("omni")
    latency = 0.05
    predictions = {}
    for missing in (False, True):
        tracker = Tracker("me", kind, latency)
        speed, dt = 1.0, 1 / 30
        for f in range(16):
            t = f * dt
            tracker.record_command(t - latency, np.array([speed, 0.0, 0.0]))
            x = np.nan if missing and f == 15 else speed * t
            ob = type("Ob", (), {"time": t, "names": ("me",), "ball": None,
                                 "poses": np.array([[x, 0.0, 0.0]])})()
            tracker.observe(ob)
        predictions[missing] = tracker.predict_own(15 * dt + latency).mean[0]
    # 4 mm short when dropped; the filters differ by less than 0.1 mm otherwise (the
    # response model's joint damping slows the robot 0.4 mm/s below this drag-free one's)
    assert abs(predictions[True] - predictions[False]) < 1e-4
