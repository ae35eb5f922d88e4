"""WoLF-PHC with a restricted player (§5.3): protocol, determinism, and short learning runs.

The default run keeps to a few thousand steps; the thesis-sized convergence comparison is
``expensive`` (and ``scripts/restricted_convergence.py``).
"""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.games.limitations import LIMITATIONS, PAPER_HALF
from keepout.learning.games.matrix import ROCK_PAPER_SCISSORS
from keepout.learning.restricted_phc import (
    CHAPTER_5_RATES,
    compare_convergence,
    learning_run,
    restricted_learner,
    steps_to_converge,
)
from keepout.learning.schedules import constant


def test_restricted_learner_plays_inside_the_hull_and_learns_basis_values():
    frozen = restricted_learner(PAPER_HALF, (constant(0.1), constant(0.0)), epsilon=0.0)
    rng = np.random.default_rng(0)
    counts = np.zeros(3)
    for _ in range(4000):
        a = frozen.act(0, rng)
        counts[a] += 1
        frozen.learn(0, a, 0.0, 0)  # delta = 0: the policy stays uniform over the basis
    # The uniform mixture of (1/2, 1/2, 0) and (0, 1/2, 1/2) is (1/4, 1/2, 1/4).
    expected = np.array([0.25, 0.5, 0.25])
    assert np.abs(counts / counts.sum() - expected).max() < 4 * np.sqrt(0.25 / 4000)
    assert np.allclose(frozen.pi[0], expected)
    # Paid for Rock, which only its first basis strategy plays, it climbs towards that one.
    learner = restricted_learner(PAPER_HALF, (constant(0.1), constant(0.01)), epsilon=0.0)
    for _ in range(300):
        a = learner.act(0, rng)
        learner.learn(0, a, float(a == 0), 0)
    assert learner.inner.pi[0, 0] > 0.9 and learner.pi[0, 1] == pytest.approx(0.5)
    with pytest.raises(RuntimeError, match="before act"):
        learner.learn(0, 0, 1.0, 0)


def test_steps_to_converge_by_hand():
    d = np.array([0.5, 0.2, 0.04, 0.06, 0.03, 0.02])
    assert steps_to_converge(d, 10, 0.05) == 50  # below from the 5th row (step 50) on
    assert steps_to_converge(d, 10, 0.1) == 30
    assert steps_to_converge(d, 10, 0.6) == 10
    assert steps_to_converge(d, 10, 0.01) is None


def test_same_seed_same_run():
    lim = LIMITATIONS["rps"]["paper-half"]
    one = learning_run(lim.game, lim.restrictions, CHAPTER_5_RATES["rps"], 1000, 7, 250)
    two = learning_run(lim.game, lim.restrictions, CHAPTER_5_RATES["rps"], 1000, 7, 250)
    assert np.array_equal(one.record, two.record)
    other = learning_run(lim.game, lim.restrictions, CHAPTER_5_RATES["rps"], 1000, 8, 250)
    assert not np.array_equal(one.record, other.record)


def test_unrestricted_player_learns_to_exploit_paper_half():
    # Figure 5.5 at a small size: within 4000 steps the unrestricted column player has
    # dropped Rock (0 at the restricted equilibrium, 1/3 at the Nash equilibrium) and the
    # joint policy is near the restricted equilibrium.
    lim = LIMITATIONS["rps"]["paper-half"]
    run = learning_run(lim.game, lim.restrictions, CHAPTER_5_RATES["rps"], 4000, 0, 500)
    column = run.record[-1, 1, :3]
    assert column[0] < 0.05
    assert run.distance[-1] < 0.12
    assert PAPER_HALF.contains(run.record[-1, 0, :3])
    assert np.allclose(run.record[:, 0, 1], 0.5)  # Paper exactly half, always
    # The Nash equilibrium is far from where play went.
    nash = np.full(3, 1 / 3)
    assert np.linalg.norm(column - nash) > 0.25


def test_learning_run_rejects_a_bad_size():
    with pytest.raises(ValueError, match="record_every"):
        learning_run(ROCK_PAPER_SCISSORS, (PAPER_HALF, None), CHAPTER_5_RATES["rps"], 10, 0,
                     100)


@pytest.mark.expensive
def test_restricted_rps_converges_faster_than_unrestricted():
    lim = LIMITATIONS["rps"]["paper-half"]
    result = compare_convergence(lim.game, lim.restrictions, CHAPTER_5_RATES["rps"],
                                 200_000, seeds=(0, 1, 2), threshold=0.1)
    assert None not in result.restricted
    assert np.mean(result.restricted) < np.mean([s or result.steps for s in
                                                 result.unrestricted])


@pytest.mark.expensive
@pytest.mark.parametrize("name", ["random-two", "random-two-uniform"])
def test_blotto_with_two_random_armies_converges_to_its_restricted_equilibrium(name):
    # Figure 5.7: both players settle at the restricted equilibrium (column 3-0 / 0-3).
    lim = LIMITATIONS["blotto"][name]
    run = learning_run(lim.game, lim.restrictions, CHAPTER_5_RATES["blotto"], 300_000, 0,
                       5000)
    assert run.distance[-1] < 0.05
    assert run.record[-1, 1, 1] + run.record[-1, 1, 2] < 0.05
