"""Goofspiel's second seat as a single-agent Gymnasium ``Env``: a challenger (deep RL, or any
Gymnasium learner) bids against a frozen player one.

Registered as ``keepout/Goofspiel-v0`` on ``import keepout``::

    import gymnasium, keepout
    env = gymnasium.make("keepout/Goofspiel-v0", n=4, opponent="random")

The opponent is a :data:`~keepout.learning.games.goofspiel_exact.Bidder` (the probability
of each card of its sorted hand, as the exact enumeration reads it: a frozen GraWoLF policy
with its ε exploration, through :func:`frozen_bidder`), ``"random"``, ``"matcher"`` (bid the
upturned card) or a saved GraWoLF policy's path (``.npz``, seen through the learners'
coder). A step is one round; the episode is one game of ``n`` rounds.

Observation (``float32``, ``4 n`` entries, each block indexed by card ``1 .. n``): the
challenger's own hand, the opponent's hand, the deck with the upturned card (1 where a
card is still held), and the upturned card (one-hot). Action: the card to bid, ``a + 1``; a
card no longer held bids the held card nearest in value (ties to the lower), so every
action is legal and every legal bid has its own action. Reward: the round's points to the
challenger (+card won, -card lost, 0 on a tie) divided by the game's ``n (n + 1) / 2``, so
a game's return is minus player one's value as :mod:`~keepout.learning.games.goofspiel_exact`
states it.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium
import numpy as np
from gymnasium import spaces

from keepout.learning.games.goofspiel_exact import Bidder

OPPONENTS = ("random", "matcher")


def frozen_bidder(path: str | Path, n: int) -> Bidder:
    """A saved GraWoLF policy (``.npz``) frozen in seat one, seen through the learners'
    coder (:func:`~keepout.learning.games.goofspiel.goofspiel_coder`)."""
    from keepout.learning.games.goofspiel import goofspiel_coder
    from keepout.learning.games.goofspiel_exact import agent_bidder
    from keepout.learning.grawolf import GraWoLF

    learner = GraWoLF.load(path)
    return agent_bidder(learner.frozen(), goofspiel_coder(n, learner.config.table_size))


def named_bidder(opponent: str | Bidder, n: int) -> Bidder:
    """``opponent`` as a bidder: a name of :data:`OPPONENTS`, a ``.npz`` path or a bidder."""
    if callable(opponent):
        return opponent
    if opponent == "random":
        return lambda hand, opp, deck, card: np.full(len(hand), 1.0 / len(hand))
    if opponent == "matcher":
        return lambda hand, opp, deck, card: np.array([float(c == card) for c in hand])
    if str(opponent).endswith(".npz"):
        return frozen_bidder(opponent, n)
    raise ValueError(f"goofspiel opponent is one of {', '.join(OPPONENTS)}, a saved policy "
                     f"(.npz) or a bidder; got {opponent!r}")


def observe(n: int, own: tuple[int, ...], opp: tuple[int, ...], deck: tuple[int, ...],
            card: int) -> np.ndarray:
    """The observation of the module docstring for one state (also used to read a trained
    network's policy state by state)."""
    obs = np.zeros(4 * n, dtype=np.float32)
    for block, cards in enumerate((own, opp, deck)):
        obs[[block * n + c - 1 for c in cards]] = 1.0
    obs[3 * n + card - 1] = 1.0
    return obs


def legal_bid(hand: tuple[int, ...], action: int) -> int:
    """The card an action bids: card ``action + 1`` if held, else the nearest held one."""
    wanted = int(action) + 1
    return min(hand, key=lambda c: (abs(c - wanted), c))


class GoofspielEnv(gymnasium.Env):
    """Seat two of ``n``-card goofspiel against a frozen ``opponent`` in seat one."""

    metadata = {"render_modes": []}

    def __init__(self, n: int = 4, opponent: str | Bidder = "random",
                 render_mode: str | None = None) -> None:
        if int(n) != n or n < 2:
            raise ValueError(f"goofspiel needs at least 2 cards, got n={n!r}")
        if render_mode is not None:
            raise ValueError(f"no render modes, got render_mode={render_mode!r}")
        self.n = int(n)
        self.opponent = named_bidder(opponent, self.n)
        self.points = self.n * (self.n + 1) / 2
        self.observation_space = spaces.Box(0.0, 1.0, (4 * self.n,), np.float32)
        self.action_space = spaces.Discrete(self.n)
        self.render_mode = None
        self._hands: list[list[int]] = []
        self._deck: list[int] = []

    def _obs(self) -> np.ndarray:
        return observe(self.n, tuple(self._hands[1]), tuple(self._hands[0]),
                       tuple(sorted(self._deck)), self._deck[0])

    def reset(self, *, seed: int | None = None,
              options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        cards = list(range(1, self.n + 1))
        self._hands = [list(cards), list(cards)]
        self._deck = self.np_random.permutation(cards).tolist()
        return self._obs(), {}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict]:
        if not self._deck:
            raise RuntimeError("step() after the game ended: call reset() first")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an integer in 0..{self.n - 1}, got {action!r}")
        one, two = tuple(self._hands[0]), tuple(self._hands[1])
        deck, card = tuple(sorted(self._deck)), self._deck[0]
        p = np.asarray(self.opponent(one, two, deck, card), dtype=float)
        b1 = one[int(self.np_random.choice(len(one), p=p / p.sum()))]
        b2 = legal_bid(two, int(action))
        self._hands[0].remove(b1)
        self._hands[1].remove(b2)
        self._deck.pop(0)
        reward = card * float(np.sign(b2 - b1)) / self.points
        done = not self._deck
        obs = np.zeros(4 * self.n, dtype=np.float32) if done else self._obs()
        return obs, reward, done, False, {"bids": (b1, b2), "card": card}
