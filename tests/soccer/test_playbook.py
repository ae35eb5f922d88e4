"""Play selection and the adaptation rules: worked numbers, bounds, files."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from keepout.soccer.play import Result
from keepout.soccer.playbook import (
    RESULTS,
    CompetitionRule,
    NormalizedRule,
    Playbook,
    draw,
    load_playbook,
    selection_probabilities,
    update_weights,
)
from keepout.soccer.view import Possession, TeamView

PLAYS = Path(__file__).parents[2] / "keepout" / "soccer" / "plays"


def code(result: Result) -> np.ndarray:
    return np.array(RESULTS.index(result))


def test_selection_is_proportional_among_applicable_plays():
    p = selection_probabilities(np.array([1.0, 3.0, 4.0]), np.array([True, True, False]))
    assert np.allclose(p, [0.25, 0.75, 0.0])
    with pytest.raises(ValueError, match="no applicable play"):
        selection_probabilities(np.ones(2), np.array([False, False]))


def test_draw_frequencies_match_the_probabilities():
    probabilities = np.array([0.1, 0.6, 0.3])
    picks = draw(np.broadcast_to(probabilities, (60_000, 3)), np.random.default_rng(1))
    frequencies = np.bincount(picks, minlength=3) / picks.size
    # 4.5 binomial standard errors at most
    assert np.all(np.abs(frequencies - probabilities) < 4.5 * np.sqrt(0.25 / picks.size))
    again = draw(np.broadcast_to(probabilities, (60_000, 3)), np.random.default_rng(1))
    assert np.array_equal(picks, again)
    assert set(np.unique(draw(np.array([[0.0, 1.0, 0.0]] * 50), np.random.default_rng(2)))) == {1}


@pytest.mark.parametrize("result, factor", [(Result.SUCCEEDED, 4.0), (Result.COMPLETED, 4 / 3),
                                            (Result.ABORTED, 3 / 4), (Result.FAILED, 1 / 4)])
def test_competition_rule_factors(result, factor):
    w = update_weights(np.array([1.0, 1.0]), np.array(0), np.array(0.5), code(result),
                       CompetitionRule())
    # rescaled to a largest weight of 1: compare ratios
    assert w[0] / w[1] == pytest.approx(factor)


def test_normalized_rule_divides_by_the_selection_probability():
    w = np.array([1.0, 3.0])          # Pr(play 0) = 1/4
    up = update_weights(w, np.array(0), np.array(0.25), code(Result.SUCCEEDED), NormalizedRule())
    assert up[0] / up[1] == pytest.approx((2 * 1.0 / 0.25) / 3.0)
    down = update_weights(w, np.array(0), np.array(0.25), code(Result.FAILED), NormalizedRule())
    assert down[0] / down[1] == pytest.approx((1.0 * 0.25 / 2) / 3.0)
    same = update_weights(w, np.array(0), np.array(0.25), code(Result.ABORTED), NormalizedRule())
    assert same[0] / same[1] == pytest.approx(1 / 3)


def test_weights_stay_bounded_however_long_the_streak():
    rule, w = NormalizedRule(), np.ones(3)
    for _ in range(2000):
        p = selection_probabilities(w)
        w = update_weights(w, np.array(0), np.array(p[0]), code(Result.SUCCEEDED), rule)
    assert np.all(np.isfinite(w)) and w.max() == 1.0 and w.min() == pytest.approx(1e-6)
    for _ in range(2000):
        p = selection_probabilities(w)
        w = update_weights(w, np.array(0), np.array(p[0]), code(Result.FAILED), rule)
    assert np.all(np.isfinite(w)) and w.max() == 1.0 and w[0] == pytest.approx(1e-6)
    assert selection_probabilities(w)[0] > 0


def test_batched_update_equals_row_by_row():
    rng = np.random.default_rng(3)
    w = rng.uniform(0.1, 1.0, (5, 4))
    played = rng.integers(0, 4, 5)
    result = rng.integers(0, 4, 5)
    p = selection_probabilities(w)[np.arange(5), played]
    batch = update_weights(w, played, p, result, CompetitionRule())
    for i in range(5):
        row = update_weights(w[i], played[i], p[i], result[i], CompetitionRule())
        assert np.allclose(batch[i], row)


def test_playbook_selects_applicable_plays_and_adapts():
    book = load_playbook(PLAYS)
    assert book.names == ("Naive Offense", "Two Attackers, Corner Dribble 1",
                          "Two Attackers, Pass")
    in_corner = TeamView(np.array([1.3, 1.0]), np.zeros(2), np.zeros((4, 2)),
                         np.zeros((5, 2)), (Possession.OURS,))
    midfield = TeamView(np.array([0.2, 0.0]), np.zeros(2), np.zeros((4, 2)),
                        np.zeros((5, 2)), (Possession.OURS,))
    assert list(book.applicable_mask(in_corner)) == [True, True, True]
    assert list(book.applicable_mask(midfield)) == [True, False, True]
    rng = np.random.default_rng(0)
    picks = {book.select(midfield, rng)[0] for _ in range(200)}
    assert picks == {0, 2}
    index, probability = book.select(midfield, np.random.default_rng(5))
    assert probability == pytest.approx(0.5)
    adapted = book.adapted(index, probability, Result.SUCCEEDED, NormalizedRule())
    assert adapted.probabilities(book.applicable_mask(midfield))[index] == pytest.approx(0.8)
    assert np.all(book.weights == 1.0)  # the original is unchanged


def test_weights_round_trip_atomically(tmp_path):
    folder = tmp_path / "book"
    shutil.copytree(PLAYS, folder)
    book = load_playbook(folder)
    adapted = book.adapted(2, 1 / 3, Result.FAILED, CompetitionRule())
    adapted.save_weights(folder / "weights.json")
    assert sorted(p.name for p in folder.iterdir() if p.name.startswith(".")) == []
    again = load_playbook(folder)
    assert np.allclose(again.weights, adapted.weights)
    assert again.weights[2] == pytest.approx(0.25)


def test_bad_playbooks_and_weight_files_are_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="no .play files"):
        load_playbook(tmp_path)
    folder = tmp_path / "book"
    shutil.copytree(PLAYS, folder)
    (folder / "weights.json").write_text(json.dumps(
        {"format": "keepout.playbook-weights", "weights": {"Nobody": 2.0}}))
    with pytest.raises(ValueError, match="plays not in the playbook: \\['Nobody'\\]"):
        load_playbook(folder)
    (folder / "weights.json").write_text(json.dumps(
        {"format": "keepout.playbook-weights", "weights": {"Naive Offense": -1}}))
    with pytest.raises(ValueError, match="finite and > 0"):
        load_playbook(folder)
    (folder / "weights.json").write_text("{")
    with pytest.raises(ValueError, match="cannot read playbook weights"):
        load_playbook(folder)
    (folder / "weights.json").unlink()
    shutil.copy(folder / "naive_offense.play", folder / "copy.play")
    with pytest.raises(ValueError, match="more than once"):
        load_playbook(folder)
    (folder / "copy.play").write_text("PLAY X\nAPPLICABLE offense\nROLE 1\n  kick\n  none\n")
    with pytest.raises(ValueError, match="copy.play:4: unknown tactic 'kick'"):
        load_playbook(folder)
    with pytest.raises(ValueError, match="factors must be finite"):
        CompetitionRule(failed=0.0)
    with pytest.raises(ValueError, match="min_weight"):
        Playbook(load_playbook(PLAYS).plays, np.ones(3), min_weight=0.0)
