"""ESR of playbook adaptation: hand-worked two-play cases, seeding, tables, WoLF-PHC."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.phc import PHCConfig, PHCVariant, PolicyHillClimber
from keepout.learning.schedules import constant
from keepout.soccer.adaptation import (
    THESIS_TABLE_7_8,
    WoLFPlays,
    WoLFState,
    load_table,
    simulate_rule,
    simulate_wolf,
    wolf_behaviour,
    wolf_step,
)
from keepout.soccer.play import Result
from keepout.soccer.playbook import CompetitionRule, NormalizedRule

SURE = np.array([1.0, 0.0])  # play 0 always scores, play 1 never


@pytest.mark.parametrize("rule", [CompetitionRule(), NormalizedRule()], ids=["comp", "norm"])
def test_first_two_trials_by_hand(rule):
    # trial 1: uniform, ESR 1/2. Whichever play runs, its outcome leaves weights 4 : 1
    # (x4 or x1/4 under the competition rule; 2/0.5 or 0.5/2 under the normalized rule).
    c = simulate_rule(SURE, rule, np.random.default_rng(0), trials=3, runs=2000,
                      miss=Result.FAILED)
    assert c.esr[0] == pytest.approx(0.5)
    assert c.esr[1] == pytest.approx(0.8)
    assert np.all(c.probabilities[1] == pytest.approx([0.8, 0.2]))
    if isinstance(rule, CompetitionRule):
        assert c.esr[2] == pytest.approx(16 / 17)  # again 4x either way: 16 : 1
    else:
        # play 0 (Pr 0.8) scores: x 2/0.8 -> 10 : 1; play 1 (Pr 0.2) misses: x 0.1 -> 40 : 1
        expected = 0.8 * 10 / 11 + 0.2 * 40 / 41
        assert c.esr[2] == pytest.approx(expected, abs=4 * c.esr_half_width[2] + 1e-9)
        assert c.esr[2] != pytest.approx(16 / 17, abs=1e-3)


def test_bounds_and_seeding():
    rates = THESIS_TABLE_7_8.against("block")
    a = simulate_rule(rates, NormalizedRule(), np.random.default_rng(7), trials=20, runs=500)
    b = simulate_rule(rates, NormalizedRule(), np.random.default_rng(7), trials=20, runs=500)
    c = simulate_rule(rates, NormalizedRule(), np.random.default_rng(8), trials=20, runs=500)
    assert np.array_equal(a.esr, b.esr) and not np.array_equal(a.esr, c.esr)
    assert a.random_bound[0] == pytest.approx(np.mean([0.723, 0.667, 0.408, 0.492]))
    assert a.best_bound[0] == pytest.approx(0.723)
    assert a.esr[0] == pytest.approx(a.random_bound[0])
    assert np.all(a.esr <= a.best_bound + 1e-12)
    assert np.allclose(a.probabilities.sum(axis=1), 1.0)


def test_normalized_rule_learns_towards_the_best_play():
    c = simulate_rule(THESIS_TABLE_7_8.against("block"), NormalizedRule(),
                      np.random.default_rng(0), trials=50, runs=4000)
    assert c.esr[-1] - c.esr_half_width[-1] > c.esr[0] + 0.05
    assert np.argmax(c.probabilities[-1]) == 0  # Shoot 1, the best v. block


def test_competition_rule_with_completions_locks_in():
    # A miss counted as completed still multiplies by 4/3, so the first play to pull ahead
    # keeps every later trial: the ESR stops moving well short of the best play.
    c = simulate_rule(THESIS_TABLE_7_8.against("block"), CompetitionRule(),
                      np.random.default_rng(0), trials=60, runs=4000, miss=Result.COMPLETED)
    assert abs(c.esr[-1] - c.esr[30]) < 3 * c.esr_half_width[-1] + 1e-3
    assert c.esr[-1] < c.best_bound[-1] - 0.08


def test_rates_may_switch_over_trials():
    rates = np.vstack([np.tile(SURE, (5, 1)), np.tile(SURE[::-1], (5, 1))])
    c = simulate_rule(rates, CompetitionRule(), np.random.default_rng(0), trials=10, runs=100)
    assert c.best_bound.tolist() == [1.0] * 10
    assert c.esr[4] > 0.9 and c.esr[5] < 0.1
    with pytest.raises(ValueError, match="rates must be"):
        simulate_rule(rates, CompetitionRule(), np.random.default_rng(0), trials=9, runs=10)


def test_wolf_step_is_the_projects_wolf_phc():
    config = WoLFPlays(alpha=0.3, delta_w=0.05, delta_l=0.2, epsilon=0.1, q_init=1.0)
    learner = PolicyHillClimber(PHCConfig(
        n_states=1, n_actions=4, gamma=0.0, alpha=constant(config.alpha),
        delta_w=constant(config.delta_w), delta_l=constant(config.delta_l),
        epsilon=config.epsilon, variant=PHCVariant.WOLF, q_init=config.q_init))
    state = WoLFState.start(1, 4, config)
    rng = np.random.default_rng(4)
    for _ in range(200):
        action = int(rng.integers(0, 4))
        reward = float(rng.random() < [0.2, 0.7, 0.4, 0.5][action])
        learner.learn(0, action, reward, None)
        wolf_step(state, np.array([action]), np.array([reward]), config)
        assert np.allclose(state.q[0], learner.q[0])
        assert np.allclose(state.pi[0], learner.pi[0])
        assert np.allclose(wolf_behaviour(state.pi, config.epsilon)[0],
                           learner.behaviour(0))


def test_wolf_learns_and_is_seeded():
    rates = THESIS_TABLE_7_8.against("block")
    a = simulate_wolf(rates, WoLFPlays(), np.random.default_rng(1), trials=60, runs=2000)
    b = simulate_wolf(rates, WoLFPlays(), np.random.default_rng(1), trials=60, runs=2000)
    assert np.array_equal(a.esr, b.esr)
    assert a.esr[-1] > a.random_bound[-1] + 0.05


def test_load_table_fractions_and_percentages(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("play,block,brick\nA,72.3%,0.5\nB,40%,1\n")
    table = load_table(path)
    assert table.plays == ("A", "B") and table.defences == ("block", "brick")
    assert np.allclose(table.rates, [[0.723, 0.5], [0.4, 1.0]])
    path.write_text("play,block\nA,1.5\nB,0.2\n")
    with pytest.raises(ValueError, match="must lie in \\[0, 1\\]"):
        load_table(path)
    path.write_text("play,block\nA,x\nB,0.2\n")
    with pytest.raises(ValueError, match="t.csv:2: success rates must be numbers"):
        load_table(path)
    with pytest.raises(ValueError, match="no defence 'wall'"):
        table.against("wall")


def test_figure_panels_carry_the_thesis_letters_and_ours_are_named():
    """Figure 7.5 has (a) v. block, (b) v. active_def, (c) the selection v. block; the
    switching defence (item 7) and a defence the figure lacks are named as ours."""
    from keepout.soccer.adaptation import THESIS_TABLE_7_8
    from keepout.soccer.adaptation_report import AdaptationStudy, panel_titles

    study = AdaptationStudy(THESIS_TABLE_7_8, ("block", "active_def"), {}, "block->active_def")
    titles = panel_titles(study)
    assert [t[:3] for t in titles[:3]] == ["(a)", "(b)", "(c)"]
    assert "(d)" not in titles[3] and "beyond the thesis" in titles[3]
    assert "switching to active_def" in titles[3]
    brick = panel_titles(AdaptationStudy(THESIS_TABLE_7_8, ("brick",), {}, None))
    assert all(not t.startswith("(") for t in brick)
