"""Restricted policy spaces and restricted equilibria (chapter 5), against exact rationals.

Each example of the thesis is solved by HiGHS and compared with the value and strategies
worked out by hand (as fractions); equilibrium sets are compared vertex by vertex.
"""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from scipy.optimize import nnls

from keepout.learning.games.limitations import (
    LIMITATIONS,
    PAPER_HALF,
    blotto_random_armies,
)
from keepout.learning.games.matrix import (
    BACH_OR_STRAVINSKY,
    COLONEL_BLOTTO,
    COORDINATION,
    ROCK_PAPER_SCISSORS,
)
from keepout.learning.hull import distance_to_hull
from keepout.learning.restricted import (
    Restriction,
    Setting,
    existence_guarantee,
    implicit_game,
    implicit_payoffs,
    is_restricted_equilibrium,
    matrix_guarantee,
    pure_restricted_equilibria,
    restricted_best_response,
    solve_zero_sum,
)

EXACT = 1e-9


def close(x: float, exact: F) -> bool:
    return abs(float(x) - float(exact)) < EXACT


def same(strategy: np.ndarray, exact: tuple) -> bool:
    return len(strategy) == len(exact) and all(close(x, e) for x, e in
                                               zip(strategy, exact, strict=True))


def same_set(vertices: np.ndarray, exact: list[tuple]) -> bool:
    """Equal as sets of vertices (order free)."""
    return len(vertices) == len(exact) and all(any(same(v, e) for v in vertices)
                                               for e in exact)


def test_fact_4_column_restricted_to_paper_half():
    # Figure 5.1: the column player mixes s1 = (1/2, 1/2, 0) and s2 = (0, 1/2, 1/2).
    sol = solve_zero_sum(ROCK_PAPER_SCISSORS, (None, PAPER_HALF))
    assert close(sol.value, F(1, 6))  # the unrestricted row player gains 1/6
    assert same_set(sol.sets[0], [(0, F(1, 3), F(2, 3))])
    assert same_set(sol.sets[1], [(F(1, 3), F(1, 2), F(1, 6))])
    assert same(sol.weights[1], (F(2, 3), F(1, 3)))
    joint = [sol.strategies[0], sol.strategies[1]]
    assert is_restricted_equilibrium(ROCK_PAPER_SCISSORS, (None, PAPER_HALF), joint)
    # ... and it is not a Nash equilibrium: unrestricted, the column player would deviate.
    assert not is_restricted_equilibrium(ROCK_PAPER_SCISSORS, (None, None), joint)


def test_section_5_3_1_row_plays_paper_half():
    # Figure 5.5: the unrestricted (column) player's value becomes 1/6 instead of 0.
    restricted = solve_zero_sum(ROCK_PAPER_SCISSORS, (PAPER_HALF, None))
    nash = solve_zero_sum(ROCK_PAPER_SCISSORS, (None, None))
    assert close(-restricted.value, F(1, 6)) and close(nash.value, F(0))
    assert same_set(restricted.sets[0], [(F(1, 3), F(1, 2), F(1, 6))])
    assert same_set(restricted.sets[1], [(0, F(1, 3), F(2, 3))])
    third = F(1, 3)
    assert same_set(nash.sets[0], [(third,) * 3]) and same_set(nash.sets[1], [(third,) * 3])


BLOTTO_COLUMN_SEGMENT = [(F(1, 30), F(8, 15), F(16, 45), F(7, 90)),
                         (F(7, 90), F(16, 45), F(8, 15), F(1, 30))]


def test_blotto_unrestricted_value_and_the_column_segment():
    sol = solve_zero_sum(COLONEL_BLOTTO, (None, None))
    assert close(sol.value, F(14, 9))  # the column player's -14/9 of §5.3.2
    assert same_set(sol.sets[0], [(F(4, 9), 0, F(1, 9), 0, F(4, 9))])
    assert same_set(sol.sets[1], BLOTTO_COLUMN_SEGMENT)
    # The thesis's (1/18, 4/9, 4/9, 1/18) is the segment's midpoint; the matrix game's
    # stored set is this one.
    assert distance_to_hull(np.array([1, 8, 8, 1]) / 18, sol.sets[1]) < EXACT
    assert same_set(COLONEL_BLOTTO.equilibrium_sets[1], BLOTTO_COLUMN_SEGMENT)
    assert same_set(COLONEL_BLOTTO.equilibrium_sets[0], [(F(4, 9), 0, F(1, 9), 0, F(4, 9))])
    # Exact check, no LP: each end holds every row of player 1 to at most 14/9, and a step
    # past an end along the segment lets some row earn more (so the ends are the ends).
    rows = [[F(int(v)) for v in row] for row in COLONEL_BLOTTO.payoffs[0]]
    for end, other in (BLOTTO_COLUMN_SEGMENT, BLOTTO_COLUMN_SEGMENT[::-1]):
        assert max(sum(r * y for r, y in zip(row, end, strict=True)) for row in rows) == F(
            14, 9)
        past = [e + (e - o) / 10 for e, o in zip(end, other, strict=True)]
        assert min(past) < 0 or max(sum(r * y for r, y in zip(row, past, strict=True))
                                    for row in rows) > F(14, 9)


def test_blotto_random_armies_bases_by_hand():
    # Two controlled armies (2-0, 1-1, 0-2), two at random; explicit 4-0 ... 0-4.
    q, h = F(1, 4), F(1, 2)
    independent = blotto_random_armies(4, 2, "independent").basis
    for row, exact in zip(independent, [(q, h, q, 0, 0), (0, q, h, q, 0), (0, 0, q, h, q)],
                          strict=True):
        assert same(row, exact)
    t = F(1, 3)
    uniform = blotto_random_armies(4, 2, "uniform").basis
    for row, exact in zip(uniform, [(t, t, t, 0, 0), (0, t, t, t, 0), (0, 0, t, t, t)],
                          strict=True):
        assert same(row, exact)
    # Implicit game, first row by hand: 1/4 (4,2,1,0) + 1/2 (1,3,0,-1) + 1/4 (-2,2,2,-2).
    a = implicit_payoffs(COLONEL_BLOTTO, (blotto_random_armies(), None))[0]
    assert same(a[0], (1, F(5, 2), F(3, 4), -1))
    implicit = implicit_game(COLONEL_BLOTTO, (blotto_random_armies(), None))
    assert implicit.payoffs.shape == (2, 3, 4) and np.allclose(implicit.payoffs.sum(axis=0), 0)
    with pytest.raises(ValueError, match="reading"):
        blotto_random_armies(reading="fair")
    with pytest.raises(ValueError, match="cannot control"):
        blotto_random_armies(4, 5)


@pytest.mark.parametrize("reading", ["independent", "uniform"])
def test_blotto_two_random_armies_value_zero_in_either_reading(reading):
    # §5.3.2: the unrestricted player's value is 0 instead of -14/9, whichever reading.
    limited = blotto_random_armies(reading=reading)
    sol = solve_zero_sum(COLONEL_BLOTTO, (limited, None))
    assert close(sol.value, F(0))
    # Unique: all controlled armies to one field, a fair coin picks which; the column
    # player answers 3-0 or 0-3 at random.
    assert same(sol.weights[0], (F(1, 2), 0, F(1, 2)))
    assert same_set(sol.sets[1], [(F(1, 2), 0, 0, F(1, 2))])
    explicit = {"independent": (F(1, 8), F(1, 4), F(1, 4), F(1, 4), F(1, 8)),
                "uniform": (F(1, 6), F(1, 6), F(1, 3), F(1, 6), F(1, 6))}[reading]
    assert same_set(sol.sets[0], [explicit])


def test_fact_1_no_deterministic_equilibrium_in_rps():
    pure = Restriction(np.eye(3), "deterministic")
    assert pure_restricted_equilibria(ROCK_PAPER_SCISSORS, (pure, pure)) == []
    assert matrix_guarantee(ROCK_PAPER_SCISSORS, convex=False) is None
    limitation = LIMITATIONS["rps"]["deterministic"]
    assert pure_restricted_equilibria(limitation.game, limitation.restrictions) == []


def test_team_and_general_sum_pure_search():
    # Theorem 7: a team game keeps its equilibria under any restriction.
    assert pure_restricted_equilibria(COORDINATION, (None, None)) == [(0, 0), (1, 1)]
    assert matrix_guarantee(COORDINATION, convex=False).startswith("Theorem 7")
    # Footnote 5: forcing Bach-or-Stravinsky's row player onto Bach leaves one equilibrium,
    # (B, B), worth 2 to it -- more than its value 1 at the other pure equilibrium.
    bach = Restriction(np.array([[1.0, 0.0]]), "bach")
    assert pure_restricted_equilibria(BACH_OR_STRAVINSKY, (bach, None)) == [(0, 0)]
    assert pure_restricted_equilibria(BACH_OR_STRAVINSKY, (None, None)) == [(0, 0), (1, 1)]
    b = np.array([1.0, 0.0])
    assert is_restricted_equilibrium(BACH_OR_STRAVINSKY, (bach, None), [b, b])
    assert not is_restricted_equilibrium(BACH_OR_STRAVINSKY, (bach, None), [b, b[::-1]])


def test_restricted_best_response_is_the_best_basis_face():
    rock = np.array([1.0, 0.0, 0.0])
    value, face = restricted_best_response(ROCK_PAPER_SCISSORS, (PAPER_HALF, None),
                                           [np.full(3, 1 / 3), rock], 0)
    assert close(value, F(1, 2)) and same_set(face, [(F(1, 2), F(1, 2), 0)])
    # Against the restricted equilibrium both basis strategies are best: the whole hull.
    sol = solve_zero_sum(ROCK_PAPER_SCISSORS, (PAPER_HALF, None))
    _, face = restricted_best_response(ROCK_PAPER_SCISSORS, (PAPER_HALF, None),
                                       sol.strategies, 0)
    assert len(face) == 2


def test_bad_restrictions_are_clear_errors():
    with pytest.raises(ValueError, match="negative probability"):
        Restriction(np.array([[1.5, -0.5, 0.0]]))
    with pytest.raises(ValueError, match="sums to 0.9"):
        Restriction(np.array([[0.5, 0.4, 0.0]]))
    with pytest.raises(ValueError, match="non-empty"):
        Restriction(np.zeros((0, 3)))
    with pytest.raises(ValueError, match="non-finite"):
        Restriction(np.array([[np.nan, 1.0]]))
    with pytest.raises(ValueError, match="player 2 of blotto has 4"):
        solve_zero_sum(COLONEL_BLOTTO, (None, PAPER_HALF))
    with pytest.raises(ValueError, match="2 players, got 1"):
        solve_zero_sum(COLONEL_BLOTTO, (None,))
    with pytest.raises(ValueError, match="not zero-sum"):
        solve_zero_sum(BACH_OR_STRAVINSKY, (None, None))
    with pytest.raises(ValueError, match="not in its restricted space"):
        is_restricted_equilibrium(ROCK_PAPER_SCISSORS, (PAPER_HALF, None),
                                  [np.array([1.0, 0.0, 0.0]), np.full(3, 1 / 3)])


def test_existence_guarantees_of_section_5_2_2():
    assert existence_guarantee(Setting()).startswith("Theorem 3")
    assert existence_guarantee(Setting(n_states=1, convex=False)) is None  # Fact 1
    assert existence_guarantee(Setting(n_states=3)) is None  # Fact 5
    assert existence_guarantee(Setting(n_states=3, statewise_convex=True)).startswith(
        "Theorem 4")
    assert existence_guarantee(Setting(n_states=3, statewise_convex=True,
                                       discounted=False)) is None
    assert existence_guarantee(Setting(n_states=3, discounted=False,
                                       transitions="no-control")).startswith("Theorem 5")
    assert existence_guarantee(Setting(n_states=3, transitions="single-controller",
                                       controller_statewise_convex=True)).startswith(
        "Theorem 6")
    assert existence_guarantee(Setting(n_states=3, convex=False, team=True)).startswith(
        "Theorem 7")
    with pytest.raises(ValueError, match="transition"):
        Setting(transitions="chaotic")


def test_distance_to_hull_against_a_least_squares_oracle():
    rng = np.random.default_rng(3)
    for k, d in ((1, 3), (2, 4), (3, 3), (4, 2), (5, 3)):
        vertices = rng.normal(size=(k, d))
        points = rng.normal(size=(20, d)) * 2.0
        ours = distance_to_hull(points, vertices)
        weight = 1e5  # the simplex's equality as a heavy least-squares row
        for p, dist in zip(points, ours, strict=True):
            lam, _ = nnls(np.vstack([vertices.T, weight * np.ones(k)]),
                          np.append(p, weight))
            assert abs(dist - np.linalg.norm(vertices.T @ lam - p)) < 1e-6
    with pytest.raises(ValueError, match="cannot measure"):
        distance_to_hull(np.zeros(3), np.zeros((2, 4)))
