"""Hu's grid navigation (§2.4.1, Fig 2.8; §4.4.2, Fig 4.5): a general-sum coordination game.

A 3 x 3 grid; A starts in the bottom-left corner, B in the bottom-right, and both head for
the one goal cell in the middle of the top wall (Hu's grid game 2; the thesis's 73 states
are the 72 placements on distinct cells plus both in the goal). Actions N, S, E, W. A move
off the grid fails, and North out of a start corner crosses a dashed wall and fails with
probability 1/2. Moves are simultaneous: if both players would end in the same cell, or
swap cells, or one would enter the cell the other stays in, the move(s) fail — except in
the goal, which both may share. Entering the goal pays 1, every other action 0; a player in
the goal stays there, and the game restarts when both have arrived. Discount 0.9 per step,
as in soccer *(default)*: the appendix gives only the learning rates.

The two deterministic equilibria: one player steps sideways first while the other goes
North (Player 1 East and Player 2 North in the thesis's example run).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from keepout.learning.phc import PHCConfig, PHCVariant, PolicyHillClimber
from keepout.learning.schedules import Hyperbolic

SIZE = 3
N_CELLS = SIZE * SIZE
N_STATES = N_CELLS * N_CELLS
N_ACTIONS = 4
ACTION_NAMES = ("N", "S", "E", "W")
_MOVES = ((-1, 0), (1, 0), (0, 1), (0, -1))  # N, S, E, W; row 0 is the top wall
START = ((2, 0), (2, 2))  # A, B
GOAL = (0, 1)
NORTH_SUCCESS = 0.5
#: The equilibrium first moves from the start, as (A's, B's) action names.
EQUILIBRIUM_FIRST_MOVES = (("E", "N"), ("N", "W"))


def state_index(a: tuple[int, int], b: tuple[int, int]) -> int:
    """State seen by both players: the two positions."""
    return (a[0] * SIZE + a[1]) * N_CELLS + b[0] * SIZE + b[1]


START_STATE = state_index(*START)


class GridNavigation:
    """The game's state and transition rule; one ``step`` is one joint action."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.reset()

    def reset(self) -> None:
        self.pos = [START[0], START[1]]

    @property
    def state(self) -> int:
        return state_index(self.pos[0], self.pos[1])

    def arrived(self, player: int) -> bool:
        return self.pos[player] == GOAL

    def _target(self, player: int, action: int) -> tuple[int, int]:
        r, c = self.pos[player]
        if self.arrived(player):
            return r, c
        dr, dc = _MOVES[action]
        if not (0 <= r + dr < SIZE and 0 <= c + dc < SIZE):
            return r, c
        if action == 0 and (r, c) in START and self.rng.random() >= NORTH_SUCCESS:
            return r, c
        return r + dr, c + dc

    def step(self, action_a: int, action_b: int) -> tuple[float, float, bool]:
        """Play a joint action; returns (A's reward, B's reward, whether the players collided).

        A player already in the goal is not moved; the caller restarts the game (``reset``)
        once both have arrived, so that the last arrival's state can still be observed.
        """
        before = list(self.pos)
        target = [self._target(0, action_a), self._target(1, action_b)]
        collided = target[0] == target[1] != GOAL or (target[0] == before[1]
                                                       and target[1] == before[0])
        if collided:
            target = before
        for mover in (0, 1):
            other = 1 - mover
            if target[mover] == before[other] == target[other] != GOAL:
                target[mover] = before[mover]
                collided = True
        rewards = tuple(1.0 if target[i] == GOAL != before[i] else 0.0 for i in (0, 1))
        self.pos = target
        return rewards[0], rewards[1], collided


def gridnav_config(variant: PHCVariant) -> PHCConfig:
    """Appendix A gridworld rates: alpha = 1/(1 + t/500), delta_w = 1/(1000 + t/10), x4 losing.

    Plain PHC uses delta_w; the thesis reports only WoLF-PHC's run and says PHC's is similar.
    """
    delta_w = Hyperbolic(1.0, 1000.0, 10.0)
    config = PHCConfig(N_STATES, N_ACTIONS, gamma=0.9, alpha=Hyperbolic(1.0, 1.0, 500.0),
                       delta_w=delta_w, delta_l=delta_w.scaled(4.0), epsilon=0.05,
                       variant=variant)
    return replace(config, delta_l=delta_w) if variant is PHCVariant.PHC else config


def train(game: GridNavigation, a: PolicyHillClimber, b: PolicyHillClimber,
          steps: int) -> int:
    """Run ``steps`` joint actions with both learners learning; returns games completed.

    A player that has arrived neither acts nor learns; its arrival is a terminal transition.
    """
    rng = game.rng
    learners = (a, b)
    games = 0
    for _ in range(steps):
        s = game.state
        active = [not game.arrived(i) for i in (0, 1)]
        actions = [learners[i].act(s, rng) if active[i] else 0 for i in (0, 1)]
        rewards = game.step(*actions)[:2]
        nxt = game.state
        for i in (0, 1):
            if active[i]:
                learners[i].learn(s, actions[i], rewards[i], None if rewards[i] else nxt, rng)
        if game.arrived(0) and game.arrived(1):
            game.reset()
            games += 1
    return games


@dataclass(frozen=True)
class GreedyOutcome:
    """How the learnt policies play with exploration and randomness of the policy removed.

    Attributes:
        first_moves: each player's most likely action in the start state.
        start_confidence: the smaller of the two players' largest probabilities there.
        success: fraction of greedy games where both arrived within the step limit and the
            players never collided.
        mean_steps: mean length of the successful greedy games.
    """

    first_moves: tuple[str, str]
    start_confidence: float
    success: float
    mean_steps: float

    @property
    def at_equilibrium(self) -> bool:
        """One of the two Nash equilibria, near-deterministic, with collision-free paths."""
        return (self.first_moves in EQUILIBRIUM_FIRST_MOVES and self.start_confidence > 0.9
                and self.success == 1.0)


def greedy_outcome(a: PolicyHillClimber, b: PolicyHillClimber, rng: np.random.Generator,
                   games: int = 100, max_steps: int = 20) -> GreedyOutcome:
    """Play ``games`` with each player taking its most likely action (only North is random)."""
    start = [a.pi[START_STATE], b.pi[START_STATE]]
    game = GridNavigation(rng)
    lengths = []
    for _ in range(games):
        game.reset()
        for step in range(1, max_steps + 1):
            s = game.state
            if game.step(int(a.pi[s].argmax()), int(b.pi[s].argmax()))[2]:
                break
            if game.arrived(0) and game.arrived(1):
                lengths.append(step)
                break
    return GreedyOutcome((ACTION_NAMES[int(start[0].argmax())],
                          ACTION_NAMES[int(start[1].argmax())]),
                         float(min(start[0].max(), start[1].max())), len(lengths) / games,
                         float(np.mean(lengths)) if lengths else float("nan"))


def self_play(variant: PHCVariant, steps: int, seed: int) -> GreedyOutcome:
    """§4.4.2: ``steps`` joint actions of self-play from uniform policies, then greedy play."""
    rng = np.random.default_rng(seed)
    a, b = PolicyHillClimber(gridnav_config(variant)), PolicyHillClimber(gridnav_config(variant))
    train(GridNavigation(rng), a, b, steps)
    return greedy_outcome(a, b, rng)
