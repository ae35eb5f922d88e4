"""scripts/goofspiel_robustness.py's results file: a sweep stopped after some runs and
started again goes on to the values of an uninterrupted one, and a file of other settings
or no results file at all is refused in one line before anything is written."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
TINY = ["--cards", "3", "--train-games", "150", "--thesis-games", "100", "--full-games",
        "100", "--skip-random"]


def _sweep(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(REPO / "scripts" / "goofspiel_robustness.py"),
                           *TINY, *args], capture_output=True, text=True, cwd=REPO,
                          env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"})


def test_a_resumed_sweep_ends_with_the_values_of_an_uninterrupted_one(tmp_path):
    stopped, whole = tmp_path / "stopped.json", tmp_path / "whole.json"
    assert _sweep("--runs", "1", "--out", str(stopped)).returncode == 0
    assert json.loads(stopped.read_text())["runs"] == 1
    resumed = _sweep("--runs", "2", "--out", str(stopped))
    assert resumed.returncode == 0, resumed.stderr
    assert "resuming" in resumed.stdout and "run 0," not in resumed.stdout
    assert _sweep("--runs", "2", "--out", str(whole)).returncode == 0
    assert json.loads(stopped.read_text()) == json.loads(whole.read_text())
    values = json.loads(whole.read_text())["values"]
    assert set(values) == {"thesis challenger", "full-strength challenger",
                           "exact best response"}
    exact, thesis = values["exact best response"], values["thesis challenger"]
    for name in ("wolf", "fast", "slow"):
        assert len(exact[name]) == 2
        # the exact best response is the worst case: no learned challenger goes below it
        assert all(e <= t + 1e-12 for e, t in zip(exact[name], thesis[name], strict=True))
    assert "worst case found by exact best response 2" in resumed.stdout


def test_a_file_of_other_settings_or_no_results_file_is_refused(tmp_path):
    out = tmp_path / "sweep.json"
    assert _sweep("--runs", "1", "--out", str(out)).returncode == 0
    before = out.read_text()
    other = _sweep("--runs", "2", "--train-games", "151", "--out", str(out))
    assert other.returncode != 0 and other.stdout == ""
    assert other.stderr.strip().splitlines() == [
        f"--out {out} holds a sweep of other settings (train_games)"]
    assert out.read_text() == before
    junk = tmp_path / "junk.json"
    junk.write_text("[1, 2]")
    refused = _sweep("--runs", "1", "--out", str(junk))
    assert refused.returncode != 0 and "not a results file" in refused.stderr
    assert junk.read_text() == "[1, 2]"
