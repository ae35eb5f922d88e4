"""A team's own tracked view of a soccer match: what the predicates of Table 7.3 read.

Everything is in the team's own frame (origin at the centre, +x towards the opponent's goal,
metres), so one set of predicates serves both teams; the match mirrors the field for the
team that attacks -x. The match fills a :class:`TeamView` each decision from its trackers;
:func:`possession_now` is the rule it uses for the newest entry of the possession history.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np


class Possession(enum.IntEnum):
    """Who has the ball at one instant, from the team's side."""

    THEIRS = -1
    LOOSE = 0
    OURS = 1


class GameState(enum.Enum):
    """The referee's state, from the team's side (the set-play predicates of Table 7.3)."""

    PLAY = "play"
    OUR_KICKOFF = "our_kickoff"
    THEIR_KICKOFF = "their_kickoff"
    OUR_FREEKICK = "our_freekick"
    THEIR_FREEKICK = "their_freekick"
    OUR_PENALTY = "our_penalty"
    THEIR_PENALTY = "their_penalty"


@dataclass(frozen=True)
class FieldGeometry:
    """The field of §7.1.1 and the bands the predicates use (m). The thesis gives only the
    field's size; the bands are keepout's choices.

    Attributes:
        length: goal line to goal line (§7.1.1: 2.8 m).
        width: side wall to side wall (§7.1.1: 2.3 m).
        goal_width: between the posts (the 2002 small-size goal, about 0.5 m; Table 7.2's
            ``defend_point {-1400 ±250}`` sits on our posts).
        midfield_half_depth: ``ball_midfield`` holds while |x| <= this.
        corner_depth: a corner reaches this far from the goal line...
        corner_width: ...and this far from the side wall.
        possession_distance: a robot whose centre is this close to the ball can have it
            (robot radius 0.09 m + ball radius 0.0215 m + 0.04 m of dribbler reach).
        centre_dead_band: for a ``SO`` y-axis, the ball within this of y = 0 counts as on
            neither side, and the opponents' majority decides.
    """

    length: float = 2.8
    width: float = 2.3
    goal_width: float = 0.5
    midfield_half_depth: float = 0.3
    corner_depth: float = 0.4
    corner_width: float = 0.6
    possession_distance: float = 0.15
    centre_dead_band: float = 0.05

    def __post_init__(self) -> None:
        for name in ("length", "width", "goal_width", "midfield_half_depth", "corner_depth",
                     "corner_width", "possession_distance", "centre_dead_band"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(f"FieldGeometry.{name} must be finite and >= 0, got {value}")
        if self.length <= 0 or self.width <= 0:
            raise ValueError("FieldGeometry: length and width must be positive")


def _points(name: str, value: object, rows: int | None) -> np.ndarray:
    array = np.array(value, dtype=float)
    shape_ok = array.shape == (2,) if rows is None else (array.ndim == 2
                                                          and array.shape[1] == 2)
    if array.size == 0 and rows is not None:
        array = array.reshape(0, 2)
        shape_ok = True
    if not shape_ok:
        want = "(2,)" if rows is None else "(n, 2)"
        raise ValueError(f"TeamView.{name} must have shape {want}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"TeamView.{name} must be finite")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class TeamView:
    """One team's view at one decision, in its own frame.

    Attributes:
        ball_position: (2,) m.
        ball_velocity: (2,) m/s.
        own_positions: (n, 2) m, our field robots (the goalie included or not, as the match
            decides; the predicates here do not read it).
        opponent_positions: (m, 2) m.
        possession_history: who had the ball at each past decision, oldest first; the last
            entry is the present. Empty means unknown (treated as loose).
        game_state: the referee's state.
        field: the geometry.
    """

    ball_position: np.ndarray
    ball_velocity: np.ndarray
    own_positions: np.ndarray
    opponent_positions: np.ndarray
    possession_history: tuple[Possession, ...] = ()
    game_state: GameState = GameState.PLAY
    field: FieldGeometry = field(default_factory=FieldGeometry)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "ball_position", _points("ball_position", self.ball_position, None))
        set_(self, "ball_velocity", _points("ball_velocity", self.ball_velocity, None))
        set_(self, "own_positions", _points("own_positions", self.own_positions, 0))
        set_(self, "opponent_positions",
             _points("opponent_positions", self.opponent_positions, 0))
        set_(self, "possession_history",
             tuple(Possession(int(p)) for p in self.possession_history))
        if not isinstance(self.game_state, GameState):
            set_(self, "game_state", GameState(self.game_state))

    @property
    def possession(self) -> Possession:
        """Who has the ball now."""
        return self.possession_history[-1] if self.possession_history else Possession.LOOSE


def possession_now(ball: np.ndarray, own: np.ndarray, opponents: np.ndarray,
                   geometry: FieldGeometry) -> Possession:
    """The team whose robot is nearest the ball, if that robot is within
    ``possession_distance`` and strictly nearer than every robot of the other team."""
    ball = np.asarray(ball, dtype=float)

    def nearest(robots: np.ndarray) -> float:
        robots = np.asarray(robots, dtype=float).reshape(-1, 2)
        return float(np.min(np.linalg.norm(robots - ball, axis=1))) if len(robots) else np.inf

    ours, theirs = nearest(own), nearest(opponents)
    if min(ours, theirs) > geometry.possession_distance or ours == theirs:
        return Possession.LOOSE
    return Possession.OURS if ours < theirs else Possession.THEIRS
