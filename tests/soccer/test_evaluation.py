"""The play evaluation of §7.3.2: the Table 7.7 plays, the harness, the table and the claims.

No match exists yet, so the harness runs here on trial functions that draw from a table
(the stand-in of Table 7.8, and a double defined below); the claim logic is checked on
synthetic tables and on the thesis's Table 7.8. Nothing here is a measured result.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from keepout.cli import main
from keepout.soccer.adaptation import THESIS_TABLE_7_8, SuccessTable, load_table
from keepout.soccer.evaluation import (
    DEFENCES,
    MATCH_TRIAL,
    OFFENSIVE_PLAYS,
    STAND_IN_TRIAL,
    EvaluationConfig,
    MeasuredTable,
    best_response_mix,
    check_claims,
    evaluation_plays,
    evaluation_tasks,
    greater_p_value,
    render_table,
    resolve_trial,
    run_evaluation,
    thesis_counts,
    wilson,
)
from keepout.soccer.play_language import parse_bytes

GOLDEN = Path(__file__).parent / "golden"
SEEN: list[tuple[str, str, float]] = []


def biased_trial(offence, defence, rng, time_limit):
    """A trial double: Shoot plays score 80% against block, the rest 30%; records calls."""
    SEEN.append((offence.name, defence.name, time_limit))
    rate = 0.8 if offence.name.startswith("Shoot") and defence.name == "block" else 0.3
    return rng.random() < rate


BIASED = f"{__name__}:biased_trial"


# --- the plays of Table 7.7 -------------------------------------------------------------

def test_table_7_7_plays_and_defences_parse_and_say_what_they_contain():
    plays, defences = evaluation_plays()
    assert tuple(p.name for p in plays) == THESIS_TABLE_7_8.plays
    assert tuple(d.name for d in defences) == THESIS_TABLE_7_8.defences
    expected = {"Shoot 1": ("aim", "position_for_rebound"), "Shoot 2": ("noaim",
                                                                        "position_for_rebound"),
                "Screen 1": ("aim", "mark"), "Screen 2": ("noaim", "mark")}
    for play in plays:
        mode, second = expected[play.name]
        assert len(play.roles) == 2 and play.timeout == 20.0 and play.done == ()
        (shoot,), (other,) = (role.tactics for role in play.roles)
        assert shoot.tactic == "shoot" and shoot.active and shoot.arg("mode") == mode
        assert other.tactic == second and not other.active
        if second == "mark":     # mark 0 from_shot: opponent role 0 is the ball's nearest
            assert other.arg("opponent") == 0 and other.arg("from") == "from_shot"
            assert [(o.number, o.criterion) for o in play.opponent_roles] == [
                (0, "closest_to_ball")]
        else:
            assert other.arg("region") is None and play.opponent_roles == ()
        assert {lit.predicate for conj in play.applicable for lit in conj} == {
            "our_kickoff", "offense"}
    tactics = {d.name: [(c.tactic, {a.name: a.value for a in c.args})
                        for c in d.roles[0].tactics] for d in defences}
    assert tactics == {"block": [("block", {"min_dist": 0.32, "max_dist": 0.9, "side_pref": 0})],
                       "active_def": [("active_def", {})], "brick": [("stop", {})]}
    assert all(len(d.roles) == 1 for d in defences)


@pytest.mark.parametrize("path", sorted(OFFENSIVE_PLAYS.glob("*.play"))
                         + sorted(DEFENCES.glob("*.play")), ids=lambda p: p.stem)
def test_table_7_7_plays_match_their_golden_files(path):
    # regenerate with `PYTHONPATH=. python scripts/regenerate_play_goldens.py`
    assert parse_bytes(path.read_bytes(), path.name).describe() == (
        GOLDEN / f"{path.stem}.txt").read_text()


# --- intervals, tests, claims -----------------------------------------------------------

def test_wilson_interval_known_values():
    low, high = wilson(np.array([5, 0, 10]), np.array([10, 10, 10]))
    assert low[0] == pytest.approx(0.2366, abs=1e-4) and high[0] == pytest.approx(0.7634,
                                                                                   abs=1e-4)
    assert low[1] == pytest.approx(0.0, abs=1e-12) and high[1] == pytest.approx(0.2775, abs=1e-4)
    assert high[2] == pytest.approx(1.0) and low[2] == pytest.approx(0.7225, abs=1e-4)


def test_two_proportion_test_direction():
    assert greater_p_value(600, 750, 450, 750) < 1e-6
    assert greater_p_value(450, 750, 600, 750) > 0.99
    assert greater_p_value(5, 10, 5, 10) == pytest.approx(0.5)
    assert greater_p_value(0, 10, 0, 10) == 1.0


def test_thesis_table_7_8_satisfies_both_claims():
    check = check_claims(THESIS_TABLE_7_8)
    assert check.best_by_defence == {"block": "Shoot 1", "active_def": "Screen 2",
                                     "brick": "Shoot 1"}
    assert check.no_single_best and check.every_play_a_best_response
    assert check.no_single_best_significant is None and check.bootstrap_support is None
    rates = THESIS_TABLE_7_8.rates
    for p, response in enumerate(check.responses):
        assert response.margin > 0
        mix = np.array(response.mix)
        assert mix.sum() == pytest.approx(1.0) and np.all(mix >= -1e-12)
        values = rates @ mix   # at its mix the play beats every other by the margin
        assert values[p] - np.delete(values, p).max() == pytest.approx(response.margin, abs=1e-9)
    # Shoot 2 is never best against a single defence, only against a mix
    shoot_2 = check.responses[1]
    assert max(shoot_2.mix) < 1 - 1e-6
    counted = check_claims(thesis_counts(), bootstrap=40, seed=1)
    assert counted.no_single_best_significant is True
    assert set(counted.bootstrap_support) == set(THESIS_TABLE_7_8.plays)
    assert counted.bootstrap_support["Shoot 1"] == 1.0


def test_a_dominant_play_and_a_dominated_play_break_the_claims():
    dominant = SuccessTable(("A", "B", "C"), ("x", "y"),
                            np.array([[0.9, 0.8], [0.5, 0.6], [0.4, 0.7]]), "synthetic")
    check = check_claims(dominant)
    assert not check.no_single_best and check.best_by_defence == {"x": "A", "y": "A"}
    assert not check.every_play_a_best_response
    assert check.responses[0].margin > 0
    assert check.responses[1].margin < 0 and check.responses[2].margin < 0
    # B dominated by the average of A and C at every mix: margin exactly computable
    dominated = np.array([[0.8, 0.2], [0.2, 0.8], [0.45, 0.45]])
    mix, margin = best_response_mix(dominated, 2)
    assert margin == pytest.approx(-0.05) and mix == pytest.approx([0.5, 0.5])
    mix, margin = best_response_mix(dominated, 0)
    assert margin == pytest.approx(0.35) and mix == pytest.approx([1.0, 0.0])


def test_significance_needs_enough_trials():
    rates = np.array([[0.6, 0.5], [0.5, 0.6]])
    few = MeasuredTable(("A", "B"), ("x", "y"), rates * 20, np.full((2, 2), 20), "few")
    many = MeasuredTable(("A", "B"), ("x", "y"), rates * 2000, np.full((2, 2), 2000), "many")
    assert check_claims(few).no_single_best and not check_claims(few).no_single_best_significant
    assert check_claims(many).no_single_best_significant
    # B is beaten on x, but A only by a hair on y: A is significantly beaten nowhere
    close = MeasuredTable(("A", "B"), ("x", "y"), np.array([[0.9, 0.59], [0.5, 0.6]]) * 2000,
                          np.full((2, 2), 2000), "close")
    assert check_claims(close).no_single_best
    assert check_claims(close).no_single_best_significant is False


# --- the harness ------------------------------------------------------------------------

def counts(out: Path) -> dict[tuple[str, str], tuple[int, int]]:
    with (out / "pairings.csv").open() as f:
        return {(r["play"], r["defence"]): (int(r["successes"]), int(r["trials"]))
                for r in csv.DictReader(f)}


def test_harness_runs_every_pairing_and_chunking_changes_no_trial(tmp_path):
    SEEN.clear()
    config = EvaluationConfig(trials=24, chunk=7, seed=3, time_limit=12.5, trial=BIASED)
    measured, check, paths = run_evaluation(config, tmp_path / "a", in_process=True,
                                            bootstrap=0)
    assert measured.trials.tolist() == [[24] * 3] * 4
    assert len(SEEN) == 24 * 12 and {t for _, _, t in SEEN} == {12.5}
    assert {(o, d) for o, d, _ in SEEN} == {(p, d) for p in THESIS_TABLE_7_8.plays
                                            for d in THESIS_TABLE_7_8.defences}
    again, _, _ = run_evaluation(EvaluationConfig(trials=24, chunk=24, seed=3, time_limit=12.5,
                                                  trial=BIASED), tmp_path / "b",
                                 in_process=True, bootstrap=0)
    assert np.array_equal(again.successes, measured.successes)
    other, _, _ = run_evaluation(EvaluationConfig(trials=24, chunk=24, seed=4, time_limit=12.5,
                                                  trial=BIASED), tmp_path / "c",
                                 in_process=True, bootstrap=0)
    assert not np.array_equal(other.successes, measured.successes)
    # the table adapt --table reads holds the measured rates in the thesis's layout
    table = load_table(paths["table"])
    assert table.plays == THESIS_TABLE_7_8.plays and table.defences == THESIS_TABLE_7_8.defences
    assert np.allclose(table.rates, measured.rates, atol=1e-6)
    assert "NOT a measurement" not in paths["report"].read_text()
    assert "| Shoot 1 |" in render_table(measured)
    saved = json.loads(paths["json"].read_text())
    assert [(r["play"], r["defence"], r["successes"], r["trials"]) for r in saved["pairings"]] \
        == [(p, d, int(measured.successes[i, j]), 24) for i, p in enumerate(measured.plays)
            for j, d in enumerate(measured.defences)]
    assert saved["claims"]["no_single_best"] == check.no_single_best
    assert saved["thesis_claims"]["every_play_a_best_response"] is True


def test_harness_resumes_only_the_missing_chunks(tmp_path):
    config = EvaluationConfig(trials=10, chunk=5, trial=BIASED)
    first, _, _ = run_evaluation(config, tmp_path, in_process=True, bootstrap=0)
    tasks = evaluation_tasks(config)
    (tmp_path / "runs" / tasks[3].key / "result.json").unlink()
    SEEN.clear()
    again, _, _ = run_evaluation(config, tmp_path, in_process=True, bootstrap=0)
    assert len(SEEN) == 5 and np.array_equal(again.successes, first.successes)
    with pytest.raises(ValueError, match="other settings"):
        run_evaluation(EvaluationConfig(trials=10, chunk=5, seed=1, trial=BIASED), tmp_path,
                       in_process=True, bootstrap=0)


def test_the_stand_in_trial_resamples_table_7_8(tmp_path):
    config = EvaluationConfig(trials=150, chunk=150, trial=STAND_IN_TRIAL)
    measured, _, paths = run_evaluation(config, tmp_path, in_process=True, bootstrap=0)
    low, high = wilson(measured.successes, measured.trials, level=0.9999)
    assert np.all((low <= THESIS_TABLE_7_8.rates) & (THESIS_TABLE_7_8.rates <= high))
    assert "NOT a measurement" in paths["report"].read_text()


def test_a_missing_trial_function_is_a_clear_error_before_any_task(tmp_path):
    if not _importable("keepout.soccer.match"):
        with pytest.raises(ValueError, match="issue 20 provides it"):
            resolve_trial(MATCH_TRIAL)
    with pytest.raises(ValueError, match="'module:function'"):
        resolve_trial("no_colon")
    with pytest.raises(ValueError, match="no trial function 'nothing'"):
        resolve_trial(f"{__name__}:nothing")
    with pytest.raises(ValueError, match="time_limit"):
        EvaluationConfig(time_limit=math.inf)
    with pytest.raises(ValueError, match="at least 1"):
        EvaluationConfig(trials=0)


def _importable(module: str) -> bool:
    import importlib.util

    return importlib.util.find_spec(module) is not None


def test_plays_command_then_adapt_on_its_table(tmp_path, capsys):
    out = tmp_path / "plays"
    assert main(["soccer", "plays", "--trials", "30", "--chunk", "15", "--trial", BIASED,
                 "--in-process", "--bootstrap", "5", "--quiet", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| play | block | active_def | brick |" in text and "thesis Table 7.8:" in text
    assert "claim 'no play is best against every defence'" in text
    assert set(counts(out).values()) <= {(k, 30) for k in range(31)}
    assert main(["soccer", "adapt", "--table", str(out / "table.csv"), "--runs", "50",
                 "--trials", "4", "--no-wolf", "--switch", "", "--out",
                 str(tmp_path / "adapt")]) == 0
    assert f"success table: {out / 'table.csv'}" in capsys.readouterr().out
    assert main(["soccer", "plays", "--trial", "nowhere", "--out", str(tmp_path / "never")]) == 2
    assert "--trial must be 'module:function'" in capsys.readouterr().err
    assert not (tmp_path / "never").exists()
