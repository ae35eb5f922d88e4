"""GraWoLF's original numpy step: the oracle for :func:`keepout.learning.grawolf._step_kernel`
and :func:`~keepout.learning.grawolf.act_kernel`."""

from __future__ import annotations

import math

import numpy as np

from keepout.learning.grawolf import LOG_FLOOR, GraWoLF, GraWoLFConfig, Variant
from keepout.learning.policy import Decision, as_features, sample_epsilon_greedy, softmax
from oracles.policy import entropy


def _row_sums(x: np.ndarray) -> np.ndarray:
    """Sum over the active tiles of each action (``phi_sa · v`` for every a)."""
    return np.add.reduce(x, axis=1)


class NumpyGraWoLF(GraWoLF):
    """A :class:`GraWoLF` that acts and steps in numpy, with its trace as a list of
    (row, coefficient): the same random draws as the compiled learner, the same actions,
    the same parameters to round-off."""

    def __init__(self, config: GraWoLFConfig) -> None:
        self._trace: list[tuple[np.ndarray, float]] = []
        super().__init__(config)

    def act_arguments(self) -> tuple | None:
        """None: no compiled decision, so a caller that would fuse one calls :meth:`act`."""
        return None

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        f = as_features(features)
        pi = softmax(_row_sums(self.theta[f]))
        h = entropy(pi)
        action, explored = sample_epsilon_greedy(pi, self.config.epsilon, rng)
        pending = self.pending
        if pending is not None:
            if pending.dt <= 0.0:
                raise ValueError("act() called again before observe() reported a duration")
            self.learn(pending.features, pending.action, pending.reward, pending.dt, f, action,
                       pending.time)
        self.start_step(f, Decision(action, pi, h, explored))
        return action

    def begin_episode(self) -> None:
        self._trace.clear()  # (a terminal step has cleared it already)
        super().begin_episode()

    def learning_step(self, f: np.ndarray, action: int, reward: float, dt: float,
                      next_f: np.ndarray | None, next_action: int | None,
                      time: float) -> tuple[float, bool, float, float]:
        """The step in numpy, the definition :func:`_step_kernel` is tested against."""
        cfg = self.config
        m = f.shape[1]
        t = self.updates
        discount = cfg.gamma ** dt
        phi = f[action]
        q_sa = float(np.add.reduce(self.w[phi]))
        target = reward
        if next_f is not None:
            target += discount * float(np.add.reduce(self.w[next_f[next_action]]))
        td = target - q_sa
        # Critic: accumulate, step, then decay the trace by the time this action took.
        self._trace.append((phi, 1.0))
        alpha = cfg.alpha(t) / m
        if len(self._trace) == 1:
            np.add.at(self.w, phi, alpha * td)
        else:
            idx = np.concatenate([row for row, _ in self._trace])
            coef = np.repeat([c for _, c in self._trace], [row.size for row, _ in self._trace])
            np.add.at(self.w, idx, alpha * td * coef)
        decay = cfg.lam * discount
        if next_f is None or decay == 0.0:
            self._trace.clear()
        else:
            self._trace = [(row, c * decay) for row, c in self._trace
                           if c * decay > cfg.trace_tolerance]
        # Actor: WoLF-chosen step along Eq. 6.4, with the updated critic.
        table = self.table
        rows = table[f]  # (n_actions, m, 4): w, theta, theta_bar, stamp
        q = _row_sums(rows[..., 0])
        theta = rows[..., 1]
        pi = softmax(_row_sums(theta))
        v = float(pi @ q)
        # theta_bar brought up to date; needed below in any case, to move theta lazily.
        bar = theta + (rows[..., 2] - theta) * np.exp(self.log_keep - rows[..., 3])
        if cfg.variant is Variant.WOLF:
            winning = v > float(softmax(_row_sums(bar)) @ q)
        else:
            winning = cfg.variant is Variant.SLOW
        delta = (cfg.delta_w if winning else cfg.delta_l)(t) / m
        step = (cfg.gamma ** time) * delta * pi * (q - v)
        flat = f.ravel()
        table[flat, 2] = bar.ravel()  # theta_bar brought up to date before theta moves
        table[flat, 3] = self.log_keep
        np.add.at(self.theta, flat, np.repeat(step, m))
        # Average parameters: theta_bar <- (1 - beta) theta_bar + beta theta, lazily.
        beta = cfg.beta(t)
        self.log_keep += math.log1p(-beta) if beta < 1.0 else LOG_FLOOR
        return float(td), bool(winning), delta, alpha
