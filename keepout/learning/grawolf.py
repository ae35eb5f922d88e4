"""GraWoLF (§6.2, Table 6.1): a Gibbs actor, a Sarsa(lambda) critic and a WoLF step size.

The rules, with ``phi_sa`` the sparse features of the pair (s, a):

* critic (Eq. 6.5-6.6): ``e <- e + phi_sa``; ``w <- w + alpha e (r + g Q_w(s', a') - Q_w(s, a))``
  with ``g = gamma ** dt`` for an action that lasted ``dt``; then ``e <- lam g e``, so that a
  trace entry reaches later states discounted by the time actually elapsed between them;
* actor (Eq. 6.4, not the transcribed Table 6.1 line whose ``sum_a pi f`` is identically
  zero): ``theta <- theta + gamma ** t * delta * sum_a phi_sa pi(s, a) f_w(s, a)`` with the
  advantage ``f_w(s, a) = Q_w(s, a) - sum_b pi(s, b) Q_w(s, b)`` (using the critic after its
  update) and ``t`` the time since the trial began;
* WoLF (Eq. 6.8): ``delta = delta_w`` when ``sum_a pi_theta Q_w > sum_a pi_theta_bar Q_w``,
  else ``delta_l``; then ``theta_bar <- (1 - beta) theta_bar + beta theta``. Fast always
  uses ``delta_l`` (the challenger's rule), Slow always ``delta_w``.

**Step sizes** (DESIGN.md): ``alpha`` and ``delta`` are divided by the number of active
tiles ``m`` of one state-action pair, so a step moves a value or a logit by about the stated
amount; :func:`effective_rates` is the one place this happens.

Everything is sparse: traces are kept as (indices, coefficient) rows, and the average
``theta_bar`` over the whole table is updated lazily — an index's average is brought up to
date only when it is read or its ``theta`` changes, using the running sum of
``log(1 - beta)`` — so a step costs O(actions x active tiles), not O(table size).
"""

from __future__ import annotations

import enum
import math
import os
from dataclasses import dataclass, field, replace

import numpy as np

from keepout.learning.persistence import load_checkpoint, require_arrays, save_checkpoint
from keepout.learning.policy import (
    Decision,
    GibbsPolicy,
    as_features,
    entropy,
    sample_epsilon_greedy,
    softmax,
)
from keepout.learning.schedules import Hyperbolic, constant

CHECKPOINT_FORMAT = "keepout.grawolf"
_LOG_FLOOR = -745.0  # log(1 - beta) for beta = 1: exp of it is 0 in float64


def _row_sums(x: np.ndarray) -> np.ndarray:
    """Sum over the active tiles of each action (``phi_sa · v`` for every a)."""
    return np.add.reduce(x, axis=1)


class Variant(enum.Enum):
    """Which step size the actor uses (§6.4)."""

    WOLF = "wolf"  #: delta_w when winning, delta_l when losing
    FAST = "fast"  #: always delta_l (also the challenger's fixed rate, §6.4.2)
    SLOW = "slow"  #: always delta_w


@dataclass(frozen=True)
class GraWoLFConfig:
    """One GraWoLF learner's parameters; schedules take the update count t (appendix A).

    Attributes:
        table_size: length of the parameter vectors (the tile coder's table size).
        gamma: discount per unit of ``dt`` (per second for robots, per move for games).
        lam: Sarsa trace parameter lambda.
        alpha: critic step size schedule, before division by the active tile count.
        delta_l: actor step when losing, before division by the active tile count.
        delta_w: actor step when winning, before division by the active tile count.
        beta: averaging rate of theta_bar.
        epsilon: probability of a uniformly random action at each decision.
        variant: WoLF, Fast or Slow.
        trace_tolerance: trace rows whose coefficient falls to this or below are dropped.
    """

    table_size: int
    gamma: float = 1.0
    lam: float = 0.0
    alpha: Hyperbolic = field(default_factory=lambda: constant(0.2))
    delta_l: Hyperbolic = field(default_factory=lambda: constant(0.16))
    delta_w: Hyperbolic = field(default_factory=lambda: constant(0.008))
    beta: Hyperbolic = field(default_factory=lambda: Hyperbolic(1.0, 1.0, 4.0))
    epsilon: float = 0.05
    variant: Variant = Variant.WOLF
    trace_tolerance: float = 1e-6

    def __post_init__(self) -> None:
        if self.table_size < 1:
            raise ValueError("table_size must be positive")
        if not 0.0 < self.gamma <= 1.0:
            raise ValueError("gamma must lie in (0, 1]")
        if not 0.0 <= self.lam <= 1.0:
            raise ValueError("lam must lie in [0, 1]")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError("epsilon must lie in [0, 1]")

    def to_dict(self) -> dict:
        return {
            "table_size": self.table_size, "gamma": self.gamma, "lam": self.lam,
            "alpha": self.alpha.to_dict(), "delta_l": self.delta_l.to_dict(),
            "delta_w": self.delta_w.to_dict(), "beta": self.beta.to_dict(),
            "epsilon": self.epsilon, "variant": self.variant.value,
            "trace_tolerance": self.trace_tolerance,
        }

    @classmethod
    def from_dict(cls, spec: dict) -> GraWoLFConfig:
        return cls(
            table_size=int(spec["table_size"]), gamma=float(spec["gamma"]),
            lam=float(spec["lam"]), alpha=Hyperbolic.from_dict(spec["alpha"]),
            delta_l=Hyperbolic.from_dict(spec["delta_l"]),
            delta_w=Hyperbolic.from_dict(spec["delta_w"]),
            beta=Hyperbolic.from_dict(spec["beta"]), epsilon=float(spec["epsilon"]),
            variant=Variant(spec["variant"]), trace_tolerance=float(spec["trace_tolerance"]),
        )


def keepout_config(table_size: int, variant: Variant = Variant.WOLF) -> GraWoLFConfig:
    """Appendix A, keepout: gamma 0.8 per second, lambda 0.5, epsilon 0.05 (§6.4.1)."""
    return GraWoLFConfig(
        table_size=table_size, gamma=0.8, lam=0.5,
        alpha=Hyperbolic(0.1, 1.0, 200_000.0), delta_l=Hyperbolic(200.0, 1.0, 20_000.0),
        delta_w=Hyperbolic(10.0, 1.0, 20_000.0), beta=Hyperbolic(1.0, 1.0, 300.0),
        epsilon=0.05, variant=variant,
    )


def goofspiel_config(table_size: int = 1_000_000,
                     variant: Variant = Variant.WOLF) -> GraWoLFConfig:
    """Appendix A, goofspiel: gamma 1, lambda 0, alpha 0.2, delta_l 0.16, delta_w 0.008."""
    return GraWoLFConfig(
        table_size=table_size, gamma=1.0, lam=0.0, alpha=constant(0.2),
        delta_l=constant(0.16), delta_w=constant(0.008), beta=Hyperbolic(1.0, 1.0, 4.0),
        epsilon=0.05, variant=variant,
    )


def challenger_config(config: GraWoLFConfig) -> GraWoLFConfig:
    """A challenger learns against a frozen policy at the fixed rate delta_l (§6.4.2)."""
    return replace(config, variant=Variant.FAST)


def effective_rates(alpha: float, delta: float, n_active: int) -> tuple[float, float]:
    """The tile-coding convention: stated rates divided by the active tiles per pair."""
    return alpha / n_active, delta / n_active


@dataclass(frozen=True)
class Update:
    """One learning step, for logging.

    Attributes:
        td_error: r + gamma^dt Q(s', a') - Q(s, a), before the critic moved.
        winning: whether the WoLF test (Eq. 6.8) held; for Fast always False, Slow True.
        delta: the actor step used, after division by the active tiles.
        alpha: the critic step used, after division by the active tiles.
    """

    td_error: float
    winning: bool
    delta: float
    alpha: float


@dataclass(frozen=True)
class LearnerStats:
    """Counters the trainer logs.

    Attributes:
        updates: learning steps so far (the t of every schedule).
        winning_updates: steps that used delta_w.
    """

    updates: int
    winning_updates: int

    @property
    def winning_fraction(self) -> float:
        """Fraction of updates that used the winning rate delta_w (0 before any)."""
        return self.winning_updates / self.updates if self.updates else 0.0


class GraWoLF:
    """A GraWoLF learner over sparse features, driven one decision at a time.

    Per trial::

        learner.begin_episode()
        a = learner.act(features, rng)        # features: (n_actions, n_active) indices
        learner.observe(reward, dt)           # any number of times while a runs
        a = learner.act(next_features, rng)   # learns from the finished step, then chooses
        ...
        learner.observe(reward, dt, done=True)  # terminal: learns with no bootstrap

    ``observe`` accumulates ``reward`` discounted by the time already spent in the action
    (``gamma ** elapsed``) and adds ``dt`` (seconds, or moves) to the action's duration.
    """

    def __init__(self, config: GraWoLFConfig) -> None:
        self.config = config
        n = config.table_size
        # One row per table entry holding w, theta, theta_bar and its stamp, so that one
        # gather of the active rows fetches all four from the same cache line: the step is
        # bound by random memory access into a large table, not by arithmetic.
        self._table = np.zeros((n, 4))
        self.w = self._table[:, 0]
        self.theta = self._table[:, 1]
        self._bar = self._table[:, 2]  # theta_bar as of the stamp below, per index
        self._bar_stamp = self._table[:, 3]  # _log_keep when _bar was last brought up to date
        self._log_keep = 0.0  # sum over updates of log(1 - beta)
        self.updates = 0
        self.winning_updates = 0
        self.last_decision: Decision | None = None
        self.last_update: Update | None = None
        self.extra: dict = {}  # the ``extra`` header of the checkpoint this was loaded from
        self._trace: list[tuple[np.ndarray, float]] = []
        self._clear_episode()

    # ----------------------------------------------------------------- policy and values
    def probabilities(self, features: np.ndarray) -> np.ndarray:
        """pi_theta(s, ·) for one decision's features."""
        return softmax(self.theta[as_features(features)].sum(axis=1))

    def values(self, features: np.ndarray) -> np.ndarray:
        """Q_w(s, ·) for one decision's features."""
        return self.w[as_features(features)].sum(axis=1)

    def average_theta(self, indices: np.ndarray) -> np.ndarray:
        """theta_bar at ``indices`` (any shape), brought up to date without changing state."""
        keep = np.exp(self._log_keep - self._bar_stamp[indices])
        theta = self.theta[indices]
        return theta + (self._bar[indices] - theta) * keep

    def average_probabilities(self, features: np.ndarray) -> np.ndarray:
        """pi_theta_bar(s, ·), the average policy the WoLF test compares against."""
        return softmax(self.average_theta(as_features(features)).sum(axis=1))

    def frozen(self) -> GibbsPolicy:
        """A snapshot of the current actor that no longer learns (same exploration)."""
        return GibbsPolicy(self.theta, self.config.epsilon)

    def stats(self) -> LearnerStats:
        return LearnerStats(self.updates, self.winning_updates)

    # ----------------------------------------------------------------- episode interface
    def begin_episode(self) -> None:
        """Start a trial: clear traces, the trial clock and any unfinished step."""
        self._clear_episode()

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        """Choose an action in the state described by ``features``; learn from the last step.

        The previous action's step (if ``observe`` was called since it) is learnt now, with
        the chosen action as Sarsa's a'.
        """
        f = as_features(features)
        pi = softmax(_row_sums(self.theta[f]))
        action, explored = sample_epsilon_greedy(pi, self.config.epsilon, rng)
        if self._features is not None:
            if self._pending_dt <= 0.0:
                raise ValueError("act() called again before observe() reported a duration")
            self.learn(self._features, self._action, self._pending_reward, self._pending_dt,
                       f, action, self._time)
            self._time += self._pending_dt
        self._features, self._action = f, action
        self._pending_reward, self._pending_dt = 0.0, 0.0
        self.last_decision = Decision(action, pi, entropy(pi), explored)
        return action

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """Report reward and elapsed time ``dt`` > 0 since the last call; ``done`` ends a trial."""
        if self._features is None:
            raise ValueError("observe() called with no action in progress; call act() first")
        if dt <= 0.0:
            raise ValueError(f"dt must be positive, got {dt}")
        self._pending_reward += self.config.gamma ** self._pending_dt * float(reward)
        self._pending_dt += float(dt)
        if done:
            self.learn(self._features, self._action, self._pending_reward, self._pending_dt,
                       None, None, self._time)
            self._clear_episode()

    def _clear_episode(self) -> None:
        self._trace.clear()
        self._features: np.ndarray | None = None
        self._action = -1
        self._pending_reward = 0.0
        self._pending_dt = 0.0
        self._time = 0.0

    # ----------------------------------------------------------------- the learning step
    def learn(self, features: np.ndarray, action: int, reward: float, dt: float,
              next_features: np.ndarray | None, next_action: int | None,
              time: float) -> Update:
        """One GraWoLF step for the transition (s, a, r, dt, s', a'); s' None if terminal.

        ``time`` is the trial time at s (the t of gamma^t in Eq. 6.4). The episode interface
        calls this; it is public so that reference tests and batch drivers can too.
        """
        cfg = self.config
        f = as_features(features)
        m = f.shape[1]
        t = self.updates
        discount = cfg.gamma ** dt
        phi = f[action]
        q_sa = float(np.add.reduce(self.w[phi]))
        target = reward
        if next_features is not None:
            next_phi = as_features(next_features)[next_action]
            target += discount * float(np.add.reduce(self.w[next_phi]))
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
        if next_features is None or decay == 0.0:
            self._trace.clear()
        else:
            self._trace = [(row, c * decay) for row, c in self._trace
                           if c * decay > cfg.trace_tolerance]
        # Actor: WoLF-chosen step along Eq. 6.4, with the updated critic.
        rows = self._table[f]  # (n_actions, m, 4): w, theta, theta_bar, stamp
        q = _row_sums(rows[..., 0])
        theta = rows[..., 1]
        pi = softmax(_row_sums(theta))
        v = float(pi @ q)
        # theta_bar brought up to date; needed below in any case, to move theta lazily.
        bar = theta + (rows[..., 2] - theta) * np.exp(self._log_keep - rows[..., 3])
        if cfg.variant is Variant.WOLF:
            winning = v > float(softmax(_row_sums(bar)) @ q)
        else:
            winning = cfg.variant is Variant.SLOW
        delta = (cfg.delta_w if winning else cfg.delta_l)(t) / m
        step = (cfg.gamma ** time) * delta * pi * (q - v)
        flat = f.ravel()
        self._bar[flat] = bar.ravel()  # theta_bar brought up to date before theta moves
        self._bar_stamp[flat] = self._log_keep
        np.add.at(self.theta, flat, np.repeat(step, m))
        # Average parameters: theta_bar <- (1 - beta) theta_bar + beta theta, lazily.
        beta = cfg.beta(t)
        self._log_keep += math.log1p(-beta) if beta < 1.0 else _LOG_FLOOR
        self.updates += 1
        self.winning_updates += int(winning)
        self.last_update = Update(float(td), bool(winning), delta, alpha)
        return self.last_update

    # ----------------------------------------------------------------- persistence
    def save(self, path: str | os.PathLike, extra: dict | None = None) -> None:
        """Write parameters, counters and configuration (not the trial in progress).

        ``extra`` is stored verbatim in the JSON header, e.g. the tile coder's ``to_dict()``.
        The lazily-averaged theta_bar is stored as it is held (values, stamps and the running
        log-sum), so a loaded learner continues bit for bit as the saved one would have.
        """
        header = {"config": self.config.to_dict(), "updates": self.updates,
                  "winning_updates": self.winning_updates, "log_keep": self._log_keep,
                  "extra": extra or {}}
        save_checkpoint(path, CHECKPOINT_FORMAT, header,
                        {"w": self.w, "theta": self.theta, "theta_bar_lazy": self._bar,
                         "theta_bar_stamp": self._bar_stamp})

    @classmethod
    def load(cls, path: str | os.PathLike, table_size: int | None = None) -> GraWoLF:
        """Read a checkpoint; ``table_size`` (if given) must match the stored one."""
        header, arrays = load_checkpoint(path, CHECKPOINT_FORMAT)
        try:
            config = GraWoLFConfig.from_dict(header["config"])
            updates, winning = int(header["updates"]), int(header["winning_updates"])
            log_keep = float(header["log_keep"])
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(f"{path}: malformed GraWoLF header ({error})") from error
        if table_size is not None and table_size != config.table_size:
            raise ValueError(f"{path}: table size {config.table_size}, expected {table_size}")
        n = config.table_size
        require_arrays(path, arrays, {"w": (n,), "theta": (n,), "theta_bar_lazy": (n,),
                                      "theta_bar_stamp": (n,)})
        learner = cls(config)
        learner.w[:] = arrays["w"]
        learner.theta[:] = arrays["theta"]
        learner._bar[:] = arrays["theta_bar_lazy"]
        learner._bar_stamp[:] = arrays["theta_bar_stamp"]
        learner._log_keep = log_keep
        learner.updates, learner.winning_updates = updates, winning
        learner.extra = header.get("extra", {})
        return learner
