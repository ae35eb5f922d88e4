"""Grid soccer rules (§2.4.1) and the challenger protocol's power to exploit."""

from __future__ import annotations

import numpy as np

from keepout.learning.games.gridsoccer import (
    START,
    GridSoccer,
    percent_won_against_challenger,
    soccer_config,
    state_index,
    train,
)
from keepout.learning.phc import PHCVariant, PolicyHillClimber

N, S, E, W, H = range(5)


def game_at(a, b, ball, seed=0) -> GridSoccer:
    g = GridSoccer(np.random.default_rng(seed))
    g.pos, g.ball = [a, b], ball
    return g


def test_start_and_state_index():
    g = GridSoccer(np.random.default_rng(0))
    assert g.pos == list(START) and g.ball in (0, 1)
    assert len({state_index((r, c), (1, 1), k) for r in range(4) for c in range(5)
                for k in (0, 1)}) == 40


def test_ball_carrier_scores_through_the_opponents_goal():
    g = game_at((1, 0), (3, 4), 0)
    assert g.step(W, H) == 1.0 and g.pos == list(START)
    g = game_at((0, 0), (2, 4), 1)
    assert g.step(H, E) == -1.0
    g = game_at((0, 0), (3, 2), 0)  # row 0 is not a goal row: the move fails
    assert g.step(W, H) == 0.0 and g.pos[0] == (0, 0)


def test_moving_into_the_other_player():
    # B without the ball runs into A: nothing happens.
    g = game_at((1, 1), (1, 2), 0)
    g.step(H, W)
    assert g.pos == [(1, 1), (1, 2)] and g.ball == 0
    # A with the ball runs into B: the ball passes to B, A stays.
    g = game_at((1, 1), (1, 2), 0)
    g.step(E, H)
    assert g.pos == [(1, 1), (1, 2)] and g.ball == 1


def test_order_of_execution_is_random():
    # Fig 2.7: A (ball) moves W into B while B moves S away: the outcome depends on order.
    outcomes = set()
    for seed in range(30):
        g = game_at((1, 2), (1, 1), 0, seed)
        g.step(W, S)
        outcomes.add((tuple(g.pos), g.ball))
    assert outcomes == {(((1, 2), (2, 1)), 1), (((1, 1), (2, 1)), 0)}


def test_challenger_exploits_a_deterministic_policy():
    always_west = PolicyHillClimber(soccer_config(PHCVariant.Q))
    always_west.pi[:] = np.eye(5)[W]
    won = percent_won_against_challenger(always_west, np.random.default_rng(1), 40_000, 20_000)
    assert won < 20.0


def test_self_play_training_runs_and_scores_both_ways():
    rng = np.random.default_rng(2)
    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in range(2))
    goals = train(GridSoccer(rng), a, b, 20_000)
    assert goals[0] > 100 and goals[1] > 100
    assert np.allclose(a.pi.sum(axis=1), 1.0)
