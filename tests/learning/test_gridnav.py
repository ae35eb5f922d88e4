"""Hu's grid navigation rules (§2.4.1) and WoLF-PHC's convergence to an equilibrium (§4.4.2)."""

from __future__ import annotations

import numpy as np

from keepout.learning.games.gridnav import (
    GOAL,
    START,
    START_STATE,
    GridNavigation,
    greedy_outcome,
    gridnav_config,
    self_play,
)
from keepout.learning.phc import PHCVariant, PolicyHillClimber
from keepout.learning.validation import validate_gridnav

N, S, E, W = range(4)


def game_at(a, b, seed=0) -> GridNavigation:
    g = GridNavigation(np.random.default_rng(seed))
    g.pos = [a, b]
    return g


def test_sideways_moves_from_the_start_collide():
    g = GridNavigation(np.random.default_rng(0))
    assert g.step(E, W) == (0.0, 0.0, True) and g.pos == list(START)
    g = game_at((1, 0), (1, 1))  # swapping cells fails too
    assert g.step(E, W)[2] and g.pos == [(1, 0), (1, 1)]
    g = game_at((1, 0), (0, 0))  # entering the cell the other stays in fails
    assert g.step(N, N) == (0.0, 0.0, True) and g.pos == [(1, 0), (0, 0)]
    g = game_at((1, 0), (1, 1))  # following a player that moves away does not
    assert g.step(E, N) == (0.0, 1.0, False) and g.pos == [(1, 1), GOAL]
    assert START_STATE == 6 * 9 + 8


def test_north_out_of_a_start_corner_succeeds_half_the_time():
    rng = np.random.default_rng(1)
    moved = 0
    for _ in range(2_000):
        g = GridNavigation(rng)
        g.step(N, S)
        moved += g.pos[0] == (1, 0)
    assert abs(moved / 2_000 - 0.5) < 0.05
    g = game_at((1, 0), (1, 2))  # elsewhere North is deterministic
    g.step(N, N)
    assert g.pos == [(0, 0), (0, 2)]


def test_both_may_enter_the_goal_and_each_is_paid_once():
    g = game_at((0, 0), (0, 2))
    assert g.step(E, W) == (1.0, 1.0, False) and g.pos == [GOAL, GOAL]
    g = game_at(GOAL, (1, 1))
    assert g.step(S, N) == (0.0, 1.0, False)


def test_wolf_phc_self_play_reaches_a_pure_equilibrium():
    untrained = PolicyHillClimber(gridnav_config(PHCVariant.WOLF))
    assert not greedy_outcome(untrained, untrained, np.random.default_rng(0)).at_equilibrium
    seen = set()
    for seed in (0, 3):  # with ties broken at random, seeds 0, 1, 3 converge by 40k steps
        outcome = self_play(PHCVariant.WOLF, 40_000, seed)
        assert outcome.at_equilibrium, outcome
        assert 3.0 <= outcome.mean_steps < 4.0
        seen.add(outcome.first_moves)
    assert seen == {("E", "N"), ("N", "W")}  # both equilibria occur


def test_validation_rows_find_both_learners_at_an_equilibrium():
    """At 40,000 steps of self-play WoLF-PHC and PHC alike end at a pure equilibrium (the
    rows' verdicts say "match", and the counts they print say so too)."""
    rows = validate_gridnav(steps=40_000, seeds=(0,))
    assert [r.experiment for r in rows] == ["grid navigation, WoLF-PHC self-play",
                                            "grid navigation, PHC self-play"]
    for row in rows:
        assert row.ours.startswith("1/1 ("), row
        assert row.ours.endswith("; 1.000)"), row  # the start's move taken with certainty
        assert row.agrees, row
