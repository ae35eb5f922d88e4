"""Table 7.3's predicates on constructed views, and the view's own checks."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.soccer.play import Literal, YAxis
from keepout.soccer.play_language import parse_play
from keepout.soccer.predicates import (
    PREDICATES,
    applicable,
    canonical_predicate,
    done,
    holds,
    y_sign,
)
from keepout.soccer.view import FieldGeometry, GameState, Possession, TeamView, possession_now

OURS, LOOSE, THEIRS = Possession.OURS, Possession.LOOSE, Possession.THEIRS


def view(ball=(0.0, 0.0), history=(), opponents=((1.0, 0.5),), own=((-1.0, 0.0),),
         state=GameState.PLAY):
    return TeamView(np.array(ball), np.zeros(2), np.array(own, dtype=float),
                    np.array(opponents, dtype=float), tuple(history), state)


def truth(name, v, *args):
    return holds(Literal(name, tuple(float(a) for a in args), False, 1), v)


@pytest.mark.parametrize("history, ball_x, offense", [
    ((OURS,), -1.2, True),            # we have it, even deep in our half
    ((THEIRS,), 1.2, False),            # they have it, even deep in theirs
    ((OURS, LOOSE), 0.5, True),           # we lost touch in their half: still attacking
    ((OURS, LOOSE, LOOSE), -0.2, True),       # loose within the midfield band after our possession
    ((OURS, LOOSE), -0.8, False),         # loose deep in our half: back to the ball's side
    ((THEIRS, LOOSE), -0.2, False),         # they had it last
    ((THEIRS, LOOSE), 0.8, True),           # loose deep in their half after their possession
    ((), 0.1, True), ((), -0.1, False), ((LOOSE, LOOSE), 0.1, True),  # no possessor: ball's side
])
def test_offense_and_defense_from_possession_history_and_ball(history, ball_x, offense):
    v = view(ball=(ball_x, 0.0), history=history)
    assert truth("offense", v) is offense
    assert truth("defense", v) is (not offense)


@pytest.mark.parametrize("history, ours, theirs, loose", [
    ((THEIRS, OURS), True, False, False), ((OURS, THEIRS), False, True, False),
    ((OURS, LOOSE), False, False, True), ((), False, False, True)])
def test_possession_predicates_read_the_newest_entry(history, ours, theirs, loose):
    v = view(history=history)
    assert (truth("our_ball", v), truth("their_ball", v), truth("loose_ball", v)) == (
        ours, theirs, loose)


@pytest.mark.parametrize("x, their_side, our_side, midfield", [
    (0.5, True, False, False), (-0.5, False, True, False), (0.2, True, False, True),
    (-0.3, False, True, True), (0.0, False, False, True)])
def test_sides_and_midfield(x, their_side, our_side, midfield):
    v = view(ball=(x, 0.3))
    assert truth("ball_their_side", v) is their_side
    assert truth("ball_our_side", v) is our_side
    assert truth("ball_midfield", v) is midfield


@pytest.mark.parametrize("ball, our_corner, their_corner", [
    ((1.3, 1.0), False, True), ((1.3, -1.0), False, True), ((-1.3, 0.9), True, False),
    ((1.3, 0.2), False, False),    # in front of their goal, not a corner
    ((0.9, 1.0), False, False),    # along the wall but too far from the goal line
])
def test_corners(ball, our_corner, their_corner):
    v = view(ball=ball)
    assert truth("ball_in_our_corner", v) is our_corner
    assert truth("ball_in_their_corner", v) is their_corner


def test_corner_bands_follow_the_geometry():
    narrow = FieldGeometry(corner_depth=0.1)
    v = TeamView(np.array([1.2, 1.0]), np.zeros(2), np.zeros((1, 2)), np.zeros((1, 2)),
                 field=narrow)
    assert not truth("ball_in_their_corner", v)
    assert truth("ball_in_their_corner", view(ball=(1.2, 1.0)))


def test_thresholds_in_metres():
    v = view(ball=(0.4, -0.6))
    assert truth("ball_x_gt", v, 0.3) and not truth("ball_x_gt", v, 0.5)
    assert truth("ball_x_lt", v, 0.5) and not truth("ball_x_lt", v, 0.4)
    assert truth("ball_absy_gt", v, 0.5) and not truth("ball_absy_gt", v, 0.6)
    assert truth("ball_absy_lt", v, 0.7) and not truth("ball_absy_lt", v, 0.6)


def test_opponents_on_our_side_counts_at_least_n():
    v = view(opponents=((-0.5, 0.0), (-1.0, 0.3), (0.5, 0.0)))
    assert truth("nopponents_our_side", v, 2) and not truth("nopponents_our_side", v, 3)
    assert truth("nopponents_our_side", view(opponents=()), 0)


@pytest.mark.parametrize("state", [s for s in GameState if s is not GameState.PLAY])
def test_set_play_predicates(state):
    v = view(state=state)
    for other in GameState:
        if other is not GameState.PLAY:
            assert truth(other.value, v) is (other is state)


def test_spelling_variants_resolve_to_canonical_names():
    assert canonical_predicate("ball.in.their.corner") == "ball_in_their_corner"
    assert canonical_predicate("in_their_corner") == "ball_in_their_corner"
    assert canonical_predicate("ball_x.gt") == "ball_x_gt"
    assert canonical_predicate("nopponents.our_side") == "nopponents_our_side"
    assert canonical_predicate("ball.in.the.corner") is None
    assert len(PREDICATES) == 21


def test_a_play_is_applicable_on_any_disjunct_and_done_on_the_first_condition():
    play = parse_play("PLAY P\nAPPLICABLE our_ball ball_their_side\nAPPLICABLE our_kickoff\n"
                      "DONE aborted !offense\nDONE completed ball_x_gt 1000\n"
                      "ROLE 1\n shoot A\n none\n")
    assert applicable(play, view(ball=(0.5, 0), history=(OURS,)))
    assert not applicable(play, view(ball=(-0.5, 0), history=(OURS,)))
    assert applicable(play, view(ball=(-0.5, 0), state=GameState.OUR_KICKOFF))
    assert done(play, view(ball=(0.5, 0), history=(OURS,))) is None
    assert done(play, view(ball=(1.2, 0), history=(OURS,))).value == "completed"
    assert done(play, view(ball=(1.2, 0), history=(THEIRS,))).value == "aborted"


def test_y_axis_sign_by_ball_and_opponents():
    v = view(ball=(0.0, -0.4), opponents=((0, 0.5), (0, 0.2), (0, -0.1)))
    assert y_sign(YAxis.BALL_SIDE, v) == -1.0
    assert y_sign(YAxis.OPPONENT_SIDE, v) == 1.0
    assert y_sign(YAxis.BALL_THEN_OPPONENTS, v) == -1.0
    assert y_sign(YAxis.BALL_THEN_OPPONENTS, view(ball=(0, 0.01),
                                                  opponents=((0, -0.5),))) == -1.0
    assert y_sign(YAxis.FIXED, v) == 1.0


def test_possession_now_needs_a_close_and_strictly_nearest_robot():
    g = FieldGeometry()
    ball = np.array([0.0, 0.0])
    assert possession_now(ball, np.array([[0.1, 0.0]]), np.array([[0.5, 0]]), g) is OURS
    assert possession_now(ball, np.array([[0.5, 0.0]]), np.array([[0, 0.12]]), g) is THEIRS
    assert possession_now(ball, np.array([[0.3, 0.0]]), np.array([[0, 0.3]]), g) is LOOSE
    assert possession_now(ball, np.array([[0.1, 0.0]]), np.array([[0, 0.1]]), g) is LOOSE
    assert possession_now(ball, np.zeros((0, 2)), np.array([[0, 0.1]]), g) is THEIRS


def test_view_rejects_bad_shapes_and_values():
    with pytest.raises(ValueError, match="own_positions must have shape"):
        TeamView(np.zeros(2), np.zeros(2), np.zeros(3), np.zeros((1, 2)))
    with pytest.raises(ValueError, match="ball_position must be finite"):
        TeamView(np.array([np.nan, 0]), np.zeros(2), np.zeros((1, 2)), np.zeros((1, 2)))
    with pytest.raises(ValueError, match="corner_depth"):
        FieldGeometry(corner_depth=-1)
    v = view()
    with pytest.raises(ValueError):
        v.ball_position[0] = 1.0
