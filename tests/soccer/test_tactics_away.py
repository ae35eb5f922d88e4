"""``mark`` and ``pass`` on the away team (issue 20): the away team's views are half-turned
and index its teammates and opponents by team index, so ``pass k`` reaches the away robot k
and ``mark k`` covers the home robot k, as on the home side. Three robots a side so that
an index off by the other team's size, or read from the wrong team, sends the ball or the
marker to the wrong robot."""

import math

import numpy as np

from keepout.soccer.match import Match


def _near(match: Match, name: str) -> float:
    return float(np.hypot(*(match.world.true_ball() - match.world.true_pose(name)[:2])))


def test_an_away_pass_reaches_the_away_robot_it_names():
    poses = {"home0": (0.0, 1.0, 0.0), "home1": (0.3, -1.0, 0.0), "home2": (-0.5, 1.0, 0.0),
             "away0": (-0.9, -0.3, 0.0), "away1": (0.9, -0.3, math.pi),
             "away2": (-0.6, 0.6, 0.0)}
    match = Match(["stop"] * 3, ["receive_pass", "pass 0", "stop"], seed=1, poses=poses,
                  ball=(0.6, -0.3), seconds=4.0)
    match.play(stop_when=lambda m: _near(m, "away0") < 0.14)
    assert match.world.kicks[4] >= 1  # away1 kicked
    assert _near(match, "away0") < 0.14, match.world.true_ball()


def test_an_away_mark_covers_the_home_robot_it_names():
    poses = {"home0": (-0.3, -0.6, 0.0), "home1": (-0.2, 0.6, 0.0), "home2": (-1.0, 0.0, 0.0),
             "away0": (0.9, 0.0, math.pi)}
    match = Match(["stop"] * 3, ["mark 1 from_ball"], seed=2, poses=poses, ball=(0.6, -0.4),
                  seconds=3.0)
    match.play()
    marker = match.world.true_pose("away0")[:2]
    mate, ball = match.world.true_pose("home1")[:2], match.world.true_ball()
    d = ball - mate
    t = float(np.clip((marker - mate) @ d / float(d @ d), 0.0, 1.0))
    assert float(np.hypot(*(mate + t * d - marker))) < 0.08  # on home1's line to the ball
    assert 0.15 < float(np.hypot(*(marker - mate))) < 0.35  # about 0.25 m from home1
