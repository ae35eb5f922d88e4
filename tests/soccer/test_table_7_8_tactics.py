"""The tactic defects that kept Table 7.8's attackers from scoring (issue 21 item 5,
docs/soccer/table_7_8.md), each on a scripted MuJoCo situation judged on the true state."""

from dataclasses import replace

import numpy as np

from keepout.soccer.field import field_preset
from keepout.soccer.match import Match
from keepout.soccer.referee import restart_spot
from keepout.soccer.tactics import (
    BALL_RADIUS,
    ROBOT_RADIUS,
    TOUCH,
    Order,
    RobotView,
    best_shot,
    kick_towards,
    make_tactic,
)


def _view(ball, position=(0.0, 0.0), heading=0.0):
    return RobotView(np.array([*position, heading]), np.zeros(2), np.array(ball), np.zeros(2),
                     np.array([position]), np.zeros((0, 2)), 0, 0, field_preset("2002"))


def _with(view, **robots):
    """The view with other robots, each seen (its seen flags worked out again)."""
    return replace(view, teammate_seen=None, opponent_seen=None, **robots)


def test_a_ball_at_the_side_wall_is_pulled_off_it_not_rounded_for_ever():
    """Ball 3 cm from the south wall: the point behind it on the line to goal is off the
    field, so the shooter takes it from the field side (facing the wall) instead."""
    order = Order()
    kick_towards(_view((0.3, -1.1), position=(0.0, -0.8)), order, np.array([1.4, 0.0]), 5.0)
    assert order.dribble > 0 and order.mode == "pose"
    assert order.heading is not None and abs(order.heading + np.pi / 2) < 0.05  # faces the wall
    assert order.kick_speed == 0.0


def test_the_shooter_plays_a_ball_off_the_side_wall_and_shoots():
    """Scripted: the ball at rest 3 cm from the side wall, a lone shooter beside it. Upright
    walls and no way behind the ball left the old shooter circling it for good."""
    match = Match(["shoot Aim"], [], seed=3, poses={"home0": (0.0, -0.85, 0.0)},
                  ball=(0.3, -1.1), seconds=8.0)
    match.play(stop_when=lambda m: m.world.kicks[0] > 0)
    assert match.world.kicks[0] == 1, f"no kick in {match.world.time:.1f} s"
    assert float(match.world.true_ball_velocity()[0]) > 0.5  # towards their goal


def test_active_def_clears_a_ball_it_has_stolen():
    """Table 7.1: active_def switches between steal and clear; the old one stole the ball
    and sat on it with its dribbler for the rest of the trial."""
    match = Match(["stop"], ["active_def"], seed=4,
                  poses={"home0": (-1.0, 0.8, 0.0), "away0": (1.0, 0.0, np.pi)},
                  ball=(0.4, 0.2), seconds=6.0)
    match.play(stop_when=lambda m: m.world.kicks[1] > 0)
    assert match.world.kicks[1] == 1, f"no clear in {match.world.time:.1f} s"
    speed = float(np.hypot(*match.world.true_ball_velocity()))
    assert speed > 1.0


def test_a_ball_by_the_post_is_taken_from_the_side_the_defender_leaves_open():
    """Ball on the end line just outside the post, a blocker in the mouth beside it: the
    straight way in (from the field, along -x) runs into the blocker, so the shooter comes
    in from the open side; with the straight way only, it stood still for good."""
    view = _view((1.375, 0.292), position=(1.1, 0.45))
    view = _with(view, opponents=np.array([[1.28, 0.15]]))
    order = Order()
    kick_towards(view, order, np.array([1.4, 0.0]), 5.0)
    assert order.dribble > 0 and order.heading is not None
    way_in = -np.array([np.cos(order.heading), np.sin(order.heading)])
    reach = np.array([1.375, 0.292]) + way_in * (TOUCH - 0.01)  # where it takes the ball
    assert float(np.hypot(*(reach - (1.28, 0.15)))) > 2 * ROBOT_RADIUS



def _off_path(view, point):
    """How far ``point`` is from our shot's path (ball to :func:`best_shot`)."""
    ball, target = view.ball, best_shot(view)
    path = target - ball
    t = float(np.clip((point - ball) @ path / float(path @ path), 0.0, 1.0))
    return float(np.hypot(*(point - (ball + t * path))))


def test_a_screen_stands_between_the_defender_and_our_shot():
    """mark 0 from_shot (Table 7.1: prevent them "blocking a shot"): the screener stands
    beside the defender, on the side of our shot's path; the old mark stood 0.3 m from the
    defender towards our own goal, about as far from the path as the defender itself."""
    view = _view((0.3, -0.1), position=(0.0, 0.0))
    view = _with(view, opponents=np.array([[1.0, 0.3]]))
    order = Order()
    make_tactic("mark 0 from_shot").step(view, order)
    point = np.array([order.x, order.y])
    assert float(np.hypot(*(point - view.opponents[0]))) < 0.3
    assert _off_path(view, point) < _off_path(view, view.opponents[0]) - 0.15
    assert _off_path(view, point) > ROBOT_RADIUS + BALL_RADIUS  # not in our own shot's way


def test_a_screen_of_a_defender_on_the_path_goes_between_it_and_the_ball():
    """A defender closing the ball down along our shot's path (active_def): no room beside
    it, so the screener gets in its way to the ball."""
    view = _view((0.3, 0.0), position=(0.0, 0.5))
    view = _with(view, opponents=np.array([[0.8, 0.0]]))
    order = Order()
    make_tactic("mark 0 from_shot").step(view, order)
    point = np.array([order.x, order.y])
    assert 0.3 < point[0] < 0.8 and abs(point[1]) < 0.05


def test_a_ball_at_the_wall_is_not_taken_from_where_a_teammate_screens():
    """Ball at the north wall, our screener standing on the straight way in: the shooter
    comes in from another side (it waited behind its teammate for good before)."""
    view = _view((1.088, 1.121), position=(0.9, 1.05))
    view = _with(view, teammates=np.array([[0.9, 1.05], [1.05, 0.9]]),  # own, the screener
                 opponents=np.array([[1.25, 0.5]]))
    order = Order()
    kick_towards(view, order, np.array([1.4, 0.0]), 5.0)
    assert order.dribble > 0 and order.heading is not None
    way_in = -np.array([np.cos(order.heading), np.sin(order.heading)])
    point = np.array([1.088, 1.121]) + way_in * (TOUCH + 0.1)  # where it comes in from
    for other in ((1.05, 0.9), (1.25, 0.5)):
        assert float(np.hypot(*(point - other))) > 2 * ROBOT_RADIUS


def test_a_ball_at_the_end_wall_is_not_taken_through_a_blocker_beside_it():
    """Ball 5 cm from their end wall, the blocker 0.17 m from it (Shoot 1 v. block, trial
    0, docs/soccer/table_7_8.md): the straight way in is clear 0.21 m out but the point
    where the shooter takes the ball lies in the blocker, so the planner stopped short and
    the ball lay there; the side checked must be clear at both points."""
    ball = np.array([1.35, 0.4])
    blocker = np.array([1.33, 0.23])
    view = _with(_view(tuple(ball), position=(1.0, 0.45)), opponents=np.array([blocker]))
    order = Order()
    kick_towards(view, order, np.array([1.4, 0.0]), 5.0)
    assert order.dribble > 0 and order.heading is not None
    way_in = -np.array([np.cos(order.heading), np.sin(order.heading)])
    for reach in (TOUCH + 0.1, TOUCH - 0.01):  # where it comes in from, where it takes it
        point = ball + way_in * reach
        assert float(np.hypot(*(point - blocker))) > 2 * ROBOT_RADIUS + 0.03


def test_a_ball_stuck_at_a_wall_is_restarted_at_a_neutral_spot():
    """The referee's stuck-ball restart: a ball still 3 cm from the side wall was put back
    only 0.1 m from the wall (about 5 cm moved), where it stuck again; a stuck ball on the
    field goes to the nearest neutral spot no robot covers, a ball out 0.1 m inside."""
    robots = np.array([[0.2, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    spot = restart_spot(np.array([0.6, 1.1235]), 1.4, 1.15, robots, 0.15)
    assert tuple(spot) == (0.7, 0.575)  # the nearest quarter point
    out = restart_spot(np.array([0.6, 1.3]), 1.4, 1.15, robots, 0.15)
    assert np.allclose(out, (0.6, 1.05))


def _lined_up(view):
    """The view with the robot just behind the ball on its line to :func:`best_shot`,
    facing along it (shoot's kick then fires this decision)."""
    aim = best_shot(view) - view.ball
    aim = aim / np.hypot(*aim)
    pose = np.array([*(view.ball - aim * (TOUCH + 0.005)), np.arctan2(aim[1], aim[0])])
    return replace(view, pose=pose, teammates=np.array([pose[:2]]))


def test_shoot_aim_does_not_kick_into_a_shut_goal_but_dribbles_for_an_opening():
    """shoot Aim lined up behind the ball, a defender 0.4 m ahead shadowing the whole
    mouth: the old shooter kicked into it (85-90% of the kicks against block, docs/soccer/
    table_7_8.md); CMDragons'02's shoot Aim dribbles to an open shot when nothing is open,
    and kicks once one is."""
    view = _view((0.5, 0.0))
    shut = _lined_up(_with(view, opponents=np.array([[0.9, 0.0]])))
    order = Order()
    make_tactic("shoot Aim").step(shut, order)
    assert order.kick_speed == 0.0 and order.dribble > 0
    opened = _lined_up(_with(view, opponents=np.array([[0.9, 0.45]])))
    order = Order()
    make_tactic("shoot Aim").step(opened, order)
    assert order.kick_speed > 0
    order = Order()
    make_tactic("shoot NoAim").step(replace(shut, pose=np.array([0.5 - TOUCH - 0.005, 0, 0])),
                                    order)  # NoAim: no aiming, kicks all the same
    assert order.kick_speed > 0


def test_shoot_aim_dribbles_round_a_still_defender_before_it_kicks():
    """Scripted (MuJoCo): the ball 0.45 m from a still defender standing square in front of
    the goal (its shadow covers the mouth), the shooter behind the ball. The old shooter's
    first kick hit the defender; now the ball is carried aside first and the kick passes
    the defender to the goal line."""
    match = Match(["shoot Aim"], ["stop"], seed=5,
                  poses={"home0": (0.25, 0.0, 0.0), "away0": (0.85, 0.0, np.pi)},
                  ball=(0.4, 0.0), seconds=6.0)
    start = np.array([0.4, 0.0])
    kicked_from, furthest, last = [], [0.0], [start]

    def watch(m):
        ball = m.world.true_ball()
        if m.world.kicks[0] >= 1 and not kicked_from:
            kicked_from.append(last[0])  # where the ball lay the decision before the kick
        if kicked_from:
            furthest[0] = max(furthest[0], float(ball[0]))
        last[0] = ball.copy()

    match.play(on_frame=watch, stop_when=lambda m: m.result.home > 0 or m.world.time > 5.0)
    assert kicked_from, "no kick in 5 s"
    assert float(np.hypot(*(kicked_from[0] - start))) > 0.15  # carried aside first
    assert furthest[0] > 1.3 or match.result.home == 1  # past the defender, not into it
