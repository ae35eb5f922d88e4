"""Exact worst case of a frozen grid-soccer policy: the MDP it induces, solved.

With A's policy frozen (as evaluated: its epsilon-projected behaviour), B faces an MDP over
the game's 800 state indices (40 of them, both players in one cell, unreachable). The
thesis's measure is the share of games A wins against its challenger; a game ends at the
first goal and the next starts afresh, so over a long evaluation A's share of goals is
``P_A / (P_A + P_B)``, the probabilities that A, or B, scores first from the start (A at
row 1 column 3, B at row 2 column 1, possession drawn at random). B's exact best response
minimises that ratio: Dinkelbach's method, each step a value iteration with ``1 - rho``
paid for B's goal and ``-rho`` for A's, ``rho`` the last policy's share (a discount of
:data:`GAMMA` so that B does not wait forever where it cannot lose; the share itself is
exact and undiscounted).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import spsolve

from keepout.learning.games.gridsoccer import (
    COLS,
    N_ACTIONS,
    N_STATES,
    ROWS,
    START,
    resolve,
    state_index,
)


@dataclass(frozen=True)
class InducedModel:
    """B's MDP against a frozen A: ``move[s * N_ACTIONS + b, s']`` (sparse: a handful of
    successors each) the chance of reaching ``s'`` without a goal, ``goal_a[s, b]`` and
    ``goal_b[s, b]`` the chances of each side scoring."""

    move: sparse.csr_matrix
    goal_a: np.ndarray
    goal_b: np.ndarray


def _decode(s: int) -> tuple[tuple[int, int], tuple[int, int], int]:
    cells, ball = divmod(s, 2)
    a, b = divmod(cells, ROWS * COLS)
    return divmod(a, COLS), divmod(b, COLS), ball


@cache
def _outcomes() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every (state, A's action, B's action, order) resolved once: the state, A's action,
    B's row ``s * N_ACTIONS + b`` and the successor (-1: A scored, -2: B scored)."""
    states, xs, rows, nexts = [], [], [], []
    for s in range(N_STATES):
        a, b, ball = _decode(s)
        for x in range(N_ACTIONS):
            for y in range(N_ACTIONS):
                for order in ((0, 1), (1, 0)):
                    if a == b:  # unreachable; absorbing, scores nothing
                        nxt = s
                    else:
                        reward, pos, holder = resolve((a, b), ball, (x, y), order)
                        nxt = (-1 if reward > 0 else -2) if reward else state_index(
                            pos[0], pos[1], holder)
                    states.append(s)
                    xs.append(x)
                    rows.append(s * N_ACTIONS + y)
                    nexts.append(nxt)
    return tuple(np.array(v) for v in (states, xs, rows, nexts))


def induced_model(pi_a: np.ndarray) -> InducedModel:
    """The MDP B faces when A plays ``pi_a[s]`` (shape ``(N_STATES, N_ACTIONS)``)."""
    pi_a = np.asarray(pi_a, dtype=np.float64)
    if pi_a.shape != (N_STATES, N_ACTIONS):
        raise ValueError(f"A's policy must have shape {(N_STATES, N_ACTIONS)}, got "
                         f"{pi_a.shape}")
    states, xs, rows, nexts = _outcomes()
    p = 0.5 * pi_a[states, xs]
    size = N_STATES * N_ACTIONS
    goal_a = np.bincount(rows[nexts == -1], p[nexts == -1], size).reshape(N_STATES, -1)
    goal_b = np.bincount(rows[nexts == -2], p[nexts == -2], size).reshape(N_STATES, -1)
    on = nexts >= 0
    matrix = sparse.csr_matrix((p[on], (rows[on], nexts[on])), shape=(size, N_STATES))
    return InducedModel(matrix, goal_a, goal_b)


def _chain(model: InducedModel, pi_b: np.ndarray) -> sparse.csr_matrix:
    """State-to-state chance of moving on without a goal when B plays ``pi_b``."""
    weights = sparse.csr_matrix((pi_b.ravel(), (np.repeat(np.arange(N_STATES), N_ACTIONS),
                                                np.arange(N_STATES * N_ACTIONS))),
                                shape=(N_STATES, N_STATES * N_ACTIONS))
    return (weights @ model.move).tocsr()


START_STATES = tuple(state_index(START[0], START[1], ball) for ball in (0, 1))


def first_goal_chances(model: InducedModel, pi_b: np.ndarray) -> tuple[float, float]:
    """(P_A, P_B): the chances that A, or B, scores first from the start when B plays
    ``pi_b[s]``: the absorbing-chain equations on the states from which a goal can still
    come (elsewhere the game stalls forever and both chances are 0)."""
    chain = _chain(model, pi_b)
    r = np.stack([(pi_b * model.goal_a).sum(1), (pi_b * model.goal_b).sum(1)], axis=1)
    live = r.sum(axis=1) > 0.0
    while True:
        grown = live | (np.asarray(chain[:, live].sum(axis=1)).ravel() > 0.0)
        if np.array_equal(grown, live):
            break
        live = grown
    x = np.zeros_like(r)
    idx = np.flatnonzero(live)
    inner = chain[idx][:, idx]
    system = (sparse.identity(idx.size, format="csc") - inner).tocsc()
    x[idx] = np.column_stack([spsolve(system, r[idx, k]) for k in range(2)])
    p = x[list(START_STATES)].mean(axis=0)
    return float(p[0]), float(p[1])


def percent_won(model: InducedModel, pi_b: np.ndarray) -> float:
    """A's exact share of goals (percent) against B playing ``pi_b``."""
    p_a, p_b = first_goal_chances(model, pi_b)
    return 100.0 * p_a / max(p_a + p_b, 1e-300)


GAMMA = 0.9999
"""The discount of B's policy iteration: undiscounted, a policy that can score with
certainty ties with one that waits forever (the optimal values cannot tell them apart), so
a slight discount makes B score sooner; the share itself is measured undiscounted."""


def _greedy(model: InducedModel, pay_b: float, pay_a: float,
            start: np.ndarray | None = None, max_rounds: int = 200,
            gamma: float = GAMMA) -> np.ndarray:
    """Policy iteration (discount ``gamma``, exact evaluations) paying ``pay_b`` for
    B's goal and ``pay_a`` for A's, from ``start``; returns a deterministic optimal policy."""
    reward = pay_b * model.goal_b + pay_a * model.goal_a
    policy = np.zeros(N_STATES, dtype=np.int64) if start is None else start.argmax(axis=1)
    rows = np.arange(N_STATES)
    identity = sparse.identity(N_STATES, format="csc")
    for _ in range(max_rounds):
        chain = model.move[rows * N_ACTIONS + policy]
        v = spsolve((identity - gamma * chain).tocsc(), reward[rows, policy])
        q = reward + gamma * (model.move @ v).reshape(N_STATES, N_ACTIONS)
        better = q.max(axis=1) > q[rows, policy] + 1e-12
        if not better.any():
            break
        policy = np.where(better, q.argmax(axis=1), policy)
    return np.eye(N_ACTIONS)[policy]


@dataclass(frozen=True)
class SoccerBestResponse:
    """A's exact worst case: ``percent_won`` (its share of goals against ``policy``, B's
    deterministic best response, ``(N_STATES, N_ACTIONS)``)."""

    percent_won: float
    policy: np.ndarray


def best_response(pi_a: np.ndarray, iterations: int = 30) -> SoccerBestResponse:
    """B's policy minimising A's share of goals (Dinkelbach from rho = 1/2)."""
    model = induced_model(pi_a)
    rho, best = 0.5, None
    for _ in range(iterations):
        policy = _greedy(model, 1.0 - rho, -rho, best)
        p_a, p_b = first_goal_chances(model, policy)
        share = p_b / max(p_a + p_b, 1e-300)
        if best is not None and share <= rho + 1e-12:
            break
        rho, best = share, policy
    return SoccerBestResponse(100.0 * (1.0 - rho), best)


def discounted_best_response(pi_a: np.ndarray, gamma: float) -> np.ndarray:
    """B's optimal deterministic policy for the return a learned challenger maximises:
    +1 for B's goal, -1 for A's, discounted by ``gamma`` per step (the game's objective is
    the undiscounted share; this shows what a discount alone costs)."""
    if not 0.0 < gamma < 1.0:
        raise ValueError(f"the discount must lie in (0, 1), got {gamma}")
    return _greedy(induced_model(pi_a), 1.0, -1.0, gamma=gamma)
