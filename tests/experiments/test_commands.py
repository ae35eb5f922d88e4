"""The experiment and challenge commands end to end at smoke sizes (Ray local, 2 CPUs)."""

import csv

import pytest

from keepout.cli import main


def _rows(path):
    with path.open() as handle:
        return list(csv.DictReader(handle))


# goofspiel's smoke sweep takes ~45 s on 2 cores; the default run keeps keepout's, which
# exercises the same table, figures and report
@pytest.mark.parametrize("game", [pytest.param("goofspiel", marks=pytest.mark.expensive),
                                  "keepout"])
def test_experiments_write_table_figures_and_report(tmp_path, ray_local, game, capsys):
    out = tmp_path / game
    for experiment in ("challengers", "improvement", "learning-curve"):
        code = main(["experiment", experiment, "--game", game, "--preset", "smoke",
                     "--out", str(out), "--num-cpus", "2", "--quiet"])
        assert code == 0
        folder = out / experiment
        assert _rows(folder / "results.csv")
        assert list(folder.glob("*.png"))
        report = (folder / "report.md").read_text()
        assert "## Claims" in report and "| **" not in report.split("## Figures")[1]
        assert "| quantity | thesis | ours |" in report  # the thesis's numbers beside ours
        assert (folder / "config.json").is_file()
    if game == "keepout":  # the three experiments share the self-play runs
        assert len(list((out / "runs").glob("selfplay-*"))) == 4
        assert "| 92% |" in (out / "challengers" / "report.md").read_text()
        assert (out / "challengers" / "winning_rate.png").is_file()
    assert "verdict" in capsys.readouterr().out


def test_config_file_and_set_override(tmp_path, ray_local):
    config = tmp_path / "sizes.toml"
    config.write_text('sizes = [4]\nruns = 2\ntrain_games = 40\nsnapshot_every = 20\n'
                      'challenger_games = 20\neval_games = 10\ncurve_size = 4\n'
                      'curve_every = 20\ncurve_eval_games = 10\nalgorithms = ["wolf"]\n')
    out = tmp_path / "out"
    assert main(["experiment", "improvement", "--game", "goofspiel", "--config", str(config),
                 "--set", "eval_games=12", "--out", str(out), "--quiet"]) == 0
    rows = _rows(out / "improvement" / "results.csv")
    assert {r["n_games"] for r in rows} == {"12"}
    assert '"eval_games": 12' in (out / "improvement" / "config.json").read_text()


def test_challenge_saves_challenger_beside_policy(tmp_path, capsys):
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(trials=4, checkpoint_every=2), tmp_path / "run").train()
    policy = summary.policies["defender"]
    assert main(["challenge", str(policy), "--side", "defender", "--trials", "4",
                 "--eval-trials", "4", "--quiet"]) == 0
    assert "worst-case value" in capsys.readouterr().out
    assert (policy.parent / "defender-challenger" / "attacker.npz").is_file()
