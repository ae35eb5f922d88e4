"""A parsed play (§7.2.2): frozen dataclasses, SI units, every element with its line.

Coordinates are in the team's own frame: origin at the centre of the field, +x towards the
opponent's goal, metres. A :class:`Coordinate` keeps how the play meant it: absolute or
relative to the ball (``{B x y}``), and whether its y-axis flips with the side of the field
the ball is on (``S``), the side most opponents are on (``O``) or both (``SO``: the ball's
side, the opponents' when the ball is on the centre line). :meth:`Coordinate.resolve` turns
it into a field point once the match supplies the ball and the sign.

A reading note: the thesis says ``B`` marks a ball-relative coordinate, and keepout reads it
so. Yet Table 7.4 writes the pass region ``{ R { B 1000 0 } { B 700 0 } 500 }`` where Table
7.5 writes ``{ R { 1000 0 } { 700 0 } 500 }``, and Table 7.4's ball is in the opponent's
corner, where a ball-relative ``{B 1100 800}`` lies off the field; the CMDragons ``B`` may
have meant "y towards the ball's side". The parse records only what is written.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from keepout.soccer.tactic_specs import TACTICS, ParamKind
from keepout.soccer.vec2 import sign_or_one


class Result(enum.Enum):
    """The four outcomes of a play (§7.2.2)."""

    SUCCEEDED = "succeeded"
    COMPLETED = "completed"
    ABORTED = "aborted"
    FAILED = "failed"


class YAxis(enum.Enum):
    """Which way a coordinate's +y points."""

    FIXED = ""
    BALL_SIDE = "S"
    OPPONENT_SIDE = "O"
    BALL_THEN_OPPONENTS = "SO"


@dataclass(frozen=True)
class Coordinate:
    """A point, metres; ``ball_relative``: offset from the ball rather than from the centre."""

    x: float
    y: float
    ball_relative: bool = False
    y_axis: YAxis = YAxis.FIXED

    def resolve(self, ball: np.ndarray, y_sign: float = 1.0) -> np.ndarray:
        """The field point, given the ball's position and the sign the play's y-axis takes
        (+1 or -1; ignored for a ``FIXED`` axis)."""
        return np.array(self.resolve_xy(*np.asarray(ball, dtype=float)[:2].tolist(), y_sign))

    def resolve_xy(self, ball_x: float, ball_y: float,
                   y_sign: float = 1.0) -> tuple[float, float]:
        """:meth:`resolve` in Python floats (what a tactic's decision computes with)."""
        sign = 1.0 if self.y_axis is YAxis.FIXED else sign_or_one(y_sign)
        x, y = float(self.x), sign * self.y
        return (x + ball_x, y + ball_y) if self.ball_relative else (x, float(y))

    def text(self) -> str:
        flags = ("B" if self.ball_relative else "") + self.y_axis.value
        return "{" + " ".join([*([flags] if flags else []), _mm(self.x), _mm(self.y)]) + "}"


@dataclass(frozen=True)
class Rectangle:
    """A rectangle, not necessarily axis-aligned: the segment ``start``-``end`` is its centre
    line and ``width`` (m) its full extent across it."""

    start: Coordinate
    end: Coordinate
    width: float

    def text(self) -> str:
        return f"{{R {self.start.text()} {self.end.text()} {_mm(self.width)}}}"


@dataclass(frozen=True)
class Circle:
    """A disc: ``centre`` and ``radius`` (m)."""

    centre: Coordinate
    radius: float

    def text(self) -> str:
        return f"{{C {self.centre.text()} {_mm(self.radius)}}}"


Region = Rectangle | Circle
Value = float | int | str | Coordinate | Rectangle | Circle


@dataclass(frozen=True)
class Argument:
    """One tactic argument: the parameter's name (Table 7.6) and its parsed value."""

    name: str
    kind: ParamKind
    value: Value


@dataclass(frozen=True)
class TacticCall:
    """One step of a role: a tactic of Table 7.6 with its arguments, in order."""

    tactic: str
    args: tuple[Argument, ...]
    line: int

    @property
    def active(self) -> bool:
        return TACTICS[self.tactic].active

    def arg(self, name: str) -> Value | None:
        """The argument named ``name``, or None when the (optional) parameter was left out."""
        for argument in self.args:
            if argument.name == name:
                return argument.value
        return None

    def text(self) -> str:
        return " ".join([self.tactic, *(_value_text(a.value, a.kind) for a in self.args)])


@dataclass(frozen=True)
class Literal:
    """A state predicate of Table 7.3 (canonical name), its arguments (metres, or a count)
    and whether it is negated (``!``)."""

    predicate: str
    args: tuple[float, ...]
    negated: bool
    line: int

    def text(self) -> str:
        from keepout.soccer.predicates import PREDICATES

        kinds = PREDICATES[self.predicate].params
        words = [_mm(a) if k == "distance" else str(int(a)) for a, k in zip(self.args, kinds,
                                                                            strict=True)]
        return " ".join([("!" if self.negated else "") + self.predicate, *words])


@dataclass(frozen=True)
class Termination:
    """A ``DONE`` line: the play ends with ``result`` when every literal holds."""

    result: Result
    conjunction: tuple[Literal, ...]
    line: int


@dataclass(frozen=True)
class OpponentRole:
    """An opponent role, filled by the opponent that best meets ``criterion``."""

    number: int
    criterion: str
    line: int


@dataclass(frozen=True)
class Role:
    """A team role: the tactics its robot runs in sequence (the list ended by ``none``)."""

    number: int
    tactics: tuple[TacticCall, ...]
    line: int


@dataclass(frozen=True)
class Play:
    """A play: applicability (a DNF: any conjunction), terminations, an optional timeout (s;
    None: the executor's default), opponent roles and team roles, in order of priority."""

    name: str
    applicable: tuple[tuple[Literal, ...], ...]
    done: tuple[Termination, ...]
    timeout: float | None
    opponent_roles: tuple[OpponentRole, ...]
    roles: tuple[Role, ...]
    source: str

    def describe(self) -> str:
        """The parsed structure, one element a line, SI units, with source lines."""
        out = [f"play {self.name!r} (from {self.source})"]
        for i, conjunction in enumerate(self.applicable):
            out.append(f"  applicable, disjunct {i + 1}: " + " AND ".join(
                _literal_si(lit) for lit in conjunction) + f"  [line {conjunction[0].line}]")
        for d in self.done:
            out.append(f"  done -> {d.result.value} when " + " AND ".join(
                _literal_si(lit) for lit in d.conjunction) + f"  [line {d.line}]")
        out.append("  timeout: " + (f"{self.timeout:g} s" if self.timeout is not None
                                    else "the executor's default"))
        for o in self.opponent_roles:
            out.append(f"  opponent role {o.number}: {o.criterion}  [line {o.line}]")
        for role in self.roles:
            out.append(f"  role {role.number}  [line {role.line}]")
            for step, call in enumerate(role.tactics, start=1):
                kind = "active" if call.active else "non-active"
                args = ", ".join(f"{a.name}={_value_si(a.value)}{_UNITS.get(a.kind, '')}"
                                 for a in call.args)
                out.append(f"    {step}. {call.tactic} ({kind}) {args}  [line {call.line}]")
        out += ["", "canonical text:", self.text()]
        return "\n".join(out)

    def text(self) -> str:
        """The play in the play language (canonical spellings, millimetres)."""
        lines = [f"PLAY {self.name}", ""]
        lines += ["APPLICABLE " + " ".join(lit.text() for lit in conj)
                  for conj in self.applicable]
        lines += [f"DONE {d.result.value} " + " ".join(lit.text() for lit in d.conjunction)
                  for d in self.done]
        if self.timeout is not None:
            lines.append(f"TIMEOUT {self.timeout:g}")
        if self.opponent_roles:
            lines += [""] + [f"ROLE {o.number} {o.criterion}" for o in self.opponent_roles]
        for role in self.roles:
            lines += ["", f"ROLE {role.number}"]
            lines += [f"  {call.text()}" for call in role.tactics] + ["  none"]
        return "\n".join(lines) + "\n"


_UNITS = {ParamKind.DISTANCE: " m", ParamKind.SPEED: " m/s", ParamKind.ANGLE: " rad",
          ParamKind.ANGULAR_SPEED: " rad/s"}


def _literal_si(literal: Literal) -> str:
    args = "".join(f" {a:g}" for a in literal.args)
    return ("NOT " if literal.negated else "") + literal.predicate + args


def _coordinate_si(c: Coordinate) -> str:
    origin = "ball + " if c.ball_relative else ""
    axis = f", y towards {c.y_axis.name.lower()}" if c.y_axis is not YAxis.FIXED else ""
    return f"{origin}({c.x:g} m, {c.y:g} m{axis})"


def _value_si(value: Value) -> str:
    if isinstance(value, Coordinate):
        return _coordinate_si(value)
    if isinstance(value, Rectangle):
        return (f"rectangle[{_coordinate_si(value.start)} to {_coordinate_si(value.end)}, "
                f"width {value.width:g} m]")
    if isinstance(value, Circle):
        return f"circle[{_coordinate_si(value.centre)}, radius {value.radius:g} m]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _mm(metres: float) -> str:
    return f"{metres * 1000.0:.6g}"


def _value_text(value: Value, kind: ParamKind) -> str:
    if isinstance(value, Coordinate | Rectangle | Circle):
        return value.text()
    if kind in (ParamKind.DISTANCE, ParamKind.SPEED):
        return _mm(float(value))
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)
