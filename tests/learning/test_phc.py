"""PHC, WoLF-PHC and Q-learning on tables: worked steps and rationality."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.games.matrix import GAMES, ROCK_PAPER_SCISSORS
from keepout.learning.phc import PHCConfig, PHCVariant, PolicyHillClimber, epsilon_projection
from keepout.learning.schedules import constant


def learner(variant: PHCVariant, n_actions: int = 3, **kw) -> PolicyHillClimber:
    cfg = dict(n_states=2, n_actions=n_actions, gamma=0.5, alpha=constant(0.5),
               delta_w=constant(0.1), delta_l=constant(0.3), epsilon=0.0, variant=variant)
    cfg.update(kw)
    return PolicyHillClimber(PHCConfig(**cfg))


def test_phc_step_worked_by_hand():
    phc = learner(PHCVariant.PHC)
    phc.q[0] = [0.0, 0.0, 0.0]
    phc.learn(0, 1, 1.0, None)  # Q(0,1) = 0.5 becomes greedy
    assert phc.q[0, 1] == pytest.approx(0.5)
    assert phc.pi[0] == pytest.approx([1 / 3 - 0.05, 1 / 3 + 0.1, 1 / 3 - 0.05])


def test_phc_step_is_clipped_to_the_simplex():
    phc = learner(PHCVariant.PHC, delta_w=constant(1.0))
    phc.pi[0] = [0.1, 0.2, 0.7]
    phc.learn(0, 1, 1.0, None)
    assert phc.pi[0] == pytest.approx([0.0, 0.8, 0.2])  # each loser gives up to 0.5


def test_q_target_uses_the_best_next_value():
    phc = learner(PHCVariant.PHC)
    phc.q[1] = [0.2, 0.8, 0.4]
    phc.learn(0, 2, 1.0, 1)
    assert phc.q[0, 2] == pytest.approx(0.5 * (1.0 + 0.5 * 0.8))


def test_wolf_phc_averages_the_policy_and_picks_the_rate():
    wolf = learner(PHCVariant.WOLF)
    wolf.pi[0] = [0.2, 0.6, 0.2]
    wolf.q[0] = [0.0, 1.0, 0.0]
    wolf.learn(0, 1, 1.0, None)
    # C(s) = 1: the average becomes the current policy, so not winning: delta_l = 0.3.
    assert wolf.pi_bar[0] == pytest.approx([0.2, 0.6, 0.2])
    assert wolf.pi[0] == pytest.approx([0.05, 0.9, 0.05])
    assert wolf.winning_updates == 0
    wolf.learn(0, 1, 1.0, None)  # now pi beats the average: delta_w = 0.1
    assert wolf.pi_bar[0] == pytest.approx([0.125, 0.75, 0.125])
    assert wolf.pi[0] == pytest.approx([0.0, 1.0, 0.0])
    assert wolf.winning_updates == 1


def test_q_learning_is_greedy():
    q = learner(PHCVariant.Q)
    q.learn(0, 2, 1.0, None)
    assert q.pi[0] == pytest.approx([0.0, 0.0, 1.0])


def test_epsilon_projection_adds_only_enough_randomness():
    assert np.array_equal(epsilon_projection(np.array([0.5, 0.5]), 0.05), [0.5, 0.5])
    p = epsilon_projection(np.array([1.0, 0.0, 0.0]), 0.3)
    assert p.min() == pytest.approx(0.1) and p.sum() == pytest.approx(1.0)


@pytest.mark.parametrize("variant", [PHCVariant.PHC, PHCVariant.WOLF, PHCVariant.Q])
def test_rational_against_a_stationary_opponent(variant):
    # Opponent plays Rock 80%: the best response is Paper.
    me = PolicyHillClimber(PHCConfig(1, 3, gamma=0.0, alpha=constant(0.1),
                                     delta_w=constant(0.01), delta_l=constant(0.04),
                                     variant=variant))
    rng = np.random.default_rng(0)
    for _ in range(3000):
        a = me.act(0, rng)
        b = 0 if rng.random() < 0.8 else int(rng.integers(1, 3))
        me.learn(0, a, float(ROCK_PAPER_SCISSORS.payoffs[0, a, b]), 0)
    assert me.pi[0, 1] > 0.95


def test_table_2_1_equilibria():
    blotto = GAMES["blotto"]
    sigma1, sigma2 = blotto.equilibrium
    # Every column earns player 1 the value 14/9 against sigma1; against sigma2 the rows
    # in sigma1's support earn 14/9 and the others less.
    assert np.allclose(blotto.payoffs[0].T @ sigma1, 14 / 9)
    rows = blotto.payoffs[0] @ sigma2
    assert np.allclose(rows[[0, 2, 4]], 14 / 9) and np.all(rows[[1, 3]] < 14 / 9)
    three = GAMES["three-pennies"]
    half = np.full(2, 0.5)
    assert np.allclose(three.expected_payoffs([half, half, half]), 0.5)
    assert three.payoffs[2, 0, 0, 1] == 1.0 and three.payoffs[1, 0, 1, 1] == 1.0
    assert np.allclose(GAMES["rps"].payoffs.sum(axis=0), 0)


def test_save_load_round_trip(tmp_path):
    wolf = learner(PHCVariant.WOLF)
    rng = np.random.default_rng(1)
    for _ in range(50):
        wolf.learn(0, wolf.act(0, rng), float(rng.normal()), 1)
    wolf.save(tmp_path / "phc.npz")
    again = PolicyHillClimber.load(tmp_path / "phc.npz")
    for name in ("q", "pi", "pi_bar", "state_counts", "pair_counts"):
        assert np.array_equal(getattr(again, name), getattr(wolf, name))
    assert again.config == wolf.config


@pytest.mark.parametrize("variant", [PHCVariant.Q, PHCVariant.PHC])
def test_ties_in_q_are_broken_at_random_with_the_generator(variant):
    # Optimistic Q = 1, one action tried and found worse: the other three tie for greedy.
    chosen = []
    for seed in range(60):
        me = learner(variant, n_actions=4, q_init=1.0, delta_w=constant(1.0))
        me.learn(0, 0, 0.0, None, np.random.default_rng(seed))
        chosen.append(int(me.pi[0].argmax()))
    assert set(chosen) == {1, 2, 3}  # each tied action wins sometimes, the worse one never
    twice = [learner(variant, n_actions=4, q_init=1.0, delta_w=constant(1.0)) for _ in "ab"]
    for me in twice:
        me.learn(0, 0, 0.0, None, np.random.default_rng(7))
    assert np.array_equal(twice[0].pi, twice[1].pi)  # same generator, same choice
