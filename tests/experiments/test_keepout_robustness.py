"""scripts/keepout_robustness.py's results file: a killed sweep resumes from it with the
values of an uninterrupted one, a file of other sizes or a bad option is refused before
anything is written, and ``--report-only`` prints the table (worst cases and who found
them) from the file alone."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from script_kit import load_script

REPO = Path(__file__).resolve().parents[2]
TINY = ["--train-trials", "2", "--challenger-trials", "2", "--deep-steps", "64",
        "--eval-trials", "2"]


robustness = load_script("keepout_robustness")


def test_a_killed_sweep_resumes_with_the_values_of_an_uninterrupted_one(tmp_path):
    pytest.importorskip("torch")
    pytest.importorskip("stable_baselines3")
    whole = robustness.main(["--runs", "1", *TINY, "--out", str(tmp_path / "whole.json")])
    assert sorted(whole.values[0]) == sorted(robustness.VARIANTS)
    killed = tmp_path / "killed.json"
    env = {**os.environ, "PYTHONPATH": str(REPO), "OMP_NUM_THREADS": "1"}
    process = subprocess.Popen(
        [sys.executable, str(REPO / "scripts" / "keepout_robustness.py"), "--runs", "5",
         *TINY, "--out", str(killed)], cwd=REPO, env=env,
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 300
        while not killed.exists():  # the first finished variant is saved
            assert process.poll() is None, process.stderr.read().decode()
            assert time.monotonic() < deadline
            time.sleep(0.02)
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait()
    partial = robustness.Results.load(killed)
    assert 1 <= sum(map(len, partial.values.values())) < 5 * len(robustness.VARIANTS)
    resumed = robustness.main(["--runs", "1", *TINY, "--out", str(killed)])
    assert resumed.values[0] == whole.values[0]
    # what was saved is skipped (its time is the killed process's), and kept
    for run, by in partial.values.items():
        for name, values in by.items():
            assert resumed.values[run][name] == values
            assert resumed.seconds[run][name] == partial.seconds[run][name]
    assert robustness.Results.load(killed).values == resumed.values


def test_a_file_of_other_sizes_is_refused_naming_the_difference(tmp_path):
    path = tmp_path / "r.json"
    sizes = dict.fromkeys(robustness.SIZES, 2)
    robustness.Results(path, sizes).add(0, "wolf", _values(0.5, 0.4, 0.6, 0.7), 1.0)
    before = path.read_bytes()
    with pytest.raises(SystemExit) as refused:
        robustness.main(["--runs", "1", *TINY[:-1], "3", "--out", str(path)])
    message = str(refused.value)
    assert "\n" not in message and "--eval-trials 2 there, 3 here" in message
    assert "--train-trials" not in message
    assert path.read_bytes() == before


@pytest.mark.parametrize(("options", "says"), [
    (["--runs", "2", "--train-trials", "-1"], "--train-trials must be at least 1, got -1"),
    (["--runs", "2", "--deep-steps", "0"], "--deep-steps must be at least 1, got 0"),
    (["--runs", "3", "--first-run", "3"], "--runs (3) must be greater than --first-run (3)"),
    (["--runs", "0"], "--runs (0) must be greater than --first-run (0)"),
    (["--runs", "2", "--first-run", "-1"], "--first-run must be at least 0, got -1"),
    (["--runs", "1", "--deep-steps", "64", "--deep-checkpoints", "32", "64"],
     "--deep-checkpoints must lie between 1 and the full size 64 (exclusive), got [64]"),
    (["--runs", "1", "--challenger-trials", "8", "--challenger-checkpoints", "0"],
     "--challenger-checkpoints must lie between 1 and the full size 8 (exclusive), got [0]"),
    (["--runs", "1", "--merge", "other.json"], "--merge is for --report-only"),
    (["--runs", "1", "--plot", "figure.svg"], "--plot must name a .png file, got figure.svg"),
])
def test_bad_options_are_one_line_errors_before_anything_is_written(tmp_path, options, says):
    path = tmp_path / "r.json"
    with pytest.raises(SystemExit) as refused:
        robustness.main([*options, "--out", str(path)])
    assert says in str(refused.value) and "\n" not in str(refused.value)
    assert not path.exists()


def test_a_file_that_is_not_a_results_file_is_a_one_line_error(tmp_path):
    path = tmp_path / "r.json"
    path.write_text('{"sizes": {}}')
    with pytest.raises(SystemExit) as refused:
        robustness.main(["--runs", "1", *TINY, "--out", str(path)])
    assert "not a readable results file" in str(refused.value)
    assert path.read_text() == '{"sizes": {}}'


def _values(att_g: float, att_d: float, def_g: float, def_d: float):
    return {"attacker": {"grawolf": att_g, "deep": att_d},
            "defender": {"grawolf": def_g, "deep": def_d}}


def test_report_only_prints_the_complete_runs_worst_cases_and_who_found_them(tmp_path,
                                                                             capsys):
    path = tmp_path / "r.json"
    results = robustness.Results(path, dict.fromkeys(robustness.SIZES, 5))
    rng = np.random.default_rng(3)
    for run in range(3):
        for name in robustness.VARIANTS:
            results.add(run, name, _values(*rng.uniform(0, 1, 4)), 2.0)
    results.add(3, "wolf", _values(0.0, 0.0, 1.0, 1.0), 2.0)  # an unfinished run
    robustness.main(["--report-only", "--out", str(path)])
    out = capsys.readouterr().out
    assert "3 runs (0, 1, 2)" in out
    loaded = robustness.Results.load(path)
    for side, pick in (("attacker", min), ("defender", max)):
        worst = [pick(loaded.values[r]["wolf"][side].values()) for r in range(3)]
        row = next(line for line in out.splitlines()
                   if line.startswith(f"| {side} | worst of the two |"))
        assert row.split(" | ")[2].startswith(f"{np.mean(worst):.3f} ± ")
        found = sum(pick(robustness.KINDS, key=lambda k, r=r, n=n: loaded.values[r][n][side][k])
                    == "deep" for r in range(3) for n in robustness.VARIANTS)
        assert f"{side}: worst case found by grawolf {9 - found}, deep {found};" in out


def test_report_only_needs_an_existing_file(tmp_path):
    with pytest.raises(SystemExit, match="does not exist"):
        robustness.main(["--report-only", "--out", str(tmp_path / "none.json")])


def test_grawolf_checkpoints_are_the_values_of_shorter_challengers(tmp_path):
    """One GraWoLF challenger trained to 6 trials and evaluated at 2 and 4 on the way (its
    run resumed from each checkpoint) gives what challengers trained 2 and 4 trials give."""
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(trials=2, checkpoint_every=2), tmp_path / "self").train()
    policy = summary.policies["attacker"].resolve()
    on_the_way = robustness.grawolf_values(policy, "attacker", [6, 2, 4], 3, 9,
                                           tmp_path / "one")
    assert sorted(on_the_way) == [2, 4, 6]
    for n in (2, 4):
        alone = robustness.grawolf_value(policy, "attacker", n, 3, 9, tmp_path / f"n{n}")
        assert on_the_way[n] == alone


def test_report_only_merges_a_sweep_split_over_files(tmp_path, capsys):
    """Runs split over two files (``--first-run``, ``--variants``) report as one; a file of
    other sizes or a run that differs between them is refused in one line."""
    sizes = {**dict.fromkeys(robustness.SIZES, 5), "deep_checkpoints": [2]}
    first, second = tmp_path / "a.json", tmp_path / "b.json"
    a, b = robustness.Results(first, sizes), robustness.Results(second, sizes)
    rng = np.random.default_rng(4)
    for run in range(2):
        for name in robustness.VARIANTS:
            values = _values(*rng.uniform(0, 1, 4))
            for side in robustness.SIDES:
                values[side]["at"] = {"grawolf": {"5": values[side]["grawolf"]},
                                      "deep": {"2": 0.5, "5": values[side]["deep"]}}
            (a if (run, name) < (1, "slow") else b).add(run, name, values, 1.0)
    robustness.main(["--report-only", "--out", str(first)])
    assert "only 1 complete run" in capsys.readouterr().out
    figure = tmp_path / "convergence.png"
    merged = robustness.main(["--report-only", "--out", str(first), "--merge", str(second),
                              "--plot", str(figure)])
    out = capsys.readouterr().out
    assert merged.complete_runs() == [0, 1] and "2 runs (0, 1)" in out
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| defender | deep | 2 | 0.500 ± 0.000 |" in out  # the checkpoint rows
    other = tmp_path / "c.json"
    robustness.Results(other, dict.fromkeys(robustness.SIZES, 5)).add(
        0, "wolf", _values(0, 0, 0, 0), 1.0)
    with pytest.raises(SystemExit, match="other sizes than .* \\(deep_checkpoints\\)"):
        robustness.main(["--report-only", "--out", str(first), "--merge", str(other)])
    clash = tmp_path / "d.json"
    robustness.Results(clash, sizes).add(0, "wolf", _values(0, 0, 0, 0), 1.0)
    with pytest.raises(SystemExit, match="run 0, wolf differs between"):
        robustness.main(["--report-only", "--out", str(first), "--merge", str(clash)])
