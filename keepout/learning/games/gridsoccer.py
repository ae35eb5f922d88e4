"""Littman's grid soccer (§2.4.1, Fig 2.7) and the challenger protocol of §4.4.3.

A 4 x 5 grid; player A attacks the left goal, B the right (each goal is the two middle
rows beyond the end column). Actions N, S, E, W, H are executed in random order; a move
into the other player's cell fails, and if the mover had the ball it passes to the
stationary player. The ball carrier moving through the opponent's goal scores +1 (the other
gets -1) and play restarts from the initial positions — A at row 1, column 3, B at row 2,
column 1 (0-based, after Littman's figure) *(default)* — with possession drawn at random.
Other moves off the grid fail. Discount 0.9 per step (Littman's) *(default)*.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from keepout.learning.phc import PHCConfig, PHCVariant, PolicyHillClimber
from keepout.learning.schedules import Hyperbolic

ROWS, COLS = 4, 5
N_STATES = (ROWS * COLS) ** 2 * 2
N_ACTIONS = 5
_MOVES = ((-1, 0), (1, 0), (0, 1), (0, -1), (0, 0))  # N, S, E, W, H
_GOAL_ROWS = (1, 2)
START = ((1, 3), (2, 1))  # A, B


CHALLENGER_STEPS = 1_000_000
"""Steps a full-strength Q challenger trains (§4.4.3 does not say; Littman's 100,000 had
not converged; README)."""


def state_index(a: tuple[int, int], b: tuple[int, int], ball: int) -> int:
    """State seen by both players: positions of A and B, and who holds the ball (0 = A)."""
    return ((a[0] * COLS + a[1]) * ROWS * COLS + b[0] * COLS + b[1]) * 2 + ball


class GridSoccer:
    """The game's state and transition rule; one ``step`` is one joint action."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.reset()

    def reset(self) -> None:
        self.pos = [START[0], START[1]]
        self.ball = int(self.rng.integers(2))

    @property
    def state(self) -> int:
        return state_index(self.pos[0], self.pos[1], self.ball)

    def step(self, action_a: int, action_b: int) -> float:
        """Play a joint action; returns A's reward (+1 A scored, -1 B scored, else 0)."""
        order = (0, 1) if self.rng.random() < 0.5 else (1, 0)
        reward, pos, ball = resolve(self.pos, self.ball, (action_a, action_b), order)
        if reward:
            self.reset()
        else:
            self.pos, self.ball = list(pos), ball
        return reward


def resolve(pos: Sequence[tuple[int, int]], ball: int, actions: tuple[int, int],
            order: tuple[int, int]) -> tuple[float, tuple[tuple[int, int], ...], int]:
    """One joint action executed in ``order``: (A's reward, positions, ball holder); the
    positions are meaningless after a goal (the game restarts). The rule the game and the
    exact model (:mod:`keepout.learning.games.gridsoccer_exact`) share."""
    pos = list(pos)
    for mover in order:
        dr, dc = _MOVES[actions[mover]]
        r, c = pos[mover][0] + dr, pos[mover][1] + dc
        other = 1 - mover
        if ball == mover and r in _GOAL_ROWS and c == (-1 if mover == 0 else COLS):
            return (1.0 if mover == 0 else -1.0), tuple(pos), ball
        if not (0 <= r < ROWS and 0 <= c < COLS):
            continue
        if (r, c) == pos[other]:
            if ball == mover:
                ball = other
            continue
        pos[mover] = (r, c)
    return 0.0, tuple(pos), ball


def soccer_config(variant: PHCVariant, losing_rate: bool = False) -> PHCConfig:
    """Appendix A soccer rates, optimistic Q = 1 (§4.4.3).

    ``losing_rate`` makes plain PHC use delta_l (PHC(L)); otherwise PHC uses delta_w (PHC(W)).
    """
    delta_w = Hyperbolic(1.0, 1.0, 10.0)
    config = PHCConfig(N_STATES, N_ACTIONS, gamma=0.9, alpha=Hyperbolic(1.0, 1.0, 500.0),
                       delta_w=delta_w, delta_l=delta_w.scaled(4.0), epsilon=0.05,
                       variant=variant, q_init=1.0)
    if losing_rate:
        config = replace(config, delta_w=config.delta_l)
    return config


def train(game: GridSoccer, a: PolicyHillClimber, b: PolicyHillClimber,
          steps: int) -> tuple[int, int]:
    """Run ``steps`` joint actions with both learners learning; returns goals of (A, B)."""
    rng = game.rng
    goals = [0, 0]
    for _ in range(steps):
        s = game.state
        x, y = a.act(s, rng), b.act(s, rng)
        reward = game.step(x, y)
        nxt = None if reward != 0.0 else game.state
        if reward:
            goals[0 if reward > 0 else 1] += 1
        a.learn(s, x, reward, nxt, rng)
        b.learn(s, y, -reward, nxt, rng)
    return goals[0], goals[1]


def _frozen_copy(learner: PolicyHillClimber) -> PolicyHillClimber:
    """A copy that plays learner's policy; its learn() is never called by the protocol."""
    copy = PolicyHillClimber(learner.config)
    copy.pi[:] = learner.pi
    return copy


def behaviour_table(learner: PolicyHillClimber) -> np.ndarray:
    """The action distribution a learner samples in every state (pi with exploration)."""
    return np.stack([learner.behaviour(s) for s in range(learner.config.n_states)])


def train_challenger(policy: PolicyHillClimber, rng: np.random.Generator, steps: int,
                     challenger: PolicyHillClimber | None = None) -> PolicyHillClimber:
    """§4.4.3's challenger: Q-learning (the soccer rates, optimistic Q = 1) in B's seat,
    ``steps`` joint actions against A's frozen policy; pass ``challenger`` to go on."""
    frozen = _frozen_copy(policy)
    if challenger is None:
        challenger = PolicyHillClimber(soccer_config(PHCVariant.Q))
    _challenge(GridSoccer(rng), frozen, challenger, steps, learn=True)
    return challenger


def percent_won_against_challenger(policy: PolicyHillClimber, rng: np.random.Generator,
                                   challenger_steps: int, eval_steps: int) -> float:
    """Freeze A's policy, train a Q-learning challenger as B, then count A's share of goals."""
    challenger = train_challenger(policy, rng, challenger_steps)
    won, lost = evaluate_challenger(policy, challenger, rng, eval_steps)
    return 100.0 * won / max(won + lost, 1)


def evaluate_challenger(policy: PolicyHillClimber, challenger: PolicyHillClimber,
                        rng: np.random.Generator, steps: int) -> tuple[int, int]:
    """Goals of (A, B) over ``steps`` joint actions from the start, neither learning."""
    return _challenge(GridSoccer(rng), _frozen_copy(policy), challenger, steps, learn=False)


def _challenge(game: GridSoccer, frozen: PolicyHillClimber, challenger: PolicyHillClimber,
               steps: int, learn: bool) -> tuple[int, int]:
    rng = game.rng
    goals = [0, 0]
    for _ in range(steps):
        s = game.state
        x, y = frozen.act(s, rng), challenger.act(s, rng)
        reward = game.step(x, y)
        if reward:
            goals[0 if reward > 0 else 1] += 1
        if learn:
            challenger.learn(s, y, -reward, None if reward else game.state, rng)
    return goals[0], goals[1]
