"""The strategy loop: select a play, execute it, adapt the match's playbook on its result.
Tactics are the executor tests' doubles."""

from __future__ import annotations

import json

import numpy as np
import pytest
from tactic_doubles import Scripts

from keepout.engine.command import CommandRecord
from keepout.soccer.evaluation import OFFENSIVE_PLAYS
from keepout.soccer.execution import ExecutorConfig, RefereeEvent
from keepout.soccer.match_playbook import STATE_FILE, MatchPlaybook
from keepout.soccer.play import Result
from keepout.soccer.strategy import TeamStrategy
from keepout.soccer.tactic_adapter import RegistryFactory
from keepout.soccer.view import GameState, Possession, TeamView

KICKOFF = TeamView(np.zeros(2), np.zeros(2), np.array([[-1.3, 0.0], [-0.2, 0.1], [-0.2, -0.3]]),
                   np.array([[0.5, 0.0]]), game_state=GameState.OUR_KICKOFF)
DEFENDING = TeamView(np.array([-0.8, 0.0]), np.zeros(2), KICKOFF.own_positions,
                     KICKOFF.opponent_positions, (Possession.THEIRS,))


def strategy(tmp_path, scripts):
    book = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, rule="competition", seed=11)
    return TeamStrategy(book, scripts, (0, 1, 2), ExecutorConfig(goalie=0)), book


def test_results_of_executed_plays_adapt_and_persist_the_playbook(tmp_path):
    scripts = Scripts()
    team, book = strategy(tmp_path, scripts)
    commands = CommandRecord(3)
    first = team.decide(KICKOFF, 0.0, commands)
    assert first.play in book.playbook.names and first.result is None
    assert set(first.roles.values()) == {1, 2}                  # the goalie fills no role
    scripts.succeed("shoot")                                    # the shot is taken
    done = team.decide(KICKOFF, 0.1, commands)
    assert done.result is Result.COMPLETED and team.executor is None
    weights = book.playbook.weights
    played = book.playbook.names.index(first.play)
    assert weights[played] == 1.0 and np.allclose(np.delete(weights, played), 3 / 4)  # x 4/3
    second = team.decide(KICKOFF, 0.2, commands)
    goal = team.decide(KICKOFF, 0.3, commands, event=RefereeEvent.GOAL_FOR)
    assert goal.result is Result.SUCCEEDED and goal.play == second.play
    saved = json.loads((tmp_path / STATE_FILE).read_text())
    assert [(r["play"], r["result"]) for r in saved["history"]] == [
        (first.play, "completed"), (second.play, "succeeded")]


def test_no_play_runs_when_none_is_applicable_and_stray_events_credit_none(tmp_path):
    scripts = Scripts()
    team, book = strategy(tmp_path, scripts)
    commands = CommandRecord(3)
    commands.go_to(1, 1.0, 1.0)
    idle = team.decide(DEFENDING, 0.0, commands)        # the offensive plays need offense
    assert idle.play == "" and idle.reason == "no play applicable" and team.executor is None
    assert commands.array[1]["mode"] == 0
    stray = team.decide(KICKOFF, 0.1, commands, event=RefereeEvent.GOAL_AGAINST)
    assert stray.result is None and book.history == ()


def test_a_playbook_with_a_tactic_the_match_lacks_fails_at_once(tmp_path):
    book = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path)
    with pytest.raises(ValueError, match="does not implement: mark"):
        TeamStrategy(book, RegistryFactory({"shoot": Scripts(),
                                            "position_for_rebound": Scripts()}), (1, 2))
