"""Reduced matrix-game validations (Figures 4.3, 4.4, 4.7): the thesis's directions hold,
and the validation rows say so (their verdicts, not only their names)."""

from __future__ import annotations

import pytest

from keepout.learning.phc import PHCVariant
from keepout.learning.validation import format_table, matrix_distance, validate_matrix


def numbers(row) -> list[float]:
    return [float(x) for x in row.ours.split(" / ")]


@pytest.mark.parametrize("game", ["matching-pennies", "rps"])
def test_wolf_phc_spirals_in_where_phc_keeps_circling(game):
    """Figures 4.3 and 4.4 at 50,000 steps: WoLF-PHC ends within half PHC's distance of the
    equilibrium, and PHC stays away from it (the whole table, three-player pennies too, is
    the expensive test below)."""
    wolf = matrix_distance(game, PHCVariant.WOLF, 50_000, 0)
    phc = matrix_distance(game, PHCVariant.PHC, 50_000, 0)
    assert wolf < 0.5 * phc and phc > 0.05, (wolf, phc)


@pytest.mark.expensive
def test_matrix_rows_find_what_the_thesis_found():
    """At 50,000 steps (120,000 for three players) WoLF-PHC is within half PHC's distance
    of the equilibrium in matching pennies and rock-paper-scissors, PHC stays away, and
    three-player pennies converges with delta_l/delta_w = 3 but not 2: each row's verdict
    is "match", and agrees with its own numbers."""
    rows = validate_matrix(steps=50_000, three_player_steps=120_000, seeds=(0,))
    assert [r.experiment for r in rows] == ["matching-pennies, self-play", "rps, self-play",
                                            "three-player pennies, WoLF-PHC"]
    for row in rows[:2]:
        wolf, phc = numbers(row)
        assert wolf < 0.5 * phc and phc > 0.05, row
        assert row.agrees
    two, three = numbers(rows[2])
    assert three < 0.1 < 0.3 < two, rows[2]
    assert rows[2].agrees
    table = format_table(rows)
    assert "DIFFERS" not in table and "Fig 4.7" in table
