"""Policies: the compiled Gibbs step and the cheap sampler against their numpy definitions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracles.policy import entropy

from keepout.learning.policy import (
    GibbsPolicy,
    UniformPolicy,
    as_features,
    gibbs,
    sample_epsilon_greedy,
    softmax,
)


def sample_reference(probabilities: np.ndarray, epsilon: float,
                     rng: np.random.Generator) -> tuple[int, bool]:
    """The numpy sampler sample_epsilon_greedy replaced (two draws, searchsorted)."""
    u_explore, u_pick = rng.random(2)
    n = probabilities.shape[0]
    if u_explore < epsilon:
        return min(int(u_pick * n), n - 1), True
    action = int(np.searchsorted(np.cumsum(probabilities), u_pick * probabilities.sum(),
                                 side="right"))
    return min(action, n - 1), False


@pytest.mark.parametrize("n", [1, 2, 7, 13])
def test_sampler_draws_what_the_numpy_sampler_drew(n):
    scene = np.random.default_rng(n)
    a, b = np.random.default_rng(7), np.random.default_rng(7)
    for _ in range(3000):
        pi = softmax(scene.normal(scale=3.0, size=n))
        pi[scene.random(n) < 0.2] = 0.0  # zero-probability actions are never drawn
        if pi.sum() == 0.0:
            continue
        epsilon = float(scene.choice([0.0, 0.05, 1.0]))
        got = sample_epsilon_greedy(pi, epsilon, a)
        assert got == sample_reference(pi, epsilon, b)
        assert got[1] or pi[got[0]] > 0.0
    assert a.random() == b.random()  # the same number of draws


def test_gibbs_kernel_matches_softmax_and_entropy():
    rng = np.random.default_rng(1)
    theta = rng.normal(scale=4.0, size=50)
    for strided in (False, True):
        t = np.repeat(theta, 2)[::2] if strided else theta
        for _ in range(100):
            f = rng.integers(0, 50, size=(int(rng.integers(1, 9)), int(rng.integers(1, 20))))
            pi, h = gibbs(t, f)
            want = softmax(theta[f].sum(axis=1))
            assert np.allclose(pi, want, rtol=1e-12, atol=1e-15)
            assert h == pytest.approx(entropy(want), rel=1e-12, abs=1e-15)
    for bad in ([[0, 50]], [[-1, 0]]):
        with pytest.raises(IndexError):
            gibbs(theta, np.array(bad))


def test_frozen_policy_acts_on_its_probabilities():
    rng = np.random.default_rng(2)
    policy = GibbsPolicy(rng.normal(size=30), epsilon=0.1)
    f = rng.integers(0, 30, size=(5, 4))
    counts = np.bincount([policy.act(f, rng) for _ in range(20000)], minlength=5)
    want = 0.9 * policy.probabilities(f) + 0.1 / 5
    assert np.allclose(counts / 20000, want, atol=0.015)
    decision = policy.last_decision
    assert np.allclose(decision.probabilities, policy.probabilities(f))
    assert decision.entropy == pytest.approx(entropy(policy.probabilities(f)))
    with pytest.raises(IndexError):
        policy.act(np.array([[0], [30]]), rng)
    with pytest.raises(ValueError):
        policy.act(np.array([0.5, 1.5]), rng)
    with pytest.raises(ValueError):
        policy.act(np.array([[0.5], [1.5]]), rng)


def test_uniform_policy():
    policy = UniformPolicy()
    rng = np.random.default_rng(3)
    actions = [policy.act(np.zeros((4, 2), dtype=np.int32), rng) for _ in range(4000)]
    assert np.all(np.abs(np.bincount(actions, minlength=4) / 4000 - 0.25) < 0.03)
    assert policy.last_decision.entropy == pytest.approx(math.log(4))
    assert np.array_equal(policy.last_decision.probabilities, np.full(4, 0.25))
    with pytest.raises(ValueError):
        policy.act(np.zeros((0, 2), dtype=int), rng)


def test_features_are_checked_cheaply_and_converted():
    f = np.arange(6, dtype=np.intp).reshape(2, 3)
    assert as_features(f) is f  # no copy at every decision
    assert as_features([[1, 2], [3, 4]]).dtype == np.intp
    assert as_features(np.ones((2, 2), dtype=np.uint8)).dtype == np.intp
    for bad in (np.zeros(3, dtype=int), np.zeros((2, 0), dtype=int), np.zeros((2, 2))):
        with pytest.raises(ValueError):
            as_features(bad)
