"""``keepout soccer show`` and ``keepout soccer adapt`` end to end (smoke sizes)."""

from __future__ import annotations

from pathlib import Path

from keepout.cli import main

PLAYS = Path(__file__).parents[2] / "keepout" / "soccer" / "plays"


def test_show_prints_the_parsed_play(capsys):
    assert main(["soccer", "show", str(PLAYS / "two_attackers_pass.play")]) == 0
    text = capsys.readouterr().out
    assert "play 'Two Attackers, Pass'" in text
    assert "opponent role 0: closest_to_ball" in text
    assert "min_dist=0.32 m, max_dist=0.9 m, side_pref=-1" in text
    assert "position_for_pass {R {1000 0} {700 0} 500}" in text


def test_show_reports_a_malformed_play_in_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.play"
    bad.write_text("PLAY Bad\nAPPLICABLE offense\nROLE 1\n  shoot Z\n  none\n")
    assert main(["soccer", "show", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"keepout soccer: error: {bad}:4: expected shoot's <mode>")
    assert "\n" not in err


def test_adapt_writes_the_figure_and_the_curves(tmp_path, capsys):
    out = tmp_path / "adapt"
    assert main(["soccer", "adapt", "--runs", "200", "--trials", "12", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "normalized v. block" in text and "WoLF-PHC v. block->active_def" in text
    assert "best play 0.7230" in text and "t=10:" in text
    assert (out / "adaptation.png").read_bytes()[:4] == b"\x89PNG"
    rows = (out / "adaptation.csv").read_text().splitlines()
    assert len(rows) == 1 + 3 * 3 * 12


def test_adapt_with_a_measured_table_and_bad_input(tmp_path, capsys):
    table = tmp_path / "t.csv"
    table.write_text("play,block,active_def\nA,0.6,0.2\nB,0.3,0.5\n")
    out = tmp_path / "adapt"
    assert main(["soccer", "adapt", "--table", str(table), "--runs", "50", "--trials", "4",
                 "--no-wolf", "--switch", "", "--out", str(out)]) == 0
    assert "best play 0.6000" in capsys.readouterr().out
    assert main(["soccer", "adapt", "--table", str(table), "--defences", "brick",
                 "--out", str(tmp_path / "never")]) == 2
    assert "no defence 'brick'" in capsys.readouterr().err
    assert not (tmp_path / "never").exists()
