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

**Step sizes** (docs/design.md): ``alpha`` and ``delta`` are divided by the number of active
tiles ``m`` of one state-action pair, so a step moves a value or a logit by about the stated
amount; :func:`effective_rates` is the one place this happens.

Everything is sparse: traces are kept as (indices, coefficient) rows, and the average
``theta_bar`` over the whole table is updated lazily — an index's average is brought up to
date only when it is read or its ``theta`` changes, using the running sum of
``log(1 - beta)`` — so a step costs O(actions x active tiles), not O(table size).

**Speed**: a learner decides every tenth of a second of every simulated robot, so a step is
one compiled call of :func:`_step_kernel`, with the trace held in preallocated arrays. The
tests hold it to the original numpy step (``tests/oracles/grawolf.py``), which takes the same
random draws, so the two choose the same actions and agree to round-off.
"""

from __future__ import annotations

import enum
import math
import os
import sys
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numba
import numpy as np

from keepout.learning.persistence import load_checkpoint, require_arrays, save_checkpoint
from keepout.learning.policy import (
    Decision,
    GibbsPolicy,
    as_features,
    gibbs,
    softmax,
)
from keepout.learning.schedules import Hyperbolic, constant

CHECKPOINT_FORMAT = "keepout.grawolf"
LOG_FLOOR = -745.0  # log(1 - beta) for beta = 1: exp of it is 0 in float64
_LOG_TINY = math.log(sys.float_info.min)  # exp below this is subnormal, ~10x slower on x86
_TRACE_CAPACITY = 1024  # initial trace entries of the fast path; grown when a step needs more
_NO_FEATURES = np.zeros((0, 0), dtype=np.intp)  # the fast step's s' when s is terminal


@numba.njit(cache=True)
def _check(features: np.ndarray, action: int, table_size: int) -> None:
    """Raise for an action or index the step would read out of bounds (numba checks none)."""
    if action < 0 or action >= features.shape[0]:
        raise IndexError("action outside the features' rows")
    for i in features.flat:
        if i < 0 or i >= table_size:
            raise IndexError("feature index outside the parameter table")


@numba.njit(cache=True)
def _rate(schedule: np.ndarray, t: int) -> float:
    """:meth:`Hyperbolic.__call__` of a ``(numerator, base, per)`` row, compiled."""
    return schedule[0] / (schedule[1] + t / schedule[2])


@numba.njit(cache=True)
def _step_kernel(table: np.ndarray, trace_idx: np.ndarray, trace_coef: np.ndarray,
                 n_trace: int, log_keep: float, t: int, schedules: np.ndarray, gamma: float,
                 lam: float, tolerance: float, wolf_test: bool, always_winning: bool,
                 features: np.ndarray, action: int, next_features: np.ndarray,
                 next_action: int, bootstrap: bool, reward: float, dt: float,
                 time: float) -> tuple[int, float, float, bool, float, float]:
    """One GraWoLF step on the table in place, as one compiled call (the numpy step the
    tests hold it to is ``tests/oracles/grawolf.py``).

    Returns ``(trace length, log_keep, td, winning, delta, alpha)``. The trace holds one
    entry per index of every traced row, with that row's coefficient, oldest first: the
    reference's ``np.add.at`` over it is this loop in the same order, and dropping a row is
    dropping its entries. ``schedules`` rows are alpha, delta_w, delta_l and beta as
    ``(numerator, base, per)``; ``wolf_test`` is False for Fast and Slow, whose outcome is
    ``always_winning``.
    """
    n_actions, m = features.shape
    _check(features, action, table.shape[0])
    discount = gamma ** dt
    target = reward
    if bootstrap:
        _check(next_features, next_action, table.shape[0])
        q_next = 0.0
        for i in next_features[next_action]:
            q_next += table[i, 0]
        target += discount * q_next
    q_sa = 0.0
    for i in features[action]:
        q_sa += table[i, 0]
    td = target - q_sa
    # Critic: accumulate, step, then decay the trace by the time this action took.
    trace_idx[n_trace:n_trace + m] = features[action]
    trace_coef[n_trace:n_trace + m] = 1.0
    n_trace += m
    alpha = _rate(schedules[0], t) / m
    critic_step = alpha * td
    decay = lam * discount
    keep = bootstrap and decay != 0.0  # else the trace ends here
    kept = 0
    for k in range(n_trace):  # step, then decay, dropping rows that fall to the tolerance
        table[trace_idx[k], 0] += critic_step * trace_coef[k]
        c = trace_coef[k] * decay
        if keep and c > tolerance:
            trace_idx[kept], trace_coef[kept] = trace_idx[k], c
            kept += 1
    n_trace = kept
    # Actor: WoLF-chosen step along Eq. 6.4, with the updated critic.
    weight = np.empty((n_actions, m))  # of theta_bar as of its stamp, in the average now
    for a in range(n_actions):
        for j in range(m):
            weight[a, j] = log_keep - table[features[a, j], 3]
    for a in range(n_actions):  # a loop of exp alone runs fastest
        for j in range(m):
            lag = weight[a, j]  # a subnormal weight is lost against theta, and slow: use 0
            weight[a, j] = math.exp(lag) if lag > _LOG_TINY else 0.0
    q, logits, bar_logits = np.empty(n_actions), np.empty(n_actions), np.empty(n_actions)
    bar = np.empty((n_actions, m))
    for a in range(n_actions):
        q_a = logit = bar_logit = 0.0
        for j in range(m):
            i = features[a, j]
            theta = table[i, 1]
            bar[a, j] = theta + (table[i, 2] - theta) * weight[a, j]
            q_a += table[i, 0]
            logit += theta
            bar_logit += bar[a, j]
        q[a], logits[a], bar_logits[a] = q_a, logit, bar_logit
    pi = softmax(logits)
    v = 0.0
    for a in range(n_actions):
        v += pi[a] * q[a]
    winning = always_winning
    if wolf_test:
        pi_bar = softmax(bar_logits)
        v_bar = 0.0
        for a in range(n_actions):
            v_bar += pi_bar[a] * q[a]
        winning = v > v_bar
    delta = _rate(schedules[1] if winning else schedules[2], t) / m
    scale = gamma ** time * delta
    for a in range(n_actions):  # theta_bar brought up to date before theta moves
        for j in range(m):
            table[features[a, j], 2] = bar[a, j]
            table[features[a, j], 3] = log_keep
    for a in range(n_actions):
        actor_step = scale * pi[a] * (q[a] - v)
        for j in range(m):
            table[features[a, j], 1] += actor_step
    # Average parameters: theta_bar <- (1 - beta) theta_bar + beta theta, lazily.
    beta = _rate(schedules[3], t)
    log_keep += math.log1p(-beta) if beta < 1.0 else LOG_FLOOR
    return n_trace, log_keep, td, winning, delta, alpha


@numba.njit(cache=True)
def pending_after(reward_sum: float, duration: float, frames: int, reward: float, dt: float,
                  gamma: float) -> tuple[float, float]:
    """A pending step's discounted reward and duration after ``frames - 1`` rewardless
    frames of ``dt`` then one paying ``reward``, each reward discounted by the time already
    spent in the step (``gamma ** elapsed``): :meth:`GraWoLF.observe_frames`'s sums, and the
    keepout decision loop's (:mod:`keepout.task.decision_loop`), in one place."""
    for _ in range(frames - 1):  # rewardless frames: only the time adds up
        duration += dt
    if reward != 0.0:  # most frames pay nothing: adding 0.0 would change nothing
        reward_sum += gamma ** duration * reward
    return reward_sum, duration + dt


@numba.njit(cache=True)
def epsilon_pick(pi: np.ndarray, u_explore: float, u_pick: float,
                 epsilon: float) -> tuple[int, bool]:
    """The epsilon-greedy pick from the two uniforms as :func:`sample_epsilon_greedy` makes
    it: ``(action, explored)``, for the compiled callers (a learner's act, a frozen policy's
    decision in the keepout decision loop)."""
    n = pi.shape[0]
    explored = u_explore < epsilon
    if explored:
        return min(int(u_pick * n), n - 1), True
    # the first action whose running total exceeds u_pick of the whole, as bisect_right
    total = 0.0
    cumulative = np.empty(n)
    for a in range(n):
        total += pi[a]
        cumulative[a] = total
    threshold = u_pick * cumulative[n - 1]
    action = n - 1
    for a in range(n):
        if cumulative[a] > threshold:
            action = a
            break
    return action, False


@numba.njit(cache=True)
def act_kernel(features: np.ndarray, u_explore: float, u_pick: float, table: np.ndarray,
                epsilon: float, learn: bool, trace_idx: np.ndarray, trace_coef: np.ndarray,
                n_trace: int, log_keep: float, t: int, schedules: np.ndarray, gamma: float,
                lam: float, tolerance: float, wolf_test: bool, always_winning: bool,
                previous: np.ndarray, previous_action: int, reward: float, dt: float,
                time: float) -> tuple[int, bool, np.ndarray, float, int, float, float, bool,
                                      float, float]:
    """:meth:`GraWoLF.act` in one compiled call: the Gibbs policy of ``features``
    (:func:`gibbs`), the epsilon-greedy pick from the two uniforms as
    :func:`sample_epsilon_greedy` makes it, then (when ``learn``) :func:`_step_kernel` for
    the step from ``previous`` with the pick as a'. Returns ``(action, explored, pi, h)``
    followed by the step's results (zeros without a step)."""
    pi, h = gibbs(table[:, 1], features)
    action, explored = epsilon_pick(pi, u_explore, u_pick, epsilon)
    if not learn:
        return action, explored, pi, h, n_trace, log_keep, 0.0, False, 0.0, 0.0
    n_trace, log_keep, td, winning, delta, alpha = _step_kernel(
        table, trace_idx, trace_coef, n_trace, log_keep, t, schedules, gamma, lam, tolerance,
        wolf_test, always_winning, previous, previous_action, features, action, True, reward,
        dt, time)
    return action, explored, pi, h, n_trace, log_keep, td, winning, delta, alpha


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
        initial_weight: the value every critic weight ``w`` starts at, so that each
            ``Q_w(s, a)`` starts at ``initial_weight`` x the active tiles (the thesis: 0).
            The actor's ``theta`` always starts at zero, the random policy.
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
    initial_weight: float = 0.0

    def __post_init__(self) -> None:
        if self.table_size < 1:
            raise ValueError("table_size must be positive")
        if not 0.0 < self.gamma <= 1.0:
            raise ValueError("gamma must lie in (0, 1]")
        if not 0.0 <= self.lam <= 1.0:
            raise ValueError("lam must lie in [0, 1]")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError("epsilon must lie in [0, 1]")
        if not math.isfinite(self.initial_weight):
            raise ValueError(f"initial_weight must be finite, got {self.initial_weight!r}")

    def to_dict(self) -> dict:
        return {
            "table_size": self.table_size, "gamma": self.gamma, "lam": self.lam,
            "alpha": self.alpha.to_dict(), "delta_l": self.delta_l.to_dict(),
            "delta_w": self.delta_w.to_dict(), "beta": self.beta.to_dict(),
            "epsilon": self.epsilon, "variant": self.variant.value,
            "trace_tolerance": self.trace_tolerance, "initial_weight": self.initial_weight,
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
            initial_weight=float(spec.get("initial_weight", 0.0)),
        )


def keepout_config(table_size: int, variant: Variant = Variant.WOLF,
                   initial_weight: float = 0.0) -> GraWoLFConfig:
    """Appendix A, keepout: gamma 0.8 per second, lambda 0.5, epsilon 0.05 (§6.4.1).

    ``initial_weight``: see :class:`GraWoLFConfig` (keepout's players set it per side).
    """
    return GraWoLFConfig(
        table_size=table_size, gamma=0.8, lam=0.5,
        alpha=Hyperbolic(0.1, 1.0, 200_000.0), delta_l=Hyperbolic(200.0, 1.0, 20_000.0),
        delta_w=Hyperbolic(10.0, 1.0, 20_000.0), beta=Hyperbolic(1.0, 1.0, 300.0),
        epsilon=0.05, variant=variant, initial_weight=initial_weight,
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


class PendingStep(NamedTuple):
    """The step in progress (:attr:`GraWoLF.pending`): the state's features and the action
    taken in it, the reward accumulated since (each discounted by the time already spent),
    the time spent in it (s, or moves) and the trial time at which it was taken."""

    features: np.ndarray
    action: int
    reward: float
    dt: float
    time: float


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
        # What the kernel reads of the (frozen) configuration, converted once.
        self._schedules = np.array([[r.numerator, r.base, r.per] for r in
                                    (config.alpha, config.delta_w, config.delta_l, config.beta)])
        self._wolf_test = config.variant is Variant.WOLF
        self._always_winning = config.variant is Variant.SLOW
        n = config.table_size
        # One row per table entry holding w, theta, theta_bar and its stamp, so that one
        # gather of the active rows fetches all four from the same cache line: the step is
        # bound by random memory access into a large table, not by arithmetic.
        self._table = np.zeros((n, 4))
        self._table[:, 0] = config.initial_weight
        self.w = self._table[:, 0]
        self.theta = self._table[:, 1]
        self._bar = self._table[:, 2]  # theta_bar as of the stamp below, per index
        self._bar_stamp = self._table[:, 3]  # _log_keep when _bar was last brought up to date
        self._log_keep = 0.0  # sum over updates of log(1 - beta)
        self.updates = 0
        self.winning_updates = 0
        self.last_decision: Decision | None = None
        self._last_step: tuple[float, bool, float, float] | None = None  # see last_update
        self.extra: dict = {}  # the ``extra`` header of the checkpoint this was loaded from
        self._trace_idx = np.empty(_TRACE_CAPACITY, dtype=np.intp)  # the trace's entries
        self._trace_coef = np.empty(_TRACE_CAPACITY)
        self._trace_len = 0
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

    def fingerprint(self) -> bytes:
        """The exact bits of a few numbers that every learning step changes (the counters,
        the running log-sum behind theta_bar, the last step's TD error and rates, the last
        decision's probabilities): a microsecond's summary of the learner's state for the
        per-trial hash of a training log, where hashing the whole table (MBs) would not be."""
        step = self._last_step if self._last_step is not None else (0.0, False, 0.0, 0.0)
        numbers = np.array([self._log_keep, step[0], step[2], step[3]], dtype=np.float64)
        counters = np.array([self.updates, self.winning_updates], dtype=np.int64)
        parts = [counters.tobytes(), numbers.tobytes()]
        if self.last_decision is not None:
            parts.append(np.asarray(self.last_decision.probabilities, np.float64).tobytes())
        return b"".join(parts)

    @property
    def last_update(self) -> Update | None:
        """The latest learning step; built when read, as few steps are ever logged."""
        return None if self._last_step is None else Update(*self._last_step)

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
        arguments = self.act_arguments()
        if arguments is None:
            raise ValueError("act() called again before observe() reported a duration")
        u_explore, u_pick = rng.random(), rng.random()
        return self.acted(f, act_kernel(f, u_explore, u_pick, *arguments))

    def act_arguments(self) -> tuple | None:
        """:func:`act_kernel`'s arguments after the features and the two uniforms, for
        callers that act inside a compiled call of their own (the keepout trial's decision);
        None when acting now is an error (no duration observed since the last act). Follow
        the call with :meth:`acted`."""
        previous = self._features
        learn = previous is not None
        if learn:
            if self._pending_dt <= 0.0:
                return None
            self._reserve_trace(previous.shape[1])
        cfg = self.config
        return (self._table, cfg.epsilon, learn, self._trace_idx, self._trace_coef,
                self._trace_len, self._log_keep, self.updates, self._schedules, cfg.gamma,
                cfg.lam, cfg.trace_tolerance, self._wolf_test, self._always_winning,
                previous if learn else _NO_FEATURES, self._action, self._pending_reward,
                self._pending_dt, self._time)

    def acted(self, f: np.ndarray, result: tuple) -> int:
        """Take in what :func:`act_kernel` returned for the features ``f``; returns the
        action."""
        (action, explored, pi, h, self._trace_len, self._log_keep, td, winning, delta,
         alpha) = result
        if self._features is not None:
            self.updates += 1
            self.winning_updates += int(winning)
            self._last_step = (td, winning, delta, alpha)
        self.start_step(f, Decision(action, pi, h, explored))
        return action

    @property
    def pending(self) -> PendingStep | None:
        """The step in progress, None before the first action of a trial (and after its
        end): what the next decision, or the trial's end, learns from."""
        if self._features is None:
            return None
        return PendingStep(self._features, self._action, self._pending_reward,
                           self._pending_dt, self._time)

    def start_step(self, features: np.ndarray, decision: Decision) -> None:
        """Begin the step of ``decision`` (its action) in the state of ``features``, the
        one before it (if any) having been learnt: the trial clock moves past that one, and
        the new step starts with no reward and no time. :meth:`act` ends with this."""
        if self._features is not None:
            self._time += self._pending_dt
        self._features, self._action = features, decision.action
        self._pending_reward, self._pending_dt = 0.0, 0.0
        self.last_decision = decision

    @property
    def table(self) -> np.ndarray:
        """The parameter table, one row ``[w, theta, theta_bar, stamp]`` per index (the
        array itself: writes change the learner). ``theta_bar`` is as of ``stamp``, the
        value :attr:`log_keep` had when it was last brought up to date
        (:meth:`average_theta`)."""
        return self._table

    @property
    def log_keep(self) -> float:
        """The running sum over updates of ``log(1 - beta)`` (:data:`LOG_FLOOR` for
        ``beta = 1``), the clock of ``theta_bar``'s lazy update."""
        return self._log_keep

    @log_keep.setter
    def log_keep(self, value: float) -> None:
        self._log_keep = float(value)

    def observe(self, reward: float, dt: float, done: bool = False) -> None:
        """Report reward and elapsed time ``dt`` > 0 since the last call; ``done`` ends a trial."""
        self.observe_frames(1, reward, dt, done)

    def observe_frames(self, frames: int, reward: float, dt: float, done: bool = False) -> None:
        """``frames - 1`` calls of ``observe(0.0, dt)`` then ``observe(reward, dt, done)``, in
        one call (a trainer reports every frame of a compiled run of frames at once): the
        same additions in the same order, so the same bits."""
        if self._features is None:
            raise ValueError("observe() called with no action in progress; call act() first")
        if dt <= 0.0:
            raise ValueError(f"dt must be positive, got {dt}")
        if frames < 1:
            raise ValueError(f"frames must be at least 1, got {frames}")
        self._pending_reward, self._pending_dt = pending_after(
            self._pending_reward, self._pending_dt, int(frames), float(reward), float(dt),
            float(self.config.gamma))
        if done:
            self._learn(self._features, self._action, self._pending_reward, self._pending_dt,
                        None, None, self._time)
            self._clear_episode()

    def _clear_episode(self) -> None:
        self._trace_len = 0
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
        next_f = None if next_features is None else as_features(next_features)
        self._learn(as_features(features), action, float(reward), float(dt), next_f,
                    next_action, float(time))
        return self.last_update

    def _learn(self, f: np.ndarray, action: int, reward: float, dt: float,
               next_f: np.ndarray | None, next_action: int | None, time: float) -> None:
        """:meth:`learn` on features already checked by :func:`as_features`, floats as floats."""
        td, winning, delta, alpha = self.learning_step(f, action, reward, dt, next_f,
                                                       next_action, time)
        self.updates += 1
        self.winning_updates += int(winning)
        self._last_step = (td, winning, delta, alpha)

    def learning_step(self, f: np.ndarray, action: int, reward: float, dt: float,
                      next_f: np.ndarray | None, next_action: int | None,
                      time: float) -> tuple[float, bool, float, float]:
        """One GraWoLF step on the table (features already checked): one
        :func:`_step_kernel` call; returns (td, winning, delta, alpha). The one place a
        step is computed, so that the tests' numpy oracle (``tests/oracles/grawolf.py``)
        overrides it alone."""
        cfg = self.config
        self._reserve_trace(f.shape[1])
        bootstrap = next_f is not None
        self._trace_len, self._log_keep, td, winning, delta, alpha = _step_kernel(
            self._table, self._trace_idx, self._trace_coef, self._trace_len, self._log_keep,
            self.updates, self._schedules, cfg.gamma, cfg.lam, cfg.trace_tolerance,
            self._wolf_test, self._always_winning, f, action,
            next_f if bootstrap else _NO_FEATURES, next_action if bootstrap else 0, bootstrap,
            reward, dt, time)
        return td, winning, delta, alpha

    def _reserve_trace(self, m: int) -> None:
        """Room for ``m`` more trace entries (grown here: the kernels never reallocate)."""
        needed = self._trace_len + m
        if needed > self._trace_idx.size:
            extra = max(needed, 2 * self._trace_idx.size) - self._trace_idx.size
            self._trace_idx = np.concatenate([self._trace_idx, np.empty(extra, np.intp)])
            self._trace_coef = np.concatenate([self._trace_coef, np.empty(extra)])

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
