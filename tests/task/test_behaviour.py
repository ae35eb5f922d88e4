"""Behaviour that shows the stack matters, with statistical margins (seeded, so exact)."""

import math

import pytest

from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.evaluate import evaluate
from keepout.task.players import make_learner, make_player
from keepout.task.training import Run, TrainConfig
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


RANDOM_V_RANDOM = 0.834  # README: R v. R attacker success over 1,000 trials (seed 5)


def test_random_v_random_scores_at_the_rate_the_readme_states():
    """Two samples of 60 trials agree with each other and, pooled, with the README's 83.4%
    within the 99% binomial margin of 120 trials (about +- 9 points): a game far from
    degenerate either way, at the stated rate."""
    match = KeepoutMatch()
    n = 60
    first, _ = success_count(match, "random", "random", n, seed=100)
    second, _ = success_count(match, "random", "random", n, seed=200)
    assert abs(two_proportion_z(first, second, n)) < 2.58  # same rate at 99%
    pooled = (first + second) / (2 * n)
    margin = 2.58 * math.sqrt(RANDOM_V_RANDOM * (1 - RANDOM_V_RANDOM) / (2 * n))
    assert abs(pooled - RANDOM_V_RANDOM) < margin, (pooled, margin)


def test_without_latency_a_pursuer_stops_a_zigzag_attacker_more_often():
    n = 80
    counts = {}
    for latency in (0.1, 0.0):
        world = WorldConfig(observation_latency=latency * 2 / 3, command_latency=latency / 3)
        match = KeepoutMatch(KeepoutConfig(), world)
        counts[latency], _ = success_count(match, "zigzag", "midpoint", n, seed=7)
    assert two_proportion_z(counts[0.1], counts[0.0], n) > 1.645  # one-sided, 95%


def test_a_grawolf_defender_trained_against_random_lowers_the_attackers_value():
    """A few hundred trials against the random attacker teach the defender to hold it below
    what a random defender allows (the critic starting at the defender's lowest reward), by
    the README's margin: 0.12-0.16 (+- 0.03) after 400 trials against 0.564 for a random
    defender (``scripts/measure_vs_random.py``, whose protocol this is)."""
    config = KeepoutConfig()
    match = KeepoutMatch(config)
    defender = make_learner("wolf", config, "defender")
    random_attacker = make_player("random", "attacker", config)
    evaluate(match, {"attacker": random_attacker, "defender": defender}, trials=400, seed=1)
    learnt = evaluate(match, {"attacker": random_attacker, "defender": defender.frozen()},
                      300, seed=2)
    untrained = evaluate(match, {"attacker": random_attacker,
                                 "defender": make_player("random", "defender", config)},
                         300, seed=2)
    assert significantly_lower(learnt.value, untrained.value)
    assert learnt.value.mean < 0.2, learnt.value
    assert abs(untrained.value.mean - 0.564) < 0.05, untrained.value
    assert untrained.value.mean - learnt.value.mean > 0.35


@pytest.mark.expensive
def test_self_play_improves_the_defender_far_more_than_the_attacker(tmp_path):
    """Figure 6.9's finding: after WoLF v. WoLF self-play the learnt defender holds a random
    attacker well below what a random defender allows (R v. LL < R v. R), while the learnt
    attacker does no better than random against a random defender (the thesis found the
    random attacker hard to improve on)."""
    summary = Run(TrainConfig(trials=1500, checkpoint_every=500), tmp_path).train()
    config = KeepoutConfig()
    match = KeepoutMatch(config)

    def value(attacker, defender):
        players = {"attacker": make_player(attacker, "attacker", config),
                   "defender": make_player(defender, "defender", config)}
        return evaluate(match, players, 300, seed=3).value

    learnt_attacker, learnt_defender = (str(summary.policies[s]) for s in ("attacker", "defender"))
    r_v_r = value("random", "random")
    r_v_ll = value("random", learnt_defender)
    ll_v_r = value(learnt_attacker, "random")
    assert significantly_lower(r_v_ll, r_v_r)
    assert ll_v_r.mean - r_v_r.mean < r_v_r.mean - r_v_ll.mean
    assert significantly_lower(r_v_ll, ll_v_r)  # the Swiss-team comparison: LL v. R > R v. LL


def significantly_lower(a, b) -> bool:
    """One-sided test at 95% that mean a < mean b, from their 95% half-widths."""
    se = math.hypot(a.half_width, b.half_width) / 1.96
    return b.mean - a.mean > 1.645 * se

