"""Plays on the real match (issue 21): the team's fused view and the referee's game state,
goals reaching the running plays, opportunistic shots, and a playbook team (TeamStrategy)
on PlayMatch. Scripted situations on the engine, a few simulated seconds each."""

from __future__ import annotations

import math

import numpy as np
import pytest

from keepout.soccer.evaluation import OFFENSIVE_PLAYS, evaluation_plays
from keepout.soccer.field import field_preset
from keepout.soccer.match import KICKOFF_MOVED
from keepout.soccer.match_playbook import STATE_FILE, MatchPlaybook
from keepout.soccer.match_plays import PlayMatch
from keepout.soccer.opportunism import shot_chance
from keepout.soccer.play import Result
from keepout.soccer.play_language import parse_play
from keepout.soccer.referee import Call
from keepout.soccer.strategy import TeamStrategy
from keepout.soccer.tactics import TOUCH, RobotView
from keepout.soccer.view import GameState

#: a play whose roles never shoot: only opportunism can
WANDER = parse_play("""PLAY Wander
APPLICABLE offense
ROLE 1
  position {-1000 800} 0
  none
ROLE 2
  position {-1000 -800} 0
  none
""")


def _plays():
    offences, defences = evaluation_plays()
    return {play.name: play for play in offences + defences}


def _until(match: PlayMatch, condition, seconds: float) -> int:
    call = Call.NONE
    while not condition() and match.world.time < seconds:
        call = match.step()
    return call


def test_the_team_view_fuses_its_robots_views_and_the_referee_sets_the_kickoff():
    plays = _plays()
    match = PlayMatch((plays["Shoot 1"], plays["block"]), 2, 1, seed=3, seconds=5.0)
    home, away = match.teams
    _until(match, lambda: home.team_view() is not None and away.team_view() is not None, 2.0)
    view = home.team_view()
    robots = [home.robot_view(r) for r in range(2)]
    assert np.allclose(view.own_positions, [r.position for r in robots])  # each its own
    assert np.allclose(view.ball_position, np.mean([r.ball for r in robots], axis=0))
    true_defender = match.world.true_poses()[2, :2]
    assert view.opponent_positions.shape == (1, 2)
    assert np.hypot(*(view.opponent_positions[0] - true_defender)) < 0.05
    assert view.game_state is GameState.OUR_KICKOFF
    assert away.team_view().game_state is GameState.THEIR_KICKOFF
    # the away team's view is in its own frame: the defender stands in its own half, x < 0
    assert away.team_view().own_positions[0, 0] < 0
    _until(match, lambda: match.kicking is None, 3.0)
    assert match.kicking is None, "the kick-off never ended"
    assert np.hypot(*match.world.true_ball()) > KICKOFF_MOVED
    assert home.team_view().game_state is GameState.PLAY
    assert away.team_view().game_state is GameState.PLAY


def _in_front_of_their_goal(play, defence, **kwargs) -> PlayMatch:
    """Home robot 0 just behind the ball, 0.5 m from the away goal, facing it."""
    ball = (0.9, 0.0)
    poses = {"home0": (ball[0] - TOUCH - 0.005, 0.0, 0.0), "home1": (-0.8, -0.6, 0.0),
             "away0": (-0.5, 0.9, math.pi)}
    return PlayMatch((play, defence), 2, 1, seed=4, seconds=6.0, poses=poses, ball=ball,
                     **kwargs)


def test_a_goal_ends_both_teams_plays_and_the_conceding_team_kicks_off():
    plays = _plays()
    match = _in_front_of_their_goal(plays["Shoot 1"], plays["brick"])
    assert match.kicking is None  # a match from given poses starts in play
    call = _until(match, lambda: match.result.home > 0, 4.0)
    assert call == Call.GOAL_EAST, "the shot from 0.4 m did not score"
    assert match.game_state(home=False) is GameState.OUR_KICKOFF
    assert match.game_state(home=True) is GameState.THEIR_KICKOFF
    goal_time = match.world.time
    _until(match, lambda: any(r[0] >= goal_time for r in match.results), goal_time + 2.0)
    ended = {(team, play, result, reason) for time, team, play, result, reason in match.results
             if time >= goal_time}
    assert ended == {("home", "Shoot 1", Result.SUCCEEDED, "referee goal_for"),
                     ("away", "brick", Result.FAILED, "referee goal_against")}


def _view(position, heading, ball, opponents=(), ball_velocity=(0.0, 0.0)) -> RobotView:
    return RobotView(np.array([*position, heading]), np.zeros(2), np.array(ball, dtype=float),
                     np.array(ball_velocity, dtype=float), np.full((1, 2), np.nan),
                     np.array(opponents, dtype=float).reshape(-1, 2), 0, 0,
                     field_preset("2002"))


def test_a_shot_is_quick_and_likely_only_when_lined_up_open_and_close():
    ball = (0.9, 0.0)
    lined_up = _view((ball[0] - TOUCH, 0.0), 0.0, ball)
    open_shot = shot_chance(lined_up)
    assert open_shot.time < 0.1 and open_shot.probability > 0.95
    blocked = shot_chance(_view((ball[0] - TOUCH, 0.0), 0.0, ball,
                                opponents=[(1.3, 0.0), (1.15, 0.2), (1.15, -0.2)]))
    assert blocked.probability < 0.3
    assert shot_chance(_view((0.0, 0.5), 0.0, ball)).time > 0.5        # far from the ball
    assert shot_chance(_view((ball[0] + TOUCH, 0.0), math.pi, ball)).time > 0.5  # wrong side
    assert math.isinf(shot_chance(_view((ball[0] - TOUCH, 0.0), 0.0, ball,
                                        ball_velocity=(1.5, 0.0))).time)  # rolling
    far = shot_chance(_view((-0.8 - TOUCH, 0.0), 0.0, (-0.8, 0.0), opponents=[(1.35, 0.1)]))
    near = shot_chance(_view((0.8 - TOUCH, 0.0), 0.0, (0.8, 0.0), opponents=[(1.35, 0.1)]))
    assert far.probability < near.probability  # the goalkeeper has longer to close the gap


@pytest.mark.parametrize("opportunism", [True, False])
def test_a_robot_with_a_quick_likely_shot_takes_it_whatever_its_role(opportunism):
    plays = _plays()
    match = _in_front_of_their_goal(WANDER, plays["brick"], opportunism=opportunism)
    call = _until(match, lambda: match.result.home > 0, 2.0)
    if opportunism:
        assert call == Call.GOAL_EAST
    else:  # its role sends it away: no kick, no goal
        assert match.result.home == 0 and match.world.kicks[0] == 0


def test_the_opportunist_is_recorded_and_returns_to_its_role_after_the_shot():
    plays = _plays()
    match = _in_front_of_their_goal(WANDER, plays["brick"])
    seen = []
    while match.result.home == 0 and match.world.time < 2.0:
        match.step()
        if match.decisions[0] is not None:
            seen.append(match.decisions[0])
    shots = [d for d in seen if d.opportunist is not None]
    assert shots and all(d.opportunist == 0 and d.tactics[0] == "shoot (opportunistic)"
                         for d in shots)
    assert seen[-1].opportunist is None  # once the ball has gone, back to its role
    assert seen[-1].tactics[0] == "position"


def test_a_playbook_team_selects_executes_and_adapts_on_the_match(tmp_path):
    plays = _plays()
    book = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, rule="competition", seed=2)
    before = book.playbook.weights.copy()
    match = PlayMatch((book, plays["block"]), 2, 1, seed=5, seconds=6.0)
    assert isinstance(match.strategies[0], TeamStrategy)
    _until(match, lambda: any(r[1] == "home" for r in match.results), 6.0)
    ended = [r for r in match.results if r[1] == "home"]
    assert ended, "no home play ended in 6 s"
    assert [run.play for run in book.history] == [r[2] for r in ended]
    assert [run.result for run in book.history] == [r[3] for r in ended]
    assert (tmp_path / STATE_FILE).exists()
    assert not np.allclose(book.playbook.weights, before)  # competition: every result moves it
