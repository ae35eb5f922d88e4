"""Policy hill-climbing (Table 4.1), WoLF-PHC (Table 4.2) and Q-learning, on tables.

All three keep Q-learning's values, ``Q(s,a) <- (1 - alpha) Q(s,a) + alpha (r + gamma max
Q(s', ·))``, and differ in how the policy follows them:

* PHC moves pi(s) towards the greedy action by delta, within the simplex
  (``delta_sa = min(pi(s, a), delta / (|A| - 1))``);
* WoLF-PHC also keeps the average policy pi_bar (step (c), ``1 / C(s)`` averaging) and uses
  ``delta_w`` when ``sum pi Q > sum pi_bar Q`` (winning), else ``delta_l``;
* Q-learning is PHC with delta = infinity: the greedy policy.

Every rate is a schedule of t, the number of times the pair (s, a) has been selected
(appendix A). Exploration is the thesis's epsilon-projection (§4.4): only as much uniform
randomness is mixed into pi(s) as makes every action at least epsilon / |A| likely.
"""

from __future__ import annotations

import enum
import os
from dataclasses import dataclass, field

import numpy as np

from keepout.learning.persistence import load_checkpoint, require_arrays, save_checkpoint
from keepout.learning.schedules import Hyperbolic, constant

CHECKPOINT_FORMAT = "keepout.phc"


class PHCVariant(enum.Enum):
    """Which policy rule follows the Q-values."""

    WOLF = "wolf-phc"
    PHC = "phc"
    Q = "q"


@dataclass(frozen=True)
class PHCConfig:
    """Parameters of one tabular learner.

    Attributes:
        n_states: number of states (1 for a repeated matrix game).
        n_actions: actions available in every state.
        gamma: discount per step (0 makes Q the expected immediate payoff).
        alpha: Q-learning rate schedule of the pair's selection count.
        delta_w: policy step when winning, and PHC's only step.
        delta_l: policy step when losing (WoLF-PHC only).
        epsilon: exploration floor; each action at least epsilon / |A| likely.
        variant: WoLF-PHC, PHC or Q-learning.
        q_init: initial Q-values (1 is the optimistic start of §4.4.3).
    """

    n_states: int
    n_actions: int
    gamma: float = 0.9
    alpha: Hyperbolic = field(default_factory=lambda: constant(0.1))
    delta_w: Hyperbolic = field(default_factory=lambda: constant(0.01))
    delta_l: Hyperbolic = field(default_factory=lambda: constant(0.02))
    epsilon: float = 0.05
    variant: PHCVariant = PHCVariant.WOLF
    q_init: float = 0.0

    def __post_init__(self) -> None:
        if self.n_states < 1 or self.n_actions < 2:
            raise ValueError("need at least one state and two actions")
        if not 0.0 <= self.gamma < 1.0:
            raise ValueError("gamma must lie in [0, 1)")

    def to_dict(self) -> dict:
        return {"n_states": self.n_states, "n_actions": self.n_actions, "gamma": self.gamma,
                "alpha": self.alpha.to_dict(), "delta_w": self.delta_w.to_dict(),
                "delta_l": self.delta_l.to_dict(), "epsilon": self.epsilon,
                "variant": self.variant.value, "q_init": self.q_init}

    @classmethod
    def from_dict(cls, spec: dict) -> PHCConfig:
        return cls(int(spec["n_states"]), int(spec["n_actions"]), float(spec["gamma"]),
                   Hyperbolic.from_dict(spec["alpha"]), Hyperbolic.from_dict(spec["delta_w"]),
                   Hyperbolic.from_dict(spec["delta_l"]), float(spec["epsilon"]),
                   PHCVariant(spec["variant"]), float(spec["q_init"]))


def epsilon_projection(pi: np.ndarray, epsilon: float) -> np.ndarray:
    """Mix in the least uniform mass that lifts every probability to epsilon / |A|."""
    n = pi.shape[-1]
    floor = epsilon / n
    low = float(pi.min())
    if low >= floor:
        return pi
    eta = (floor - low) / (1.0 / n - low)
    return (1.0 - eta) * pi + eta / n


def greedy_action(q: np.ndarray, rng: np.random.Generator | None) -> int:
    """An action of highest value; a tie broken uniformly with ``rng`` (first one without)."""
    best = np.flatnonzero(q == q.max())
    if best.size == 1 or rng is None:
        return int(best[0])
    return int(best[rng.integers(best.size)])


class PolicyHillClimber:
    """A tabular PHC / WoLF-PHC / Q-learner over integer states."""

    def __init__(self, config: PHCConfig) -> None:
        self.config = config
        s, a = config.n_states, config.n_actions
        self.q = np.full((s, a), float(config.q_init))
        self.pi = np.full((s, a), 1.0 / a)
        self.pi_bar = np.full((s, a), 1.0 / a)
        self.state_counts = np.zeros(s, dtype=np.int64)  # C(s) of Table 4.2
        self.pair_counts = np.zeros((s, a), dtype=np.int64)  # t of the schedules
        self.winning_updates = 0
        self.updates = 0
        if config.variant is PHCVariant.Q:
            self.pi[:] = np.eye(a)[self.q.argmax(axis=1)]

    def behaviour(self, state: int) -> np.ndarray:
        """The action distribution actually sampled in ``state`` (pi with exploration)."""
        return epsilon_projection(self.pi[state], self.config.epsilon)

    def act(self, state: int, rng: np.random.Generator) -> int:
        """Draw an action in ``state`` and count the pair's selection."""
        p = self.behaviour(state)
        action = min(int(np.searchsorted(np.cumsum(p), rng.random() * p.sum(), side="right")),
                     p.shape[0] - 1)
        self.pair_counts[state, action] += 1
        return action

    def learn(self, state: int, action: int, reward: float, next_state: int | None,
              rng: np.random.Generator | None = None) -> None:
        """Steps 2(b)-(d) for one transition; ``next_state`` None when the game reset.

        Ties for the greedy action (common while optimistic initial Q-values are still
        untouched) are broken uniformly at random with ``rng``, drawing only when there is
        a tie; without ``rng`` the first of them wins (for steps worked by hand).
        """
        cfg = self.config
        t = max(int(self.pair_counts[state, action]), 1)
        future = 0.0 if next_state is None else cfg.gamma * float(self.q[next_state].max())
        alpha = cfg.alpha(t)
        q = self.q[state]
        q[action] = (1.0 - alpha) * q[action] + alpha * (reward + future)
        pi = self.pi[state]
        greedy = greedy_action(q, rng)
        self.updates += 1
        if cfg.variant is PHCVariant.Q:
            pi[:] = 0.0
            pi[greedy] = 1.0
            return
        if cfg.variant is PHCVariant.WOLF:
            self.state_counts[state] += 1
            bar = self.pi_bar[state]
            bar += (pi - bar) / self.state_counts[state]
            winning = float(pi @ q) > float(bar @ q)
            self.winning_updates += int(winning)
            delta = (cfg.delta_w if winning else cfg.delta_l)(t)
        else:
            delta = cfg.delta_w(t)
        moves = np.minimum(pi, delta / (cfg.n_actions - 1))
        moves[greedy] = 0.0
        pi -= moves
        pi[greedy] += moves.sum()

    def save(self, path: str | os.PathLike) -> None:
        """Write tables, counters and configuration (npz + JSON header)."""
        save_checkpoint(path, CHECKPOINT_FORMAT,
                        {"config": self.config.to_dict(), "updates": self.updates,
                         "winning_updates": self.winning_updates},
                        {"q": self.q, "pi": self.pi, "pi_bar": self.pi_bar,
                         "state_counts": self.state_counts, "pair_counts": self.pair_counts})

    @classmethod
    def load(cls, path: str | os.PathLike) -> PolicyHillClimber:
        header, arrays = load_checkpoint(path, CHECKPOINT_FORMAT)
        try:
            config = PHCConfig.from_dict(header["config"])
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(f"{path}: malformed PHC header ({error})") from error
        s, a = config.n_states, config.n_actions
        require_arrays(path, arrays, {"q": (s, a), "pi": (s, a), "pi_bar": (s, a),
                                      "state_counts": (s,), "pair_counts": (s, a)})
        learner = cls(config)
        for name in ("q", "pi", "pi_bar", "state_counts", "pair_counts"):
            getattr(learner, name)[...] = arrays[name]
        learner.updates = int(header.get("updates", 0))
        learner.winning_updates = int(header.get("winning_updates", 0))
        return learner
