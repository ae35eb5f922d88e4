"""Reduced matrix-game validations (Figures 4.3, 4.4, 4.7): the thesis's directions hold."""

from __future__ import annotations

from keepout.learning.phc import PHCVariant
from keepout.learning.validation import format_table, matrix_distance, validate_matrix


def test_wolf_phc_spirals_in_where_phc_circles():
    for game in ("matching-pennies", "rps"):
        wolf = matrix_distance(game, PHCVariant.WOLF, 50_000, seed=0)
        phc = matrix_distance(game, PHCVariant.PHC, 50_000, seed=0)
        assert wolf < 0.5 * phc, (game, wolf, phc)
        assert phc > 0.05  # PHC is really away from the equilibrium


def test_three_player_pennies_needs_a_learning_rate_ratio_of_three():
    three = matrix_distance("three-pennies", PHCVariant.WOLF, 120_000, seed=1, ratio=3.0)
    two = matrix_distance("three-pennies", PHCVariant.WOLF, 120_000, seed=1, ratio=2.0)
    assert three < 0.1 < 0.3 < two


def test_validation_rows_and_table():
    rows = validate_matrix(steps=4_000, three_player_steps=4_000, seeds=(0,))
    assert len(rows) == 3
    table = format_table(rows)
    assert "rps" in table and "Fig 4.7" in table
