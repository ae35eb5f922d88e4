"""``keepout games restricted``: exact equilibria printed, a short run, clear errors."""

from __future__ import annotations

from keepout.cli import main


def test_rps_paper_half_prints_the_restricted_equilibrium_and_values(capsys, tmp_path):
    figure = tmp_path / "rps.png"
    assert main(["games", "restricted", "--game", "rps", "--steps", "1000",
                 "--figure", str(figure)]) == 0
    out = capsys.readouterr().out
    assert "player 1: (1/3, 1/2, 1/6)" in out and "player 2: (0, 1/3, 2/3)" in out
    assert "weights (2/3, 1/3)" in out
    assert "value to player 2: 1/6 (unrestricted game: 0)" in out
    assert "Theorem 3" in out and "after 1000 steps" in out
    assert figure.stat().st_size > 1000


def test_blotto_reports_the_column_segment_and_fact_1_reports_none(capsys):
    assert main(["games", "restricted", "--game", "blotto", "--restriction", "none",
                 "--steps", "0"]) == 0
    out = capsys.readouterr().out
    assert "the segment (1/30, 8/15, 16/45, 7/90) .. (7/90, 16/45, 8/15, 1/30)" in out
    assert main(["games", "restricted", "--game", "blotto", "--steps", "0"]) == 0
    assert "value to player 2: 0 (unrestricted game: -14/9)" in capsys.readouterr().out
    assert main(["games", "restricted", "--game", "rps", "--restriction",
                 "deterministic"]) == 0
    assert "among the 9 joint basis policies: none" in capsys.readouterr().out


def test_bad_restrictions_fail_with_one_line(capsys, tmp_path):
    figure = tmp_path / "never.png"
    assert main(["games", "restricted", "--game", "rps", "--restriction", "bogus",
                 "--figure", str(figure)]) == 2
    assert "no restriction 'bogus' for rps" in capsys.readouterr().err
    assert main(["games", "restricted", "--game", "rps", "--basis", "1/2,1/3,0",
                 "--figure", str(figure)]) == 2
    assert "sums to 0.833333, not 1" in capsys.readouterr().err
    assert main(["games", "restricted", "--game", "blotto", "--basis", "1,0,0"]) == 2
    assert "need 5 entries for player 1" in capsys.readouterr().err
    assert not figure.exists()


def test_validation_rows_for_chapter_5_agree_exactly():
    from keepout.learning.validation import format_table, validate_restricted

    rows = validate_restricted(rps_steps=0, blotto_steps=0)
    assert len(rows) == 4 and all(r.agrees for r in rows), format_table(rows)
    assert rows[0].ours == "1/6 / 0" and rows[3].ours == "0 / 0 / −14/9"
