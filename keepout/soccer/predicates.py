"""The state predicates of Table 7.3, by name, and their truth on a :class:`TeamView`.

Canonical names use underscores and the ``ball_`` prefix, as the body of §7.2.2 writes them
(``ball_x_gt X``, ``ball_in_their_corner``). Accepted as well, because the thesis prints
them: dots for underscores (Table 7.3's ``ball.in.their.corner``, ``ball_x.gt``,
``nopponents.our_side``) and ``in_their_corner``/``in_our_corner`` without the prefix
(Table 7.4). Distances in a play are millimetres; the parser hands metres to the tests here.

keepout's reading of what the thesis leaves open:

* possession now is the newest entry of the view's possession history (the match fills it
  with :func:`keepout.soccer.view.possession_now`);
* **offense** (§7.2.2: "a fairly complex combination of the present and past possession of
  the ball and its present and past position"): we are on offense when we have the ball;
  not when they have it; when it is loose, the last team that had it keeps the attack
  unless the ball has since gone deep into that team's own half (beyond the midfield band),
  and with no possessor in the history, or past that point, the ball's side decides
  (x > 0: offense). **defense** is its complement;
* ``ball_their_side``/``ball_our_side``: the ball's half (x > 0 / x < 0); ``ball_midfield``:
  |x| within the field's midfield band; corners: within ``corner_depth`` of a goal line and
  ``corner_width`` of a side wall;
* ``nopponents_our_side N``: at least N opponents have x < 0.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from keepout.soccer.play import Literal, Play, Result, YAxis
from keepout.soccer.view import GameState, Possession, TeamView


@dataclass(frozen=True)
class PredicateSpec:
    """A predicate: its canonical name, its parameters' kinds (``"distance"``, in mm in the
    text and m after parsing, or ``"count"``) and its test."""

    name: str
    params: tuple[str, ...]
    test: Callable[[TeamView, tuple[float, ...]], bool]


def is_offense(view: TeamView) -> bool:
    """The offense predicate as the module docstring reads §7.2.2."""
    now = view.possession
    if now is not Possession.LOOSE:
        return now is Possession.OURS
    x = float(view.ball_position[0])
    band = view.field.midfield_half_depth
    last = next((p for p in reversed(view.possession_history) if p is not Possession.LOOSE),
                Possession.LOOSE)
    if last is Possession.OURS and x >= -band:
        return True
    if last is Possession.THEIRS and x <= band:
        return False
    return x > 0.0


def _in_corner(view: TeamView, theirs: bool) -> bool:
    x, y = (float(v) for v in view.ball_position)
    f = view.field
    near_goal_line = (x >= f.length / 2 - f.corner_depth if theirs
                      else x <= -(f.length / 2 - f.corner_depth))
    return near_goal_line and abs(y) >= f.width / 2 - f.corner_width


def _state(state: GameState) -> Callable[[TeamView, tuple[float, ...]], bool]:
    return lambda view, args: view.game_state is state


def _spec(name: str, test: Callable[[TeamView, tuple[float, ...]], bool],
          *params: str) -> PredicateSpec:
    return PredicateSpec(name, params, test)


_SPECS = (
    _spec("offense", lambda v, a: is_offense(v)),
    _spec("defense", lambda v, a: not is_offense(v)),
    _spec("their_ball", lambda v, a: v.possession is Possession.THEIRS),
    _spec("our_ball", lambda v, a: v.possession is Possession.OURS),
    _spec("loose_ball", lambda v, a: v.possession is Possession.LOOSE),
    _spec("ball_their_side", lambda v, a: v.ball_position[0] > 0.0),
    _spec("ball_our_side", lambda v, a: v.ball_position[0] < 0.0),
    _spec("ball_midfield", lambda v, a: abs(v.ball_position[0]) <= v.field.midfield_half_depth),
    _spec("ball_in_our_corner", lambda v, a: _in_corner(v, theirs=False)),
    _spec("ball_in_their_corner", lambda v, a: _in_corner(v, theirs=True)),
    _spec("nopponents_our_side",
          lambda v, a: int(np.sum(v.opponent_positions[:, 0] < 0.0)) >= a[0], "count"),
    _spec("ball_x_gt", lambda v, a: v.ball_position[0] > a[0], "distance"),
    _spec("ball_x_lt", lambda v, a: v.ball_position[0] < a[0], "distance"),
    _spec("ball_absy_gt", lambda v, a: abs(v.ball_position[1]) > a[0], "distance"),
    _spec("ball_absy_lt", lambda v, a: abs(v.ball_position[1]) < a[0], "distance"),
    *(_spec(state.value, _state(state)) for state in GameState if state is not GameState.PLAY),
)

#: Table 7.3's predicates by canonical name.
PREDICATES: Mapping[str, PredicateSpec] = MappingProxyType({s.name: s for s in _SPECS})

#: Spellings the thesis prints that differ from the canonical name by more than dots.
ALIASES: Mapping[str, str] = MappingProxyType({
    "in_their_corner": "ball_in_their_corner",
    "in_our_corner": "ball_in_our_corner",
})


def canonical_predicate(word: str) -> str | None:
    """The canonical name of a predicate spelled ``word``, or None if there is none."""
    name = word.replace(".", "_")
    name = ALIASES.get(name, name)
    return name if name in PREDICATES else None


def holds(literal: Literal, view: TeamView) -> bool:
    """Whether one (possibly negated) predicate is true on ``view``."""
    value = bool(PREDICATES[literal.predicate].test(view, literal.args))
    return value != literal.negated


def all_hold(conjunction: Sequence[Literal], view: TeamView) -> bool:
    return all(holds(literal, view) for literal in conjunction)


def applicable(play: Play, view: TeamView) -> bool:
    """Whether any of the play's ``APPLICABLE`` conjunctions holds."""
    return any(all_hold(conjunction, view) for conjunction in play.applicable)


def done(play: Play, view: TeamView) -> Result | None:
    """The result of the first ``DONE`` condition that holds, or None."""
    for termination in play.done:
        if all_hold(termination.conjunction, view):
            return termination.result
    return None


def y_sign(axis: YAxis, view: TeamView) -> float:
    """The sign of +y for a coordinate with this axis: towards the ball's side, the side
    most opponents are on, or the ball's unless it is within the dead band of the centre
    line (then the opponents'). Ties and a centred ball give +1."""
    ball_y = float(view.ball_position[1])
    opponents = float(np.sum(np.sign(view.opponent_positions[:, 1])))
    ball_side = float(np.sign(ball_y)) or 1.0
    opponent_side = float(np.sign(opponents)) or 1.0
    if axis is YAxis.BALL_SIDE:
        return ball_side
    if axis is YAxis.OPPONENT_SIDE:
        return opponent_side
    if axis is YAxis.BALL_THEN_OPPONENTS:
        return ball_side if abs(ball_y) > view.field.centre_dead_band else opponent_side
    return 1.0
