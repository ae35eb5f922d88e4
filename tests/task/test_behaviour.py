"""Behaviour that shows the stack matters, with statistical margins (seeded, so exact)."""

import math

import pytest

from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.evaluate import evaluate
from keepout.task.players import make_learner, make_player
from keepout.task.trial import KeepoutMatch


def two_proportion_z(successes_a: int, successes_b: int, n: int) -> float:
    """z statistic of p_a - p_b for two samples of size n (pooled variance)."""
    pooled = (successes_a + successes_b) / (2 * n)
    se = math.sqrt(2 * pooled * (1 - pooled) / n)
    return (successes_a - successes_b) / n / se if se > 0 else 0.0


def success_count(match, attacker, defender, trials, seed):
    config = match.config
    players = {"attacker": make_player(attacker, "attacker", config),
               "defender": make_player(defender, "defender", config)}
    ev = evaluate(match, players, trials, seed)
    return round(ev.success.mean * trials), ev


def test_random_v_random_is_a_stable_non_degenerate_game():
    match = KeepoutMatch()
    n = 60
    first, _ = success_count(match, "random", "random", n, seed=100)
    second, _ = success_count(match, "random", "random", n, seed=200)
    for count in (first, second):
        assert 0.1 * n <= count <= 0.95 * n
    assert abs(two_proportion_z(first, second, n)) < 2.58  # same rate at 99%


def test_without_latency_a_pursuer_stops_a_zigzag_attacker_more_often():
    n = 80
    counts = {}
    for latency in (0.1, 0.0):
        world = WorldConfig(observation_latency=latency * 2 / 3, command_latency=latency / 3)
        match = KeepoutMatch(KeepoutConfig(), world)
        counts[latency], _ = success_count(match, "zigzag", "midpoint", n, seed=7)
    assert two_proportion_z(counts[0.1], counts[0.0], n) > 1.645  # one-sided, 95%


@pytest.mark.expensive
def test_a_grawolf_defender_trained_against_random_lowers_the_attackers_value():
    """Measured learning curve: under the appendix rates the defender first collapses onto
    an outer action point (the optimistic zero critic is least corrected there), then
    recovers after about 600 trials; by 1,000 it holds the random attacker well below what
    a random defender allows (README, "What learning does here")."""
    config = KeepoutConfig()
    match = KeepoutMatch(config)
    defender = make_learner("wolf", config)
    random_attacker = make_player("random", "attacker", config)
    evaluate(match, {"attacker": random_attacker, "defender": defender}, trials=1000, seed=1)
    learnt = evaluate(match, {"attacker": random_attacker, "defender": defender.frozen()},
                      200, seed=2)
    untrained = evaluate(match, {"attacker": random_attacker,
                                 "defender": make_player("random", "defender", config)},
                         200, seed=2)
    difference = untrained.value.mean - learnt.value.mean
    se = math.hypot(untrained.value.half_width, learnt.value.half_width) / 1.96
    assert difference > 1.645 * se
