"""scripts/keepout_challenger_convergence.py: bad sizes are refused before anything trains,
and a run prints one value per challenger size, the same for the same seed."""

from __future__ import annotations

import pytest
from script_kit import load_script

convergence = load_script("keepout_challenger_convergence")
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


def _values(out: str) -> dict[str, str]:
    """Each printed value by its challenger and size, without the elapsed seconds."""
    return dict(line.rsplit(" (", 1)[0].rsplit(": ", 1) for line in out.splitlines()
                if "challenger" in line)


def test_a_work_dir_resumes_and_extends_to_the_values_of_one_uninterrupted_run(
        tmp_path, capsys):
    """Measured at 2 and 3 trials and then extended to 5 in the same --work-dir, the
    GraWoLF challenger trains on from its checkpoint, reprints the kept values, and ends
    with what one run to 2, 3 and 5 gives."""
    work = ["--work-dir", str(tmp_path / "work")]
    convergence.main([*TINY, "--grawolf-trials", "2", "3", *work])
    first = _values(capsys.readouterr().out)
    convergence.main([*TINY, "--grawolf-trials", "2", "3", "5", *work])
    out = capsys.readouterr().out
    assert out.count("(kept)") == 3  # the self-play run and the values at 2 and 3
    assert "attacker: GraWoLF challenger 5 trials" in out
    assert '"trials_done": 5' in (tmp_path / "work" / "grawolf-attacker" / "checkpoint"
                                  / "state.json").read_text()
    extended = _values(out)
    convergence.main([*TINY, "--grawolf-trials", "2", "3", "5"])
    alone = _values(capsys.readouterr().out)
    assert extended == alone and {k: alone[k] for k in first} == first


def test_a_work_dir_of_other_settings_or_a_size_already_passed_is_refused(tmp_path, capsys):
    work = tmp_path / "work"
    convergence.main([*TINY, "--grawolf-trials", "3", "--work-dir", str(work)])
    capsys.readouterr()
    kept = {p: p.read_bytes() for p in work.rglob("*") if p.is_file()}
    with pytest.raises(SystemExit, match="was made with"):
        convergence.main([*TINY, "--grawolf-trials", "3", "--seed", "1", "--work-dir",
                          str(work)])
    with pytest.raises(SystemExit, match=r"has trained 3 trials and was not measured at \[2\]"):
        convergence.main([*TINY, "--grawolf-trials", "2", "3", "--work-dir", str(work)])
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(SystemExit, match="no settings.json"):
        convergence.main([*TINY, "--work-dir", str(tmp_path / "other")])
    assert "self-play" not in capsys.readouterr().out
    assert {p: p.read_bytes() for p in work.rglob("*") if p.is_file()} == kept


def test_a_moved_busy_or_malformed_work_dir_is_refused_in_one_line(tmp_path, capsys):
    import json
    import shutil

    from keepout.lock import FolderLock

    work = tmp_path / "work"
    convergence.main([*TINY, "--grawolf-trials", "2", "--work-dir", str(work)])
    capsys.readouterr()
    with FolderLock(work), pytest.raises(SystemExit, match="in use by another"):
        convergence.main([*TINY, "--grawolf-trials", "2", "--work-dir", str(work)])
    moved = tmp_path / "moved"
    shutil.move(work, moved)
    with pytest.raises(SystemExit, match="was the folder moved"):
        convergence.main([*TINY, "--grawolf-trials", "2", "3", "--work-dir", str(moved)])
    (moved / "values.json").write_text(json.dumps({"attacker": {"grawolf": {"2": "high"}}}))
    with pytest.raises(SystemExit, match="unreadable.*not side -> kind"):
        convergence.main([*TINY, "--grawolf-trials", "2", "--work-dir", str(moved)])
    assert "self-play" not in capsys.readouterr().out


def test_kept_ppo_values_are_reprinted_not_retrained(tmp_path, capsys):
    pytest.importorskip("torch")
    work = ["--work-dir", str(tmp_path / "work")]
    tiny = [*TINY[:-1], "--grawolf-trials", "--deep-steps", "64"]
    convergence.main([*tiny, *work])
    first = _values(capsys.readouterr().out)
    convergence.main([*tiny, *work])
    out = capsys.readouterr().out
    assert "attacker: PPO challenger 64 decisions: " in out
    assert out.count("(kept)") == 2  # the self-play run and the PPO value
    assert _values(out) == first
