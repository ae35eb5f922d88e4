"""Colonel Blotto's column player has a segment of equilibria: distance is to the set."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np

from keepout.learning.games.matrix import GAMES, distance_from_equilibrium

ROW = np.array([4, 0, 1, 0, 4]) / 9
END_A = np.array([float(x) for x in (F(1, 30), F(8, 15), F(16, 45), F(7, 90))])
END_B = END_A[::-1]


def _record(*columns: np.ndarray) -> np.ndarray:
    record = np.full((len(columns), 2, 5), np.nan)
    for k, column in enumerate(columns):
        record[k, 0] = ROW
        record[k, 1, :4] = column
    return record


def test_every_point_of_the_column_segment_is_at_distance_zero():
    blotto = GAMES["blotto"]
    inside = [END_A, END_B, 0.3 * END_A + 0.7 * END_B]
    assert np.allclose(distance_from_equilibrium(blotto, _record(*inside)), 0.0, atol=1e-12)
    # Beyond an end of the segment, the distance is to that end, not to the midpoint.
    beyond = END_A + 0.5 * (END_A - END_B)
    d = distance_from_equilibrium(blotto, _record(beyond))[0]
    assert np.isclose(d, np.linalg.norm(beyond - END_A))
    off = END_A + np.array([0.1, -0.1, 0.0, 0.0])  # off the segment, still a distribution
    assert distance_from_equilibrium(blotto, _record(off))[0] > 0.05
