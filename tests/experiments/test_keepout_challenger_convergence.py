"""scripts/keepout_challenger_convergence.py: bad sizes are refused before anything trains,
and a run prints one value per challenger size, the same for the same seed."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _script():
    sys.path.insert(0, str(REPO / "scripts"))
    spec = importlib.util.spec_from_file_location(
        "keepout_challenger_convergence", REPO / "scripts" / "keepout_challenger_convergence.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


convergence = _script()
TINY = ["--side", "attacker", "--train-trials", "2", "--eval-trials", "2", "--deep-steps"]


@pytest.mark.parametrize("bad", [["--deep-steps", "0"], ["--grawolf-trials", "5", "-1"],
                                 ["--train-trials", "0"]])
def test_bad_sizes_are_refused_in_one_line_before_anything_trains(bad, capsys):
    with pytest.raises(SystemExit, match="must be at least 1"):
        convergence.main(bad)
    assert "self-play" not in capsys.readouterr().out


def test_one_value_per_size_in_ascending_order_and_the_same_for_the_same_seed(capsys):
    convergence.main([*TINY, "--grawolf-trials", "3", "2"])
    first = capsys.readouterr().out.splitlines()
    lines = [line for line in first if "GraWoLF challenger" in line]
    assert [line.split(" trials")[0].split()[-1] for line in lines] == ["2", "3"]
    convergence.main([*TINY, "--grawolf-trials", "2", "3"])
    again = [line for line in capsys.readouterr().out.splitlines() if "GraWoLF" in line]
    strip = [line.rsplit(" (", 1)[0] for line in lines]  # without the elapsed seconds
    assert [line.rsplit(" (", 1)[0] for line in again] == strip
