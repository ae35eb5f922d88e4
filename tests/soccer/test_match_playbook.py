"""A match's playbook: adapted after every play, saved atomically, resumed identically."""

from __future__ import annotations

import json

import numpy as np
import pytest

from keepout.soccer.evaluation import OFFENSIVE_PLAYS
from keepout.soccer.match_playbook import STATE_FILE, MatchPlaybook
from keepout.soccer.play import Result
from keepout.soccer.playbook import NormalizedRule, Playbook, load_playbook
from keepout.soccer.view import GameState, TeamView

KICKOFF = TeamView(np.zeros(2), np.zeros(2), np.zeros((2, 2)), np.zeros((1, 2)),
                   game_state=GameState.OUR_KICKOFF)
OUTCOMES = [Result.SUCCEEDED, Result.FAILED]


def play_match(book: MatchPlaybook, plays: int, outcome_rng: np.random.Generator) -> list[int]:
    picks = []
    for _ in range(plays):
        index = book.select(KICKOFF)
        picks.append(index)
        # play 0 scores more often: a test of adaptation as well as of persistence
        scored = outcome_rng.random() < (0.9 if index == 0 else 0.2)
        book.finish(OUTCOMES[0] if scored else OUTCOMES[1])
    return picks


def test_a_resumed_match_makes_the_same_selections_and_weights(tmp_path):
    through = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path / "a", seed=7)
    picks = play_match(through, 12, np.random.default_rng(1))
    outcome_rng = np.random.default_rng(1)
    first = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path / "b", seed=7)
    picks_b = play_match(first, 5, outcome_rng)
    del first                                   # the match stops here
    resumed = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path / "b", seed=999)  # seed is stored
    assert len(resumed.history) == 5
    picks_b += play_match(resumed, 7, outcome_rng)
    assert picks_b == picks
    assert np.array_equal(resumed.playbook.weights, through.playbook.weights)
    assert resumed.history == through.history
    saved = json.loads((tmp_path / "b" / STATE_FILE).read_text())
    assert len(saved["history"]) == 12
    assert saved["plays"] == ["Screen 1", "Screen 2", "Shoot 1", "Shoot 2"]  # file-name order
    assert [p.name for p in (tmp_path / "b").iterdir()] == [STATE_FILE]  # no temporaries


def test_the_weights_on_disk_are_the_adapted_ones(tmp_path):
    book = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, seed=3)
    index = book.select(KICKOFF)
    probability = book.pending[1]
    book.finish(Result.SUCCEEDED)
    expected = Playbook(load_playbook(OFFENSIVE_PLAYS).plays, np.ones(4)).adapted(
        index, probability, Result.SUCCEEDED, NormalizedRule()).weights
    stored = json.loads((tmp_path / STATE_FILE).read_text())["weights"]
    assert np.allclose(stored, expected) and stored[index] == 1.0 and min(stored) < 1.0


def test_a_play_selected_but_unfinished_is_selected_again_on_resume(tmp_path):
    book = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, seed=5)
    play_match(book, 3, np.random.default_rng(0))
    running = book.select(KICKOFF)               # the match stops while it runs
    again = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, seed=5)
    assert again.select(KICKOFF) == running


def test_misuse_and_mismatched_folders_are_clear_errors(tmp_path):
    book = MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, seed=0)
    with pytest.raises(RuntimeError, match="select one first"):
        book.finish(Result.FAILED)
    book.select(KICKOFF)
    with pytest.raises(RuntimeError, match="already running"):
        book.select(KICKOFF)
    book.finish(Result.FAILED)
    with pytest.raises(ValueError, match="competition rule, not|normalized rule, not"):
        MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, rule="competition")
    with pytest.raises(ValueError, match="unknown adaptation rule"):
        MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path, rule="greedy")
    other = OFFENSIVE_PLAYS.parent / "defences"
    with pytest.raises(ValueError, match="not this playbook's"):
        MatchPlaybook.open(other, tmp_path)
    (tmp_path / STATE_FILE).write_text("{")
    with pytest.raises(ValueError, match="cannot read the match playbook"):
        MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path)
    (tmp_path / STATE_FILE).write_text(json.dumps({"format": "other"}))
    with pytest.raises(ValueError, match="not a keepout.playbook-match file"):
        MatchPlaybook.open(OFFENSIVE_PLAYS, tmp_path)
