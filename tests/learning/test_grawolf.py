"""GraWoLF: worked numbers, finite differences, a tiny semi-MDP, and a dense reference."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from oracles.grawolf import NumpyGraWoLF

from keepout.learning.grawolf import (
    GraWoLF,
    GraWoLFConfig,
    Variant,
    challenger_config,
    effective_rates,
    goofspiel_config,
    keepout_config,
)
from keepout.learning.schedules import Hyperbolic, constant


def config(**kw) -> GraWoLFConfig:
    base = GraWoLFConfig(table_size=64, gamma=0.8, lam=0.0, alpha=constant(0.5),
                         delta_l=constant(0.4), delta_w=constant(0.1),
                         beta=Hyperbolic(1.0, 1.0, 3.0), epsilon=0.0)
    return replace(base, **kw)


def test_zero_weights_give_the_uniform_policy():
    learner = GraWoLF(keepout_config(1024))
    features = np.random.default_rng(0).integers(0, 1024, size=(7, 16))
    pi = learner.probabilities(features)
    assert np.allclose(pi, 1 / 7)
    rng = np.random.default_rng(1)
    actions = []
    for _ in range(7000):
        learner.begin_episode()
        actions.append(learner.act(features, rng))
    counts = np.bincount(actions, minlength=7)
    assert np.all(np.abs(counts / 7000 - 1 / 7) < 0.02)
    assert learner.last_decision.entropy == pytest.approx(math.log(7))


@pytest.mark.parametrize("m", [1, 4, 16])
def test_step_sizes_are_divided_by_the_active_tiles(m):
    # One terminal step with reward 1 moves Q(s, a) by alpha * td = 0.5, whatever m is.
    learner = GraWoLF(config(variant=Variant.FAST))
    features = np.arange(2 * m).reshape(2, m)
    learner.learn(features, 0, 1.0, 1.0, None, None, 0.0)
    assert learner.values(features)[0] == pytest.approx(0.5)
    # Actor: logit of a moves by delta * pi(a) * f(a) = 0.4 * 0.5 * 0.25.
    logits = learner.theta[features].sum(axis=1)
    assert logits[0] == pytest.approx(0.4 * 0.5 * 0.25)
    assert logits[1] == pytest.approx(-0.4 * 0.5 * 0.25)
    assert effective_rates(0.5, 0.4, m) == (0.5 / m, 0.4 / m)


def test_policy_step_matches_finite_differences_of_expected_value():
    rng = np.random.default_rng(3)
    learner = GraWoLF(config(alpha=constant(0.0), delta_l=constant(1.0), variant=Variant.FAST,
                             table_size=200))
    learner.theta[:] = rng.normal(size=200)
    learner.w[:] = rng.normal(size=200)
    features = rng.choice(200, size=(5, 6), replace=False)  # 5 actions, 6 tiles, no overlap
    m = features.shape[1]

    def expected_value(theta: np.ndarray) -> float:
        logits = theta[features].sum(axis=1)
        pi = np.exp(logits - logits.max())
        pi /= pi.sum()
        return float(pi @ learner.w[features].sum(axis=1))

    eps = 1e-6
    grad = np.zeros(200)
    for i in np.unique(features):
        plus, minus = learner.theta.copy(), learner.theta.copy()
        plus[i] += eps
        minus[i] -= eps
        grad[i] = (expected_value(plus) - expected_value(minus)) / (2 * eps)
    before = learner.theta.copy()
    learner.learn(features, 2, 0.0, 1.0, None, None, 0.0)  # alpha = 0: critic unchanged
    step = (learner.theta - before) / (1.0 / m)
    assert np.allclose(step, grad, atol=1e-7)
    assert np.abs(grad).max() > 1e-3  # the test is not vacuous


def test_gamma_to_the_trial_time_scales_the_policy_step():
    a, b = GraWoLF(config(variant=Variant.FAST)), GraWoLF(config(variant=Variant.FAST))
    features = np.array([[0, 1], [2, 3]])
    a.learn(features, 0, 1.0, 1.0, None, None, 0.0)
    b.learn(features, 0, 1.0, 1.0, None, None, 2.5)
    assert np.allclose(b.theta, 0.8**2.5 * a.theta)


def test_trace_decays_by_the_duration_actually_elapsed():
    # Worked by hand: A (0.5 s) -> B (1.0 s) -> end with reward 1, lambda = 1, alpha = 1.
    # The TD error 1 at B reaches A through lambda * gamma^0.5 (A's duration), not gamma^1.
    learner = GraWoLF(config(lam=1.0, alpha=constant(1.0), delta_l=constant(0.0),
                             delta_w=constant(0.0)))
    a_feat, b_feat = np.array([[0]]), np.array([[1]])
    rng = np.random.default_rng(0)
    learner.begin_episode()
    learner.act(a_feat, rng)
    learner.observe(0.0, 0.5)
    learner.act(b_feat, rng)
    learner.observe(0.0, 0.4)
    learner.observe(1.0, 0.6, done=True)
    # Reward 1 arrived after 0.4 s of B's 1.0 s: discounted by 0.8^0.4.
    assert learner.w[1] == pytest.approx(0.8**0.4)
    assert learner.w[0] == pytest.approx(0.8**0.5 * 0.8**0.4)
    assert learner.updates == 2


def tiny_smdp_episode(learner: GraWoLF, rng: np.random.Generator, m: int) -> None:
    """S0: a0 -> end, reward 1; a1 -> S1 after 2 s. S1: one action, reward 2 w.p. 1/2, 0.5 s."""
    s0 = np.arange(2 * m).reshape(2, m)
    s1 = np.arange(2 * m, 3 * m).reshape(1, m)
    learner.begin_episode()
    if learner.act(s0, rng) == 0:
        learner.observe(1.0, 1.0, done=True)
        return
    learner.observe(0.0, 2.0)
    learner.act(s1, rng)
    learner.observe(2.0 * (rng.random() < 0.5), 0.5, done=True)


@pytest.mark.parametrize("lam,m", [(0.0, 1), (0.6, 3)])
def test_critic_converges_to_the_known_values_of_a_tiny_semi_mdp(lam, m):
    # The policy is held uniform (delta = 0), so Q is the uniform policy's value:
    # Q(S1) = 1, Q(S0, a1) = gamma^2 * 1 = 0.64, Q(S0, a0) = 1.
    learner = GraWoLF(config(lam=lam, alpha=Hyperbolic(0.5, 1.0, 40.0),
                             delta_l=constant(0.0), delta_w=constant(0.0), epsilon=0.0))
    rng = np.random.default_rng(5)
    for _ in range(4000):
        tiny_smdp_episode(learner, rng, m)
    q0 = learner.values(np.arange(2 * m).reshape(2, m))
    q1 = learner.values(np.arange(2 * m, 3 * m).reshape(1, m))
    assert q0 == pytest.approx([1.0, 0.64], abs=0.05)
    assert q1 == pytest.approx([1.0], abs=0.05)


def test_actor_learns_the_better_action_of_the_tiny_semi_mdp():
    learner = GraWoLF(config(lam=0.5, alpha=constant(0.2), delta_l=constant(0.5),
                             delta_w=constant(0.1), epsilon=0.05))
    rng = np.random.default_rng(6)
    for _ in range(1500):
        tiny_smdp_episode(learner, rng, 2)
    assert learner.probabilities(np.arange(4).reshape(2, 2))[0] > 0.9


class DenseGraWoLF:
    """Reference: the rules of the module docstring on dense vectors, theta_bar eagerly."""

    def __init__(self, cfg: GraWoLFConfig) -> None:
        self.cfg = cfg
        n = cfg.table_size
        self.w, self.theta, self.bar, self.e = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
        self.t = 0

    def phi(self, row: np.ndarray) -> np.ndarray:
        return np.bincount(row, minlength=self.cfg.table_size).astype(float)

    def learn(self, f, a, r, dt, f2, a2, time):
        cfg, m, t = self.cfg, f.shape[1], self.t
        g = cfg.gamma**dt
        target = r + (g * self.w @ self.phi(f2[a2]) if f2 is not None else 0.0)
        td = target - self.w @ self.phi(f[a])
        self.e += self.phi(f[a])
        self.w += cfg.alpha(t) / m * td * self.e
        self.e *= cfg.lam * g if f2 is not None else 0.0
        phis = np.array([self.phi(row) for row in f])
        q = phis @ self.w

        def pi_of(theta):
            z = np.exp(phis @ theta - (phis @ theta).max())
            return z / z.sum()

        pi = pi_of(self.theta)
        v = pi @ q
        if cfg.variant is Variant.WOLF:
            winning = v > pi_of(self.bar) @ q
        else:
            winning = cfg.variant is Variant.SLOW
        delta = (cfg.delta_w if winning else cfg.delta_l)(t) / m
        self.theta += cfg.gamma**time * delta * (phis.T @ (pi * (q - v)))
        beta = cfg.beta(t)
        self.bar = (1 - beta) * self.bar + beta * self.theta
        self.t += 1


@pytest.mark.parametrize("variant", list(Variant))
def test_sparse_lazy_learner_matches_the_dense_reference(variant):
    cfg = config(table_size=40, lam=0.7, variant=variant, trace_tolerance=0.0,
                 alpha=Hyperbolic(0.3, 1.0, 50.0), delta_l=Hyperbolic(0.6, 1.0, 30.0),
                 delta_w=Hyperbolic(0.15, 1.0, 30.0), beta=Hyperbolic(1.0, 1.0, 5.0))
    fast, ref = GraWoLF(cfg), DenseGraWoLF(cfg)
    rng = np.random.default_rng(11)
    for _ in range(30):
        time, f = 0.0, rng.integers(0, 40, size=(3, 4))  # collisions and repeats included
        a = int(rng.integers(3))
        for step in range(int(rng.integers(1, 6))):
            dt, r = float(rng.uniform(0.1, 1.0)), float(rng.normal())
            terminal = step == 4 or rng.random() < 0.2
            f2 = None if terminal else rng.integers(0, 40, size=(int(rng.integers(2, 5)), 4))
            a2 = None if terminal else int(rng.integers(f2.shape[0]))
            fast.learn(f, a, r, dt, f2, a2, time)
            ref.learn(f, a, r, dt, f2, a2, time)
            if terminal:
                break
            time, f, a = time + dt, f2, a2
    assert np.allclose(fast.w, ref.w, atol=1e-12)
    assert np.allclose(fast.theta, ref.theta, atol=1e-12)
    assert np.allclose(fast.average_theta(np.arange(40)), ref.bar, atol=1e-12)


def test_wolf_uses_the_winning_rate_when_ahead_of_the_average_policy():
    learner = GraWoLF(config())
    features = np.array([[0], [1]])
    learner.w[:2] = [1.0, 0.0]
    learner.theta[:2] = [2.0, 0.0]  # current policy favours the better action...
    learner.table[:2, 2] = [0.0, 0.0]  # ...the average does not: winning
    learner.table[:, 3] = learner.log_keep
    learner.learn(features, 0, 1.0, 1.0, None, None, 0.0)
    assert learner.last_update.winning and learner.last_update.delta == pytest.approx(0.1)
    assert learner.stats().winning_fraction == 1.0
    learner.theta[:2] = [-2.0, 0.0]
    learner.table[:2, 2] = [0.0, 0.0]
    learner.learn(features, 0, 1.0, 1.0, None, None, 0.0)
    assert not learner.last_update.winning and learner.last_update.delta == pytest.approx(0.4)
    assert learner.stats().winning_fraction == 0.5


def test_episode_interface_rules():
    learner = GraWoLF(config())
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError):
        learner.observe(1.0, 0.1)
    learner.begin_episode()
    learner.act(np.array([[0], [1]]), rng)
    with pytest.raises(ValueError):
        learner.act(np.array([[0], [1]]), rng)  # no duration reported
    with pytest.raises(ValueError):
        learner.observe(0.0, 0.0)
    with pytest.raises(ValueError):
        learner.act(np.array([0.5, 1.5]), rng)


def test_observe_frames_is_observe_frame_by_frame_to_the_bit():
    """A run of frames reported at once (the trainer's compiled runs) adds the same times in
    the same order as one observe per frame: 7 frames of 1/30 s sum to another float than
    6/30 + 1/30 does, and a reward is discounted by the time before its frame."""
    features = [np.array([[0, 1], [2, 3], [4, 5]]), np.array([[1, 2], [3, 4], [5, 6]])]
    learners = [GraWoLF(config(lam=0.5, initial_weight=0.1)) for _ in range(2)]
    for runs in ([7, 2], [6, 11, 1]):
        for learner in learners:
            learner.begin_episode()
        rngs = [np.random.default_rng(3), np.random.default_rng(3)]
        for k, frames in enumerate(runs):
            done, reward = k == len(runs) - 1, 0.5 * (k + 1)
            for way, learner in enumerate(learners):
                learner.act(features[k % 2], rngs[way])
                if way:
                    learner.observe_frames(frames, reward, 1 / 30, done)
                    continue
                for _ in range(frames - 1):
                    learner.observe(0.0, 1 / 30)
                learner.observe(reward, 1 / 30, done)
            if not done:  # the same time and reward so far, to the bit
                assert learners[0].pending[1:] == learners[1].pending[1:]
        assert learners[0].table.tobytes() == learners[1].table.tobytes()
        assert learners[0].fingerprint() == learners[1].fingerprint()
    with pytest.raises(ValueError, match="frames must be at least 1"):
        learners[0].begin_episode()
        learners[0].act(features[0], np.random.default_rng(0))
        learners[0].observe_frames(0, 0.0, 1 / 30)


def test_same_seed_same_run():
    runs = []
    for _ in range(2):
        learner, rng = GraWoLF(config(epsilon=0.1)), np.random.default_rng(9)
        for _ in range(200):
            tiny_smdp_episode(learner, rng, 2)
        runs.append((learner.w.copy(), learner.theta.copy()))
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


def test_presets_follow_the_appendix():
    k = keepout_config(100)
    assert (k.lam, k.gamma, k.epsilon) == (0.5, 0.8, 0.05)
    assert k.alpha(200_000) == pytest.approx(0.05) and k.delta_l(0) == 200.0
    assert k.delta_w(20_000) == pytest.approx(5.0) and k.beta(300) == pytest.approx(0.5)
    g = goofspiel_config()
    assert (g.lam, g.alpha(10**6), g.delta_l(5), g.delta_w(5)) == (0.0, 0.2, 0.16, 0.008)
    assert g.beta(4) == pytest.approx(0.5) and g.table_size == 1_000_000
    assert challenger_config(k).variant is Variant.FAST


def random_features(rng: np.random.Generator, table_size: int, m: int) -> np.ndarray:
    """2-6 actions of m indices, some repeated within a row (np.add.at accumulates them)."""
    f = rng.integers(0, table_size, size=(int(rng.integers(2, 7)), m))
    repeated = rng.random(f.shape[0]) < 0.3
    f[repeated, -1] = f[repeated, 0]
    return f


@pytest.mark.parametrize("cfg", [
    keepout_config(256),
    # The trace never decays, so it must grow; a small alpha keeps lambda = 1 stable.
    config(table_size=1024, lam=1.0, gamma=1.0, alpha=constant(0.05)),
    config(lam=0.7, variant=Variant.FAST, epsilon=0.2),
    config(lam=0.3, variant=Variant.SLOW, alpha=Hyperbolic(0.3, 1.0, 50.0)),
], ids=["keepout", "lam1", "fast", "slow"])
def test_compiled_step_matches_the_numpy_reference(cfg):
    m = 8 if cfg.lam == 1.0 else 4
    fast, ref = GraWoLF(cfg), NumpyGraWoLF(cfg)
    rng_fast, rng_ref, scene = (np.random.default_rng(s) for s in (3, 3, 4))
    for learner in (fast, ref):
        learner.begin_episode()
    for _ in range(400):
        f = random_features(scene, cfg.table_size, m)
        assert fast.act(f, rng_fast) == ref.act(f, rng_ref)
        assert fast.last_decision.explored == ref.last_decision.explored
        # Round-off only: exp and the order of sums differ in the last bits.
        assert np.allclose(fast.last_decision.probabilities, ref.last_decision.probabilities,
                           rtol=0.0, atol=1e-12)
        assert fast.last_decision.entropy == pytest.approx(ref.last_decision.entropy, abs=1e-12)
        for _ in range(int(scene.integers(1, 4))):
            reward, dt = float(scene.normal()), float(scene.uniform(0.05, 1.0))
            done = scene.random() < (0.002 if cfg.lam == 1.0 else 0.1)
            fast.observe(reward, dt, done)
            ref.observe(reward, dt, done)
            if done:
                break
        if done:
            fast.begin_episode()
            ref.begin_episode()
    assert fast.stats() == ref.stats() and fast.updates > 300
    if cfg.variant is Variant.WOLF:  # both rates were used
        assert 0 < fast.winning_updates < fast.updates
    assert fast.last_update.winning == ref.last_update.winning
    assert fast.last_update.td_error == pytest.approx(ref.last_update.td_error,
                                                      rel=1e-10, abs=1e-12)
    idx = np.arange(cfg.table_size)
    assert np.abs(fast.w).max() > 0.01 and np.abs(fast.theta).max() > 0.01  # not vacuous
    assert np.allclose(fast.w, ref.w, rtol=1e-10, atol=1e-12)
    assert np.allclose(fast.theta, ref.theta, rtol=1e-10, atol=1e-12)
    assert np.allclose(fast.average_theta(idx), ref.average_theta(idx), rtol=1e-10, atol=1e-12)
    if cfg.lam == 1.0:
        assert fast._trace_idx.size > 1024  # the trace outgrew its first capacity


def test_compiled_step_matches_the_reference_through_learn():
    cfg = config(table_size=40, lam=0.7, alpha=Hyperbolic(0.3, 1.0, 50.0),
                 delta_l=Hyperbolic(0.6, 1.0, 30.0), delta_w=Hyperbolic(0.15, 1.0, 30.0))
    fast, ref = GraWoLF(cfg), NumpyGraWoLF(cfg)
    rng = np.random.default_rng(12)
    f, time = random_features(rng, 40, 3), 0.0
    for _ in range(200):
        a = int(rng.integers(f.shape[0]))
        terminal = rng.random() < 0.15
        f2 = None if terminal else random_features(rng, 40, 3)
        a2 = None if terminal else int(rng.integers(f2.shape[0]))
        dt, r = int(rng.integers(1, 3)), int(rng.integers(-1, 2))  # ints are accepted too
        got, want = fast.learn(f, a, r, dt, f2, a2, time), ref.learn(f, a, r, dt, f2, a2, time)
        assert (got.winning, got.delta, got.alpha) == (want.winning, want.delta, want.alpha)
        assert got.td_error == pytest.approx(want.td_error, rel=1e-10, abs=1e-12)
        f, time = (random_features(rng, 40, 3), 0.0) if terminal else (f2, time + dt)
    assert np.allclose(fast.w, ref.w, rtol=1e-10, atol=1e-12)
    assert np.allclose(fast.theta, ref.theta, rtol=1e-10, atol=1e-12)
    idx = np.arange(40)
    assert np.allclose(fast.average_theta(idx), ref.average_theta(idx), rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("learner_class", [GraWoLF, NumpyGraWoLF])
def test_indices_outside_the_table_raise(learner_class):
    learner = learner_class(config(table_size=8))
    rng = np.random.default_rng(0)
    with pytest.raises(IndexError):
        learner.act(np.array([[0], [8]]), rng)
    with pytest.raises(IndexError):
        learner.learn(np.array([[0], [1]]), 0, 1.0, 1.0, np.array([[9]]), 0, 0.0)
    with pytest.raises(IndexError):
        learner.learn(np.array([[0], [1]]), 2, 1.0, 1.0, None, None, 0.0)
