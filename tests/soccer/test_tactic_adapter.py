"""The play executor joined to the match's real tactics (issue 21): the adapter builds every
tactic the evaluation's plays use, binds role arguments, and one executor decision on a real
match's view writes the robots' rows of the command record; the match's evaluation trial."""

from __future__ import annotations

import math

import numpy as np
import pytest

from keepout.engine.command import CommandMode, CommandRecord
from keepout.soccer.evaluation import MATCH_TRIAL, evaluation_plays, resolve_trial
from keepout.soccer.execution import Bindings, PlayExecutor
from keepout.soccer.match_plays import MatchTeam, PlayMatch, play_trial
from keepout.soccer.play_language import parse_tactic
from keepout.soccer.tactic_adapter import RealTactic, _bound, real_factory
from keepout.soccer.tactics import TACTIC_CLASSES


def _by_name():
    offences, defences = evaluation_plays()
    return {play.name: play for play in offences + defences}


def test_the_adapter_builds_every_tactic_of_the_evaluation_plays():
    factory = real_factory(side=None)
    seen = set()
    for play in _by_name().values():
        factory.check(play)  # raises on a tactic without a builder
        for role in play.roles:
            for call in role.tactics:
                tactic = factory(call)
                assert isinstance(tactic, RealTactic)
                assert isinstance(tactic.tactic, TACTIC_CLASSES[call.tactic])
                seen.add(call.tactic)
    assert {"shoot", "mark", "position_for_rebound", "block", "active_def", "stop"} <= seen


def test_role_arguments_are_bound_to_the_robots_and_opponents_filling_them():
    bindings = Bindings({1: 4, 2: 3}, {0: 2})
    assert _bound(parse_tactic("pass 2"), bindings).arg("target") == 3
    assert _bound(parse_tactic("mark 0 from_shot"), bindings).arg("opponent") == 2
    assert _bound(parse_tactic("pass 3"), bindings) is None  # role 3 unfilled
    shoot = parse_tactic("shoot Aim")
    assert _bound(shoot, bindings) is shoot


def _seeing(match: PlayMatch, team: MatchTeam, frames: int = 60):
    for _ in range(frames):
        view = team.team_view()
        if view is not None:
            return view
        match.step()
    raise AssertionError(f"the team saw nothing in {frames} frames")


def test_one_executor_decision_on_a_real_match_writes_the_command_record():
    plays = _by_name()
    match = PlayMatch((plays["Shoot 1"], plays["brick"]), 2, 1, seed=3, seconds=5.0)
    home = match.teams[0]
    view = _seeing(match, home)
    record = CommandRecord(3)
    executor = PlayExecutor(plays["Shoot 1"], real_factory(home), [0, 1])
    decision = executor.decide(view, match.world.time, record)
    # kick-off: home's last robot (1) stands behind the ball, so it is the cheaper shooter
    assert dict(decision.roles) == {1: 1, 2: 0}
    assert dict(decision.tactics) == {1: "shoot", 0: "position_for_rebound"}
    assert decision.active_robot == 1 and decision.result is None
    assert record.written == {0, 1}  # the defender's row (2) is not this team's
    rows = record.array
    assert (rows["mode"][[0, 1]] == CommandMode.POSE).all()
    ball = view.ball_position
    assert math.hypot(rows["x"][1] - ball[0], rows["y"][1] - ball[1]) < 0.3
    assert rows["x"][0] > 0.5  # the rebounder heads for their goal's side


def test_the_attackers_play_kicks_the_ball_on_the_match():
    plays = _by_name()
    match = PlayMatch((plays["Shoot 2"], plays["brick"]), 2, 1, seed=1, seconds=8.0)
    while not match.world.kicks[:2].any() and match.world.time < 6.0:
        match.step()
    assert match.world.kicks[1] > 0, f"no kick by {match.world.time:.1f} s"


def test_the_evaluation_trial_is_the_matchs_and_seeded():
    trial = resolve_trial(MATCH_TRIAL)
    plays = _by_name()
    first = trial(plays["Shoot 1"], plays["block"], np.random.default_rng(7), 2.0)
    again = play_trial(plays["Shoot 1"], plays["block"], np.random.default_rng(7), 2.0)
    assert isinstance(first, bool) and first == again
    with pytest.raises(ValueError, match="time_limit"):
        play_trial(plays["Shoot 1"], plays["block"], np.random.default_rng(0), 0.0)


@pytest.mark.expensive
def test_shoot_scores_against_the_brick_in_some_of_a_few_full_trials():
    plays = _by_name()
    wins = [play_trial(plays["Shoot 2"], plays["brick"], np.random.default_rng([5, i]), 20.0)
            for i in range(4)]
    assert any(wins), wins
