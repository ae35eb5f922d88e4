"""``keepout soccer record`` (issue 21, item 6): one play-evaluation trial written to .rrd,
read back: each robot's role and tactic, the plays' names and results, the trial's outcome."""

from __future__ import annotations

import pyarrow as pa
import pytest
from rerun.chunk import RrdReader

from keepout.cli import main


def _texts(path) -> dict[str, list[str]]:
    """Every text an entity logged (TextDocument or TextLog), by entity."""
    texts: dict[str, list[str]] = {}
    for chunk in RrdReader(path).stream():
        table = pa.Table.from_batches([chunk.to_record_batch()])
        for column in table.column_names:
            if column.endswith(":text"):
                for cell in table.column(column).to_pylist():
                    texts.setdefault(chunk.entity_path.lstrip("/"), []).extend(
                        cell if isinstance(cell, list) else [cell])
    return texts


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rec") / "run"
    code = main(["soccer", "record", "--offence", "Shoot 1", "--defence", "brick",
                 "--time-limit", "3", "--out", str(folder)])
    return code, folder / "recording.rrd"


def test_the_trial_is_written_with_every_robots_role_and_tactic(recorded, capsys):
    code, out = recorded
    assert code == 0 and out.stat().st_size > 10_000
    texts = _texts(out)
    for robot in ("home0", "home1", "away0"):
        assert f"roles/{robot}" in texts, sorted(texts)
    home_roles = texts["roles/home0"] + texts["roles/home1"]
    assert any(t.startswith("role 1: shoot") for t in home_roles)
    assert any(t.startswith("role 2: position_for_rebound") for t in home_roles)
    assert any(t.startswith("role 1: stop") for t in texts["roles/away0"])


def test_the_plays_names_results_and_the_trials_outcome_are_recorded(recorded):
    _, out = recorded
    texts = _texts(out)
    assert any(t.startswith("Shoot 1: step") for t in texts["plays/home"])
    assert any(t.startswith("brick: step") for t in texts["plays/away"])
    results = texts["plays/home/results"]  # the shot from the kick-off completes the play
    assert results and all(t.startswith("Shoot 1: ") for t in results)
    assert any("completed" in t or "succeeded" in t for t in results)
    (outcome,) = texts["trial/result"]
    assert outcome.startswith("Shoot 1 v brick: ") and outcome.endswith(("success", "failure"))


def test_record_refuses_bad_input_before_writing(tmp_path, capsys):
    out = tmp_path / "x.rrd"
    assert main(["soccer", "record", "--offence", "Shoot 9", "--file", str(out)]) == 2
    assert "no play 'Shoot 9'" in capsys.readouterr().err and not out.exists()
    folder = tmp_path / "run"
    assert main(["soccer", "record", "--offence", "Shoot 9", "--out", str(folder)]) == 2
    assert not folder.exists()
    assert main(["soccer", "record", "--file", str(tmp_path / "x.txt")]) == 2
    assert ".rrd" in capsys.readouterr().err
    (tmp_path / "a_file").write_text("")
    assert main(["soccer", "record", "--out", str(tmp_path / "a_file")]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_record_writes_to_the_file_given(tmp_path, capsys):
    out = tmp_path / "trial.rrd"
    assert main(["soccer", "record", "--defence", "brick", "--time-limit", "0.5",
                 "--file", str(out), "--quiet"]) == 0
    assert out.stat().st_size > 1000 and f"wrote {out}" in capsys.readouterr().out
