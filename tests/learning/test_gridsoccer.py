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


def goals_against(a: PolicyHillClimber, b: PolicyHillClimber, seed: int,
                  steps: int) -> tuple[int, int]:
    """Goals of A and B in ``steps`` joint actions of their policies, neither learning."""
    rng = np.random.default_rng(seed)
    game, goals = GridSoccer(rng), [0, 0]
    for _ in range(steps):
        s = game.state
        reward = game.step(a.act(s, rng), b.act(s, rng))
        if reward:
            goals[0 if reward > 0 else 1] += 1
    return goals[0], goals[1]


def test_self_play_teaches_both_players_to_beat_a_random_one():
    """After 20,000 steps of WoLF-PHC self-play both sides score both ways, and each, its
    policy frozen, takes most of the goals against a random player in the other seat (an
    untrained player takes about half)."""
    rng = np.random.default_rng(2)
    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in range(2))
    goals = train(GridSoccer(rng), a, b, 20_000)
    assert goals[0] > 100 and goals[1] > 100
    assert np.allclose(a.pi.sum(axis=1), 1.0)

    def random_player() -> PolicyHillClimber:
        return PolicyHillClimber(soccer_config(PHCVariant.WOLF))  # uniform, never taught

    untrained = goals_against(random_player(), random_player(), 9, 10_000)
    as_a = goals_against(a, random_player(), 9, 10_000)
    b_scored, random_scored = goals_against(random_player(), b, 9, 10_000)[::-1]
    assert 0.35 < untrained[0] / sum(untrained) < 0.65
    assert as_a[0] / sum(as_a) > 0.75
    assert b_scored / (b_scored + random_scored) > 0.75
