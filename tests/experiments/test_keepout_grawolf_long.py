"""scripts/keepout_grawolf_long.py: the convergence logs read back, a disagreement between
logs or with the sweep refused, and the mean move over the policies measured at both."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_kit import load_script

long = load_script("keepout_grawolf_long")


def _log(path: Path, variant: str, seed: int, lines: dict[tuple[str, int], float],
         header: str = "") -> Path:
    text = [f"{variant} self-play 2000 trials, seed {seed}{header} (40 s)"]
    text += [f"{side}: GraWoLF challenger {n} trials: {v:+.4f} (9 s)"
             for (side, n), v in lines.items()]
    text.append("attacker: PPO challenger 4096 decisions: +0.0100 (9 s)")  # not GraWoLF
    path.write_text("\n".join(text) + "\n")
    return path


def test_logs_merge_by_policy_and_a_disagreement_is_refused(tmp_path):
    a = _log(tmp_path / "a.log", "wolf", 0, {("attacker", 100): 0.3, ("defender", 100): 0.5})
    b = _log(tmp_path / "b.log", "wolf", 0, {("attacker", 100): 0.3, ("attacker", 200): 0.2})
    values = long.read_logs([a, b], 2000, 200)
    assert values == {("wolf", 0, "attacker"): {100: 0.3, 200: 0.2},
                      ("wolf", 0, "defender"): {100: 0.5}}
    c = _log(tmp_path / "c.log", "wolf", 0, {("attacker", 200): 0.25})
    with pytest.raises(SystemExit, match="another log has"):
        long.read_logs([a, b, c], 2000, 200)
    (tmp_path / "junk.log").write_text("not a log\n")
    with pytest.raises(SystemExit, match="no self-play line"):
        long.read_logs([tmp_path / "junk.log"], 2000, 200)
    with pytest.raises(SystemExit, match="evaluation 50, the sweep 2000 and 200"):
        long.read_logs([_log(tmp_path / "d.log", "wolf", 0, {}, ", evaluation 50 trials")],
                       2000, 200)
    both = tmp_path / "both.log"
    both.write_text(a.read_text() + _log(tmp_path / "e.log", "fast", 0, {}).read_text())
    with pytest.raises(SystemExit, match="more than one self-play run"):
        long.read_logs([both], 2000, 200)


def test_the_mean_move_is_over_the_policies_measured_at_both_sizes(tmp_path, capsys):
    logs = [_log(tmp_path / f"{v}.log", v, 0, {("defender", 100): base,
                                                ("defender", 200): base + step,
                                                ("attacker", 100): 0.3,
                                                ("attacker", 200): 0.3 - step})
            for v, base, step in (("wolf", 0.4, 0.1), ("fast", 0.5, -0.02),
                                  ("slow", 0.6, -0.15))]
    logs.append(_log(tmp_path / "x.log", "wolf", 1, {("defender", 200): 0.9}))
    long.moves(long.read_logs(logs, 2000, 200), [100, 200])
    rows = [line for line in capsys.readouterr().out.splitlines() if "100 → 200" in line]
    # an attacker's value falling is a stronger challenger: its largest gain is +0.100 too,
    # while the largest move either way is Slow's 0.15 (toward a weaker challenger)
    assert rows == ["| attacker | 100 → 200 | 3 | +0.023 ± 0.311 | 0.78 | +0.100 | 0.150 |",
                    "| defender | 100 → 200 | 3 | -0.023 ± 0.311 | 0.78 | +0.100 | 0.150 |"]


def test_a_log_that_disagrees_with_the_sweep_is_refused():
    sweep = long.merge(long.Results.load(long.RESULTS / "A.json"),
                       sorted(long.RESULTS.glob("[B-Z].json")))
    swept = sweep.values[0]["wolf"]["attacker"]["at"]["grawolf"]
    size, value = next(iter(swept.items()))
    values = {("wolf", 0, "attacker"): {int(size): round(value, 4)}}
    assert long.check_against(values, sweep) == 1
    values[("wolf", 0, "attacker")][int(size)] += 0.0001
    with pytest.raises(SystemExit, match="in the logs"):
        long.check_against(values, sweep)


def test_the_committed_logs_agree_with_the_committed_sweep(capsys):
    long.main([])
    out = capsys.readouterr().out
    compared = int(out.split(" values the sweep measured too")[0].rsplit(" ", 1)[1])
    assert compared >= 14
    runs = out.split("Figure 6.8 with the GraWoLF challenger at 48,000 trials")[1]
    assert int(runs.split(" runs (")[0].rsplit(" ", 1)[1]) >= 2
    assert any(line.startswith("| defender | GraWoLF 48,000 |") for line in out.splitlines())
