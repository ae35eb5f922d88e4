"""The view's robot axes are fixed and a robot own tracker has not seen is a NaN row: the
tactics that read every robot must leave such rows out, not let a NaN pick for them."""

import numpy as np

from keepout.soccer.field import field_preset
from keepout.soccer.tactics import ReceiveDeflection, RobotView, shot_line

FIELD = field_preset("2002")


def _goalie_view(opponents: np.ndarray) -> RobotView:
    """Our goalie on its line, the ball 1 m out, opponents as given (a NaN row: unseen)."""
    return RobotView(np.array([-1.3, 0.0, 0.0]), np.zeros(2), np.array([-0.4, 0.05]),
                     np.zeros(2), np.array([[-1.3, 0.0]]), opponents, 0, 0, FIELD)


def test_a_shooter_lined_up_is_read_while_another_opponent_is_unseen():
    """The shooter stands behind the ball on a line into our goal; its teammate, row 0, is
    not seen. NaN's argmin used to pick the unseen row and lose the shot."""
    shooter = np.array([-0.4 + 0.09, 0.05])
    seen_only = shot_line(_goalie_view(shooter[None, :]))
    with_unseen = shot_line(_goalie_view(np.array([[np.nan, np.nan], shooter])))
    assert seen_only is not None and with_unseen is not None
    np.testing.assert_allclose(with_unseen, seen_only)


def test_a_loose_ball_is_judged_against_the_teammates_seen():
    """A slow ball 0.3 m from the receiver, the one other teammate unseen: the ball is its
    to take (an unseen row must not count as a teammate at the ball, nor as none at all
    when a seen teammate stands nearer)."""
    tactic = ReceiveDeflection.__new__(ReceiveDeflection)
    ball = np.array([0.3, 0.0])

    def view(mates):
        return RobotView(np.array([0.0, 0.0, 0.0]), np.zeros(2), ball, np.zeros(2),
                         np.array(mates, dtype=float), np.zeros((0, 2)), 0, 0, FIELD)

    assert tactic._loose(view([[0.0, 0.0], [np.nan, np.nan]]))
    assert not tactic._loose(view([[0.0, 0.0], [0.35, 0.0], [np.nan, np.nan]]))
