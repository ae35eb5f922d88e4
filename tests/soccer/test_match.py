"""The match on the engine (issue 20, items 3 and 6): the CLI, the recording, the ball as a
robot tracks it through a kick, and seeding."""

from __future__ import annotations

import numpy as np
from occlusion import hide_from_camera

from keepout.cli import main
from keepout.soccer.match import Match


def test_match_prints_the_score_and_writes_a_recording(tmp_path, capsys):
    out = tmp_path / "match.rrd"
    assert main(["soccer", "match", "--home", "shoot Aim", "--away", "goalie", "--seconds",
                 "3", "--record", str(out)]) == 0
    text = capsys.readouterr().out
    assert "2002 field, realism thesis: home " in text and "after 3.0 s" in text
    assert out.stat().st_size > 10_000


def test_match_reports_bad_input_in_one_line(capsys):
    assert main(["soccer", "match", "--home", "shoot Sideways", "--seconds", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert "shoot's <mode>" in err and "\n" not in err
    assert main(["soccer", "match", "--field", "moon", "--seconds", "1"]) == 2
    assert "no field preset 'moon'" in capsys.readouterr().err


def _kick_match(seed: int) -> Match:
    return Match(["shoot Aim"], [], seed=seed, poses={"home0": (-0.9, 0.05, 0.0)},
                 ball=(-0.5, 0.0), seconds=5.0)


def test_the_robots_ball_estimate_recovers_within_frames_of_a_kick():
    match = _kick_match(0)
    world, engine = match.world, match.engine
    still = []
    while not world.kicks[0]:
        match.step()
        # the filter at its last frame's capture time (the ball at rest: where it is now)
        estimate = engine.ball(0, float(engine.ball_status[0, 0]))
        resting = float(np.hypot(*world.true_ball_velocity())) < 0.01
        if estimate is not None and world.time > 0.5 and resting:
            still.append(float(np.hypot(*(estimate[:2] - world.true_ball()))))
    assert still and max(still) < 0.008  # the ball at rest: within 4 sigma of the noise
    errors = []
    for _ in range(8):  # 8 frames after the kick, the ball rolling at several m/s
        match.step()
        if not match.result.goals:
            errors.append(float(np.hypot(*(engine.ball(0, world.time)[:2] - world.true_ball()))))
    # the observation latency (67 ms) hides the kick for two frames; after that the gate
    # restarts the estimate, which then tracks within centimetres, not a kick's drag
    assert errors and min(errors[-3:]) < 0.05, errors


def test_same_seed_same_match():
    def run(seed):
        match = _kick_match(seed)
        for _ in range(45):
            match.step()
        return match.world.true_ball(), match.world.true_poses()

    (ball_a, poses_a), (ball_b, poses_b) = run(3), run(3)
    assert np.array_equal(ball_a, ball_b) and np.array_equal(poses_a, poses_b)


def test_each_robots_view_is_its_own_trackers_estimates_in_its_teams_frame():
    """The match's view (built from the stacked tracker arrays at once) is what the
    tracker's own methods say, mirrored for the away team: own pose and velocity predicted,
    every other robot extrapolated, the ball its own filter's."""
    from keepout.soccer.field import mirror

    match = Match(["goalie", "shoot Aim"], ["goalie", "shoot Aim"], seed=2, seconds=5.0)
    world, checked = match.world, 0
    while world.time < 1.5:
        match.step()
        time = world.time
        decided = match._decision_views(time)  # what decide() hands the tactics
        for i, name in enumerate(world.robot_names):
            view, tracker = match.view(i, time), match.controllers[i].tracker
            assert (view is None) == (decided[i] is None)
            if view is None:
                continue
            for key in ("pose", "velocity", "ball", "ball_velocity", "teammates", "opponents",
                        "teammate_seen", "opponent_seen"):
                assert np.array_equal(getattr(view, key), getattr(decided[i], key),
                                      equal_nan=True)
            assert (view.index, view.kicks, view.time) == (decided[i].index, decided[i].kicks,
                                                           decided[i].time)
            away = i >= world.n_home
            turn = mirror if away else np.asarray
            sign = -1.0 if away else 1.0
            own = tracker.predicted_own_state(time)
            np.testing.assert_allclose(view.pose, turn(own[:3]), atol=1e-12)
            np.testing.assert_allclose(view.velocity, sign * own[3:5], atol=1e-12)
            ball = match.engine.ball(i, time)
            np.testing.assert_allclose(view.ball, turn(ball[:2]), atol=1e-12)
            np.testing.assert_allclose(view.ball_velocity, sign * ball[2:4], atol=1e-12)
            names = world.names_away if away else world.names_home
            others = world.names_home if away else world.names_away
            mates = [own[:2] if n == name else tracker.extrapolated_state(n, time)[:2]
                     for n in names]
            np.testing.assert_allclose(view.teammates, turn(np.array(mates)), atol=1e-12)
            # a fixed axis: every opponent in its own row, NaN (and not seen) until tracked
            seen = [tracker.extrapolated_state(n, time)[:2] if tracker.has(n)
                    else np.full(2, np.nan) for n in others]
            np.testing.assert_allclose(view.opponents, turn(np.array(seen)), atol=1e-12)
            assert list(view.opponent_seen) == [tracker.has(n) for n in others]
            assert view.teammate_seen.all()
            assert view.index == names.index(name) and view.time == time
            checked += 1
    assert checked > 100


def test_an_opponent_not_seen_keeps_every_other_opponents_index():
    """The view's robot axis is fixed: with away0 hidden from the camera (a missed
    detection in every frame), away1 is still opponent 1, flagged seen while away0 is not,
    and ``mark 1`` marks away1 (had the view dropped away0, away1 would have become
    opponent 0 and ``mark 1`` would have had no one to mark)."""
    match = Match(["mark 1 from_ball"], ["stop", "stop"], seed=4, seconds=10.0,
                  poses={"home0": (-0.8, 0.0, 0.0), "away0": (0.6, 0.6, np.pi),
                         "away1": (0.6, -0.6, np.pi)}, ball=(0.0, 0.0))
    world = match.world
    hide_from_camera(world, "away0")
    while world.time < 2.5:
        match.step()
    view = match.view(0, world.time)
    assert list(view.opponent_seen) == [False, True]
    assert np.isnan(view.opponents[0]).all()
    away1 = world.true_pose("away1")[:2]
    assert np.hypot(*(view.opponents[1] - away1)) < 0.02
    ball = world.true_ball()[:2]
    mark = away1 + 0.25 * (ball - away1) / np.hypot(*(ball - away1))
    assert np.hypot(*(world.true_pose("home0")[:2] - mark)) < 0.05
