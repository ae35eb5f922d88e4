"""The match on the engine (issue 20, items 3 and 6): the CLI, the recording, the ball as a
robot tracks it through a kick, and seeding."""

from __future__ import annotations

import numpy as np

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
