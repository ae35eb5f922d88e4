"""``keepout train`` and ``keepout eval`` end to end."""

import json
import re

from keepout.cli import main
from keepout.cli.train import next_free_folder

#: The one success line train, eval and challenge print.
SUCCESS = re.compile(r"^attacker success rate: (\d+\.\d)% \[(\d+\.\d)%, (\d+\.\d)%\] "
                     r"\(95% Wilson interval; (\d+) of (\d+) trials\)$", re.MULTILINE)


def success_of(text):
    """(rate %, low %, high %, scored, trials) of the success line, which must be there."""
    match = SUCCESS.search(text)
    assert match, text
    rate, low, high = (float(v) for v in match.groups()[:3])
    scored, trials = (int(v) for v in match.groups()[3:])
    assert 0 <= low <= rate <= high <= 100 and rate == round(100 * scored / trials, 1)
    return scored, trials


def test_train_prints_result_and_where_everything_is(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--trials", "3", "--out", str(out), "--record", "1", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert success_of(text)[1] == 3
    for name in ("trials.jsonl", "checkpoint", "attacker.npz", "defender.npz", "final.rrd"):
        assert str(out / name) in text
        assert (out / name).exists()
    assert main(["eval", "--attacker", str(out / "attacker.npz"), "--defender", "midpoint",
                 "--trials", "3", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "attacker expected discounted reward:" in text and success_of(text)[1] == 3
    assert main(["eval", "--attacker", str(out / "attacker.npz"), "--defender", "midpoint",
                 "--trials", "3", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)  # one JSON object, nothing else
    assert result["success"]["trials"] == 3 and result["command"] == "eval"
    assert 0 <= result["success"]["low"] <= result["success"]["rate"] <= 1
    assert main(["train", "--trials", "3", "--out", str(out)]) == 2
    assert "already holds a run" in capsys.readouterr().err


def test_default_output_folders_do_not_collide(tmp_path):
    base = tmp_path / "keepout"
    assert next_free_folder(str(base)) == str(base)
    base.mkdir()
    assert next_free_folder(str(base)) == f"{base}-2"
