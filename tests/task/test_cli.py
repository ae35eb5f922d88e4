"""``keepout train`` and ``keepout eval`` end to end."""

from keepout.cli import main
from keepout.cli.train import next_free_folder


def test_train_prints_result_and_where_everything_is(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--trials", "3", "--out", str(out), "--record", "1", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "attacker success:" in text
    for name in ("trials.jsonl", "checkpoint", "attacker.npz", "defender.npz", "final.rrd"):
        assert str(out / name) in text
        assert (out / name).exists()
    assert main(["eval", "--attacker", str(out / "attacker.npz"), "--defender", "midpoint",
                 "--trials", "3", "--quiet"]) == 0
    assert "attacker expected discounted reward:" in capsys.readouterr().out
    assert main(["train", "--trials", "3", "--out", str(out)]) == 2
    assert "already holds a run" in capsys.readouterr().err


def test_default_output_folders_do_not_collide(tmp_path):
    base = tmp_path / "keepout"
    assert next_free_folder(str(base)) == str(base)
    base.mkdir()
    assert next_free_folder(str(base)) == f"{base}-2"
