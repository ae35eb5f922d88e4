"""Goofspiel rules against Table 2.2, features against Table 6.2, and learning beats R."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.games.goofspiel import (
    goofspiel_coder,
    match_card_bid,
    play_agents,
    play_game,
    quartiles,
    random_bid,
    state_points,
)
from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config
from keepout.learning.policy import UniformPolicy
from keepout.learning.validation import goofspiel_run


def test_quartiles_reproduce_table_6_2():
    assert quartiles([1, 3, 4, 5, 6, 8, 11, 13]) == (1, 4, 6, 8, 13)
    assert quartiles([4, 5, 8, 9, 10, 11, 12, 13]) == (4, 8, 10, 11, 13)
    assert quartiles([1, 2, 3, 5, 9, 10, 11, 12]) == (1, 3, 9, 10, 12)
    assert quartiles([7]) == (7,) * 5


def test_points_and_features_have_one_row_per_card():
    points = state_points([3, 1, 4], [2, 3, 4], [1, 2, 4], 2)
    assert points[:, 16].tolist() == [1, 3, 4]
    assert points[0, :5].tolist() == [1, 3, 3, 4, 4]
    coder = goofspiel_coder(13)
    assert coder.n_active == 24  # 3 tilings of 8: the DESIGN's "24 active tiles"
    assert coder.tiles(points).shape == (3, 24)


@pytest.mark.parametrize("n,value", [(4, -2.5), (8, -10.5)])
def test_random_policy_loses_table_2_2_points_to_the_card_matcher(n, value):
    rng = np.random.default_rng(0)
    scores = [play_game(n, random_bid, match_card_bid, rng) for _ in range(20_000)]
    assert np.mean(scores) == pytest.approx(value, abs=0.12)


def test_a_tie_wins_nothing_and_rewards_are_zero_sum():
    rounds = []
    total = play_game(3, match_card_bid, match_card_bid, np.random.default_rng(1),
                      lambda r, last: rounds.append((r, last)))
    assert total == 0.0 and all(r.reward == 0.0 for r, _ in rounds)
    assert [last for _, last in rounds] == [False, False, True]


def test_grawolf_in_self_play_beats_the_random_policy():
    n = 4
    rng = np.random.default_rng(2)
    coder = goofspiel_coder(n)
    one, two = GraWoLF(goofspiel_config(coder.table_size)), GraWoLF(
        goofspiel_config(coder.table_size))
    for _ in range(2000):
        play_agents(n, one, two, coder, rng)
    frozen = one.frozen()
    scores = np.array([play_agents(n, frozen, UniformPolicy(), coder, rng)
                       for _ in range(3000)])
    assert scores.mean() > 4 * scores.std() / np.sqrt(len(scores))
    assert np.all(np.isfinite(one.w)) and np.abs(one.w).max() < 20  # normalised steps
    assert 0.0 < one.stats().winning_fraction < 1.0


@pytest.mark.expensive
def test_wolf_beats_fast_and_slow_against_challengers():
    """Reduced Fig 6.3 at n = 8, two seeds, against the challenger at its converged size.

    Expensive: the challenger's own coder (16 tilings) needs its 40,000 games; at the 3,000
    this test once used, one Fast policy met a challenger that had barely learnt (−0.05
    against −0.11 for the other seed), and the comparison said nothing.
    """
    from keepout.learning.games.goofspiel import CHALLENGER_GAMES

    values = {v: np.mean([goofspiel_run(8, v, 10_000, CHALLENGER_GAMES, 1_000, s).vs_challenger
                          for s in range(2)]) for v in Variant}
    assert values[Variant.WOLF] > max(values[Variant.FAST], values[Variant.SLOW])
