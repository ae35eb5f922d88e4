"""Restricted policy spaces and restricted equilibria in matrix games (thesis chapter 5).

A limited player cannot play every mixed strategy. Here its *restricted policy space*
(Definition 9: a non-empty compact subset of its strategies) is the convex hull of a few
*basis strategies* — distributions over its actions. The same object is the *implicit game*
of Definition 8 for one state: the player's implicit actions are the basis rows, each a
stochastic explicit action ``tau_i(a_hat, a)``, and the implicit game's payoff is
``R_hat(a_hat) = sum_a R(a) prod_i tau_i(a_hat_i, a_i)``.

Definitions 10-12: a *restricted best response* is a policy in the player's space that
maximises its value against the others; a *restricted equilibrium* is a joint policy where
every player plays one. Payoffs are linear in each player's strategy, so against fixed
opponents the best value over a hull is the best value of a basis strategy, and the
restricted best-response set is the face spanned by the maximising basis strategies.

When is an equilibrium guaranteed?  (Section 5.2.2; :func:`existence_guarantee` encodes it.)

* Fact 1 — not in general: rock-paper-scissors with both players restricted to
  deterministic policies (a non-convex space) has none (:func:`pure_restricted_equilibria`
  says so).
* Theorem 3 — repeated games (one state) with every restricted space convex: one exists
  (Rosen's concave games). Every :class:`Restriction` here is convex, so every restricted
  matrix game solved by :func:`solve_zero_sum` has one, and WoLF-PHC has a fixed point to
  converge to (§5.3).
* Fact 5 — stochastic games with convex spaces: not in general (Figure 5.2).
* Theorem 4 — discounted stochastic games with *statewise* convex spaces (a product over
  states of convex sets, Definition 13): one exists.
* Theorem 5 — no-control stochastic games (transitions independent of all actions), convex
  spaces, discounted or average reward: one exists.
* Theorem 6 — single-controller stochastic games (transitions depend only on player 1),
  discounted, player 1's space statewise convex and the others' convex: one exists.
* Theorem 7 — team games (all payoffs equal), any non-empty compact spaces: one exists (a
  joint maximiser of the common value).

Zero-sum restricted games are solved exactly as linear programs (§2.3.2's LP, over the
basis weights) with scipy's HiGHS. A zero-sum game's equilibrium strategies form a
polytope per player (interchangeable, equal value), which may be more than a point — the
column player of Colonel Blotto has a segment — so the solution reports every player's
whole set (its vertices) and distances are measured to the set.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from itertools import combinations, product

import numpy as np
from scipy.optimize import linprog

from keepout.learning.games.matrix import MatrixGame
from keepout.learning.hull import distance_to_hull

#: Tolerance on probabilities (rows of a basis must sum to one within it).
PROBABILITY_TOL = 1e-9
#: Tolerance on payoffs when judging optimality and tight constraints.
VALUE_TOL = 1e-7
_MAX_VERTEX_CANDIDATES = 200_000


@dataclass(frozen=True, eq=False)
class Restriction:
    """A player's restricted policy space: the convex hull of its basis strategies.

    Attributes:
        basis: ``(k, |A_i|)``; row j is basis strategy j, a distribution over the player's
            explicit actions (Definition 8's ``tau_i(j, ·)``).
        name: short label for tables and the command line.
    """

    basis: np.ndarray
    name: str = ""

    def __post_init__(self) -> None:
        basis = np.array(self.basis, dtype=np.float64)
        label = f"restriction {self.name!r}" if self.name else "restriction"
        if basis.ndim != 2 or basis.shape[0] < 1 or basis.shape[1] < 1:
            raise ValueError(f"{label}: basis must be a non-empty (k, |A_i|) array, "
                             f"got shape {basis.shape}")
        if not np.isfinite(basis).all():
            raise ValueError(f"{label}: basis has non-finite entries")
        if (basis < -PROBABILITY_TOL).any():
            raise ValueError(f"{label}: basis strategy {int(np.argwhere(basis < 0)[0, 0])} "
                             f"has a negative probability")
        sums = basis.sum(axis=1)
        bad = np.flatnonzero(np.abs(sums - 1.0) > PROBABILITY_TOL)
        if bad.size:
            raise ValueError(f"{label}: basis strategy {int(bad[0])} sums to "
                             f"{sums[bad[0]]:.6g}, not 1")
        basis = np.clip(basis, 0.0, None)
        basis.setflags(write=False)
        object.__setattr__(self, "basis", basis / basis.sum(axis=1, keepdims=True))

    @classmethod
    def unrestricted(cls, n_actions: int) -> Restriction:
        """Every mixed strategy: the hull of the pure strategies."""
        return cls(np.eye(n_actions), "none")

    @property
    def n_basis(self) -> int:
        return self.basis.shape[0]

    @property
    def n_actions(self) -> int:
        return self.basis.shape[1]

    def strategy(self, weights: np.ndarray) -> np.ndarray:
        """The explicit mixed strategy of a mixture of the basis strategies."""
        return np.asarray(weights, dtype=np.float64) @ self.basis

    def contains(self, strategy: np.ndarray, tol: float = PROBABILITY_TOL) -> bool:
        """Whether ``strategy`` lies in the hull (within ``tol`` in Euclidean distance)."""
        return bool(distance_to_hull(np.asarray(strategy, dtype=np.float64), self.basis)
                    <= tol)


def _restrictions(game: MatrixGame,
                  restrictions: Sequence[Restriction | None]) -> tuple[Restriction, ...]:
    """One restriction per player, ``None`` meaning unrestricted; checked against the game."""
    if len(restrictions) != game.n_players:
        raise ValueError(f"{game.name} has {game.n_players} players, got "
                         f"{len(restrictions)} restrictions")
    out = []
    for i, r in enumerate(restrictions):
        r = Restriction.unrestricted(game.n_actions(i)) if r is None else r
        if r.n_actions != game.n_actions(i):
            raise ValueError(f"restriction {r.name!r} is over {r.n_actions} actions but "
                             f"player {i + 1} of {game.name} has {game.n_actions(i)}")
        out.append(r)
    return tuple(out)


def implicit_payoffs(game: MatrixGame,
                     restrictions: Sequence[Restriction | None]) -> np.ndarray:
    """``R_hat[i, j_1, ..., j_n]``: player i's expected payoff when each player p plays its
    basis strategy ``j_p`` (Definition 8 with one state)."""
    payoffs = game.payoffs
    for p, r in enumerate(_restrictions(game, restrictions)):
        payoffs = np.moveaxis(np.tensordot(payoffs, r.basis, axes=([1 + p], [1])), -1, 1 + p)
    return payoffs


def implicit_game(game: MatrixGame, restrictions: Sequence[Restriction | None],
                  name: str | None = None) -> MatrixGame:
    """The implicit game whose actions are the players' basis strategies."""
    return MatrixGame(name or f"{game.name}-implicit", implicit_payoffs(game, restrictions),
                      None)


@dataclass(frozen=True)
class RestrictedEquilibrium:
    """The solution of a two-player zero-sum restricted game.

    Attributes:
        value: player 1's expected payoff at every restricted equilibrium (player 2 gets
            ``-value``).
        weights: one equilibrium's mixture over each player's basis strategies.
        strategies: the same equilibrium in explicit actions, one per player.
        sets: per player, ``(m_i, |A_i|)`` vertices of its set of restricted equilibrium
            strategies (explicit actions); one row when the set is a point. The joint set
            is their product (zero-sum equilibria are interchangeable).
    """

    value: float
    weights: tuple[np.ndarray, ...]
    strategies: tuple[np.ndarray, ...]
    sets: tuple[np.ndarray, ...]

    def distance(self, strategies: Sequence[np.ndarray]) -> np.ndarray:
        """Distance of joint strategies to the equilibrium set: ``sqrt(sum_i d_i^2)``.

        ``strategies[i]`` is player i's ``(|A_i|,)`` strategy or ``(n, |A_i|)`` history.
        """
        parts = [distance_to_hull(s, v) ** 2 for s, v in zip(strategies, self.sets,
                                                              strict=True)]
        return np.sqrt(np.sum(parts, axis=0))


def _zero_sum_check(game: MatrixGame) -> None:
    if game.n_players != 2:
        raise ValueError(f"{game.name}: the LP solves two-player games, not {game.n_players}")
    scale = max(1.0, float(np.abs(game.payoffs).max()))
    if np.abs(game.payoffs[0] + game.payoffs[1]).max() > 1e-12 * scale:
        raise ValueError(f"{game.name} is not zero-sum (R_1 + R_2 != 0): use "
                         f"is_restricted_equilibrium or pure_restricted_equilibria")


def _maximin(a: np.ndarray) -> tuple[np.ndarray, float]:
    """Weights over rows maximising the worst column of ``a`` ``(k, m)``, and that value."""
    k, m = a.shape
    cost = np.zeros(k + 1)
    cost[-1] = -1.0  # maximise v
    upper = np.hstack([-a.T, np.ones((m, 1))])  # v - (a^T w)_c <= 0
    equal = np.hstack([np.ones((1, k)), np.zeros((1, 1))])
    result = linprog(cost, A_ub=upper, b_ub=np.zeros(m), A_eq=equal, b_eq=[1.0],
                     bounds=[(0.0, None)] * k + [(None, None)], method="highs")
    if result.status != 0:
        raise RuntimeError(f"HiGHS failed on the restricted game: {result.message}")
    weights = np.clip(result.x[:k], 0.0, None)
    return weights / weights.sum(), float(result.x[-1])


def _simplex_face_vertices(a: np.ndarray, value: float) -> np.ndarray:
    """Vertices of ``{w >= 0, sum w = 1, a^T w >= value}`` for ``a`` ``(k, m)``.

    A vertex makes ``k - 1`` of the ``k + m`` inequalities tight; small games have few.
    """
    k, m = a.shape
    rows = np.vstack([-np.eye(k), -a.T])  # rows @ w <= bounds
    bounds = np.concatenate([np.zeros(k), -np.full(m, value)])
    n_candidates = math.comb(k + m, k - 1)
    if n_candidates > _MAX_VERTEX_CANDIDATES:
        raise ValueError(f"restricted game too large to enumerate its equilibrium set "
                         f"({n_candidates} candidate vertices)")
    found: list[np.ndarray] = []
    for tight in combinations(range(k + m), k - 1):
        system = np.vstack([rows[list(tight)], np.ones((1, k))])
        if abs(np.linalg.det(system)) < 1e-12:
            continue
        w = np.linalg.solve(system, np.append(bounds[list(tight)], 1.0))
        if (rows @ w <= bounds + VALUE_TOL).all() and not any(
                np.abs(w - f).max() < 1e-9 for f in found):
            found.append(w)
    return np.array(found)


def _extreme_points(points: np.ndarray) -> np.ndarray:
    """The points that are not in the hull of the others (duplicates merged)."""
    unique: list[np.ndarray] = []
    for p in points:
        if not any(np.abs(p - u).max() < 1e-9 for u in unique):
            unique.append(p)
    pts = np.array(unique)
    keep = [i for i in range(len(pts))
            if len(pts) == 1 or distance_to_hull(pts[i], np.delete(pts, i, axis=0)) > 1e-9]
    return pts[keep]


def solve_zero_sum(game: MatrixGame,
                   restrictions: Sequence[Restriction | None]) -> RestrictedEquilibrium:
    """The restricted equilibria of a two-player zero-sum matrix game, by LP (HiGHS).

    Theorem 3 guarantees one exists (the hulls are convex and the game has one state).
    """
    _zero_sum_check(game)
    rs = _restrictions(game, restrictions)
    a = implicit_payoffs(game, rs)[0]  # player 1's payoff over basis pairs
    w1, v1 = _maximin(a)
    w2, v2 = _maximin(-a.T)
    v2 = -v2
    scale = max(1.0, float(np.abs(a).max()))
    if abs(v1 - v2) > VALUE_TOL * scale:
        raise RuntimeError(f"LP values disagree ({v1} v. {v2}): numerical trouble")
    value = 0.5 * (v1 + v2)
    sets = (_extreme_points(_simplex_face_vertices(a, value) @ rs[0].basis),
            _extreme_points(_simplex_face_vertices(-a.T, -value) @ rs[1].basis))
    return RestrictedEquilibrium(value, (w1, w2), (rs[0].strategy(w1), rs[1].strategy(w2)),
                                 sets)


def _payoff_against(game: MatrixGame, player: int,
                    strategies: Sequence[np.ndarray]) -> np.ndarray:
    """Player's expected payoff for each of its explicit actions against the others."""
    value = game.payoffs[player]
    for p in reversed(range(game.n_players)):
        if p != player:
            value = np.tensordot(value, strategies[p], axes=([p], [0]))
    return value


def restricted_best_response(game: MatrixGame, restrictions: Sequence[Restriction | None],
                             strategies: Sequence[np.ndarray],
                             player: int) -> tuple[float, np.ndarray]:
    """Definition 10 against fixed opponents: the best value in the player's space and the
    basis strategies (rows) whose hull is the restricted best-response set."""
    rs = _restrictions(game, restrictions)
    per_basis = rs[player].basis @ _payoff_against(game, player, strategies)
    best = float(per_basis.max())
    scale = max(1.0, float(np.abs(game.payoffs).max()))
    return best, rs[player].basis[per_basis >= best - VALUE_TOL * scale]


def is_restricted_equilibrium(game: MatrixGame, restrictions: Sequence[Restriction | None],
                              strategies: Sequence[np.ndarray],
                              tol: float = VALUE_TOL) -> bool:
    """Definition 12 for any matrix game: every strategy is in its player's space and no
    player gains more than ``tol`` by another strategy of its space."""
    rs = _restrictions(game, restrictions)
    strategies = [np.asarray(s, dtype=np.float64) for s in strategies]
    for i, (r, s) in enumerate(zip(rs, strategies, strict=True)):
        if s.shape != (r.n_actions,):
            raise ValueError(f"player {i + 1}'s strategy has shape {s.shape}, "
                             f"expected ({r.n_actions},)")
        if not r.contains(s, 1e-7):
            raise ValueError(f"player {i + 1}'s strategy {np.round(s, 6).tolist()} is not "
                             f"in its restricted space {r.name!r}")
    for i in range(game.n_players):
        best, _ = restricted_best_response(game, rs, strategies, i)
        if game.expected_payoffs(strategies)[i] < best - tol:
            return False
    return True


def pure_restricted_equilibria(game: MatrixGame, restrictions: Sequence[Restriction | None]
                               ) -> list[tuple[int, ...]]:
    """Joint basis indices that are restricted equilibria when each player may play only
    its basis strategies themselves (a finite, non-convex space such as the deterministic
    policies of Fact 1; ``None`` gives a player its pure strategies). Empty when none
    exists."""
    payoffs = implicit_payoffs(game, restrictions)
    scale = max(1.0, float(np.abs(payoffs).max()))
    found = []
    for joint in product(*(range(n) for n in payoffs.shape[1:])):
        stable = True
        for i in range(game.n_players):
            index = list(joint)
            index[i] = slice(None)
            if payoffs[(i, *index)].max() > payoffs[(i, *joint)] + VALUE_TOL * scale:
                stable = False
                break
        if stable:
            found.append(joint)
    return found


@dataclass(frozen=True)
class Setting:
    """What is known of a game and its players' restricted spaces (Section 5.2.2).

    Attributes:
        n_states: states of the stochastic game (1 for a repeated matrix game).
        convex: every player's restricted space is convex.
        statewise_convex: every player's space is a product over states of convex sets.
        discounted: discounted reward (else average reward).
        transitions: "general", "no-control" (independent of all actions) or
            "single-controller" (depend on player 1's actions only).
        controller_statewise_convex: player 1's space is statewise convex.
        team: all players receive the same payoffs.
    """

    n_states: int = 1
    convex: bool = True
    statewise_convex: bool = False
    discounted: bool = True
    transitions: str = "general"
    controller_statewise_convex: bool = False
    team: bool = False

    def __post_init__(self) -> None:
        if self.transitions not in ("general", "no-control", "single-controller"):
            raise ValueError(f"unknown transition structure {self.transitions!r}")
        if self.n_states < 1:
            raise ValueError("a game has at least one state")


def existence_guarantee(setting: Setting) -> str | None:
    """The result of Section 5.2.2 that guarantees a restricted equilibrium, or None when
    none does (Fact 1: non-convex spaces; Fact 5: convex spaces in stochastic games)."""
    s = setting
    if s.team:
        return "Theorem 7 (team game)"
    if s.n_states == 1 and s.convex:
        return "Theorem 3 (repeated game, convex restricted spaces)"
    if s.discounted and s.statewise_convex:
        return "Theorem 4 (discounted, statewise convex)"
    if s.transitions == "no-control" and s.convex:
        return "Theorem 5 (no-control, convex)"
    if (s.transitions == "single-controller" and s.discounted and s.convex
            and s.controller_statewise_convex):
        return "Theorem 6 (single-controller, discounted, controller statewise convex)"
    return None


def matrix_guarantee(game: MatrixGame, convex: bool = True) -> str | None:
    """:func:`existence_guarantee` for a repeated matrix game."""
    team = bool(np.all(game.payoffs == game.payoffs[0]))
    return existence_guarantee(Setting(n_states=1, convex=convex, team=team))


def as_fraction(x: float, max_denominator: int = 1000) -> Fraction:
    """The nearest small rational, for printing exact-looking LP results."""
    return Fraction(float(x)).limit_denominator(max_denominator)


def format_strategy(strategy: np.ndarray) -> str:
    """``(1/3, 1/2, 1/6)``: a strategy as small rationals."""
    return "(" + ", ".join(str(as_fraction(p)) for p in strategy) + ")"
