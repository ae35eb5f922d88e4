"""The play language of §7.2.2 (Tables 7.2, 7.4, 7.5): text in, a frozen :class:`Play` out.

The format, line by line (blank lines and ``#`` comments ignored; keywords in any case)::

    PLAY <name>                        first line; the name is the rest of the line
    APPLICABLE <literal>...            one disjunct each: a conjunction of predicates
    DONE <result> <literal>...         result: succeeded, completed, aborted, failed
    TIMEOUT <seconds>                  optional; overrides the executor's default
    ROLE <n> <criterion>               an opponent role (also ``OROLE <n> <criterion>``),
                                       numbered from 0, before the team roles
    ROLE <n>                           a team role, numbered from 1 in order of priority,
      <tactic> <arguments>...          one tactic a line, in sequence (Table 7.6),
      none                             and ``none`` ends the sequence

A literal is a predicate of Table 7.3, ``!`` in front for negation, followed by its
parameters (``ball_x_gt 500``). A coordinate is ``{x y}``, with flags before the numbers:
``B`` ball-relative, ``S`` / ``O`` / ``SO`` the y-axis towards the ball's side / the
opponents' majority side / the ball's side, else the opponents' (the thesis describes these
axes but prints no syntax for them; the letters are keepout's). A region is a rectangle
``{R <coordinate> <coordinate> <width>}`` (the two coordinates end its centre line) or a
circle ``{C <coordinate> <radius>}`` (the thesis prints only rectangles). Lengths and speeds
in the text are millimetres and mm/s; angles radians; the parser converts to metres.

Opponent-role criteria (the thesis prints only ``closest_to_ball``): ``closest_to_ball``,
``closest_to_our_goal``, ``closest_to_their_goal``.

The parser reads tokens against fixed tables and never evaluates text. Any input, bytes
included, either parses or raises :class:`ParseError`, which names the file, the line and
what was expected.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from keepout.soccer.play import (
    Argument,
    Circle,
    Coordinate,
    Literal,
    OpponentRole,
    Play,
    Rectangle,
    Result,
    Role,
    TacticCall,
    Termination,
    Value,
    YAxis,
)
from keepout.soccer.predicates import PREDICATES, canonical_predicate
from keepout.soccer.tactic_specs import TACTICS, ParamKind, ParamSpec

#: Opponent-role criteria, in the order the executor will fill them.
OPPONENT_CRITERIA = ("closest_to_ball", "closest_to_our_goal", "closest_to_their_goal")

_MM_PER_M = 1000.0  # divide, so that 1400 mm is exactly 1.4 m
_TOKEN = re.compile(r"[{}]|[^\s{}]+")
_FLOAT = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]{1,4})?")
_INT = re.compile(r"[+-]?[0-9]{1,9}")
_FLAGS = re.compile(r"[BSO]+")
_KEYWORDS = ("PLAY", "APPLICABLE", "DONE", "TIMEOUT", "ROLE", "OROLE")


class ParseError(ValueError):
    """A play that does not follow the language: ``source:line: message``."""

    def __init__(self, source: str, line: int, message: str) -> None:
        super().__init__(f"{source}:{line}: {message}")
        self.source = source
        self.line = line
        self.message = message


@dataclass
class _Line:
    """The tokens of one line and a cursor over them."""

    lineno: int
    tokens: list[str]
    source: str
    pos: int = field(default=0)

    def error(self, message: str) -> ParseError:
        return ParseError(self.source, self.lineno, message)

    def peek(self) -> str | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self, expected: str) -> str:
        token = self.peek()
        if token is None:
            raise self.error(f"expected {expected}, found the end of the line")
        self.pos += 1
        return token

    def expect(self, token: str, expected: str) -> None:
        found = self.take(expected)
        if found != token:
            raise self.error(f"expected {expected}, found {found!r}")

    def number(self, expected: str) -> float:
        token = self.take(expected)
        if not _FLOAT.fullmatch(token):
            raise self.error(f"expected {expected} (a number), found {token!r}")
        value = float(token)
        if abs(value) > 1e12:
            raise self.error(f"{expected} out of range: {token!r}")
        return value

    def integer(self, expected: str) -> int:
        token = self.take(expected)
        if not _INT.fullmatch(token):
            raise self.error(f"expected {expected} (an integer), found {token!r}")
        return int(token)

    def end(self, after: str) -> None:
        token = self.peek()
        if token is not None:
            raise self.error(f"unexpected {token!r} after {after}")


def _lines(text: str, source: str) -> list[_Line]:
    lines = []
    for number, raw in enumerate(text.split("\n"), start=1):
        tokens = _TOKEN.findall(raw.split("#", 1)[0])
        if tokens:
            lines.append(_Line(number, tokens, source))
    return lines


def _coordinate(line: _Line, what: str) -> Coordinate:
    line.expect("{", f"{what} ('{{' to open a coordinate)")
    flags = ""
    while (token := line.peek()) is not None and _FLAGS.fullmatch(token):
        flags += line.take("a flag")
    if len(set(flags)) != len(flags):
        raise line.error(f"repeated coordinate flag in {flags!r}")
    x = line.number(f"x (mm) of {what}")
    y = line.number(f"y (mm) of {what}")
    line.expect("}", f"'}}' to close {what}")
    axis = "".join(letter for letter in "SO" if letter in flags)
    return Coordinate(x / _MM_PER_M, y / _MM_PER_M, ball_relative="B" in flags,
                      y_axis=YAxis(axis))


def _distance(line: _Line, what: str) -> float:
    value = line.number(f"{what} (mm)")
    if value < 0:
        raise line.error(f"{what} must be >= 0, got {value:g}")
    return value / _MM_PER_M


def _region(line: _Line, what: str) -> Rectangle | Circle:
    line.expect("{", f"{what} ('{{R' or '{{C' to open a region)")
    shape = line.take(f"R or C to begin {what}")
    if shape == "R":
        start = _coordinate(line, "the rectangle's first coordinate")
        end = _coordinate(line, "the rectangle's second coordinate")
        region: Rectangle | Circle = Rectangle(start, end, _distance(line, "its width"))
    elif shape == "C":
        centre = _coordinate(line, "the circle's centre")
        radius = _distance(line, "its radius")
        if radius == 0:
            raise line.error("a circle's radius must be > 0")
        region = Circle(centre, radius)
    else:
        raise line.error(f"expected R (rectangle) or C (circle) in {what}, found {shape!r}")
    line.expect("}", f"'}}' to close {what}")
    return region


def _argument(line: _Line, tactic: str, param: ParamSpec) -> list[Argument]:
    what = f"{tactic}'s <{param.name}>"
    kind = param.kind
    if kind is ParamKind.COORDINATE:
        value: Value = _coordinate(line, what)
    elif kind is ParamKind.REGION:
        value = _region(line, what)
    elif kind is ParamKind.DISTANCE:
        value = _distance(line, what)
    elif kind is ParamKind.SPEED:
        value = line.number(f"{what} (mm/s)") / _MM_PER_M
    elif kind in (ParamKind.ANGLE, ParamKind.ANGULAR_SPEED):
        value = line.number(f"{what} (rad)" if kind is ParamKind.ANGLE else f"{what} (rad/s)")
    elif kind is ParamKind.SIDE:
        value = line.integer(f"{what}: -1, 0 or 1")
        if value not in (-1, 0, 1):
            raise line.error(f"expected {what}: -1, 0 or 1, found {value}")
    elif kind in (ParamKind.ROLE, ParamKind.OPPONENT_ROLE):
        value = line.integer(f"{what} ({kind.value} number)")
    else:
        word = line.take(f"{what}: one of {', '.join(sorted(set(param.aliases.values())))}")
        canonical = param.canonical(word)
        if canonical is None:
            raise line.error(f"expected {what}: one of "
                             f"{', '.join(sorted(set(param.aliases.values())))}, "
                             f"found {word!r}")
        arguments = [Argument(param.name, kind, canonical)]
        for follow in param.follow.get(canonical, ()):
            arguments += _argument(line, tactic, follow)
        return arguments
    return [Argument(param.name, kind, value)]


def _tactic(line: _Line) -> TacticCall:
    name = line.take("a tactic")
    spec = TACTICS.get(name)
    if spec is None:
        raise line.error(f"unknown tactic {name!r} (Table 7.6 lists the tactics)")
    arguments: list[Argument] = []
    try:
        for param in spec.params:
            if param.optional and line.peek() is None:
                break
            arguments += _argument(line, name, param)
    except ParseError as error:  # name the whole signature: the user sees what is missing
        raise line.error(f"{error.message} (usage: {spec.signature()})") from None
    line.end(f"the arguments of {name} (expected: {spec.signature()})")
    call = TacticCall(name, tuple(arguments), line.lineno)
    low, high = call.arg("min_dist"), call.arg("max_dist")
    if low is not None and high is not None and low > high:
        raise line.error(f"{name}: <min_dist> {low * 1000:g} mm exceeds <max_dist> "
                         f"{high * 1000:g} mm")
    return call


def _literals(line: _Line, where: str) -> tuple[Literal, ...]:
    literals = []
    while (token := line.peek()) is not None:
        line.pos += 1
        negated = token.startswith("!")
        word = token[1:] if negated else token
        if not word:
            raise line.error("expected a predicate right after '!'")
        name = canonical_predicate(word)
        if name is None:
            raise line.error(f"unknown predicate {word!r} (Table 7.3 lists the predicates)")
        args = []
        for kind in PREDICATES[name].params:
            if kind == "distance":
                args.append(line.number(f"{name}'s distance (mm)") / _MM_PER_M)
            else:
                count = line.integer(f"{name}'s count")
                if count < 0:
                    raise line.error(f"{name}'s count must be >= 0, got {count}")
                args.append(float(count))
        literals.append(Literal(name, tuple(args), negated, line.lineno))
    if not literals:
        raise line.error(f"expected at least one predicate after {where}")
    return tuple(literals)


def _check_references(play: Play, source: str) -> None:
    numbers = {role.number for role in play.roles}
    opponents = {role.number for role in play.opponent_roles}
    for role in play.roles:
        for call in role.tactics:
            for argument in call.args:
                if argument.kind is ParamKind.ROLE and (argument.value not in numbers
                                                        or argument.value == role.number):
                    raise ParseError(source, call.line,
                                     f"{call.tactic} refers to role {argument.value}: expected "
                                     f"another team role of this play ({sorted(numbers)})")
                if argument.kind is ParamKind.OPPONENT_ROLE and argument.value not in opponents:
                    raise ParseError(source, call.line,
                                     f"{call.tactic} refers to opponent role {argument.value}, "
                                     f"which the play does not define (e.g. "
                                     f"'ROLE {argument.value} closest_to_ball' before ROLE 1)")


def parse_play(text: str, source: str = "<play>") -> Play:
    """Parse one play; raise :class:`ParseError` naming ``source`` and the line."""
    lines = _lines(text, source)
    if not lines:
        raise ParseError(source, 1, "expected 'PLAY <name>', found an empty play")
    first = lines[0]
    if first.tokens[0].upper() != "PLAY":
        raise first.error(f"expected 'PLAY <name>' first, found {first.tokens[0]!r}")
    raw = text.split("\n")[first.lineno - 1].split("#", 1)[0]
    name = " ".join(raw.split()[1:])
    if not name:
        raise first.error("expected the play's name after PLAY")
    applicable: list[tuple[Literal, ...]] = []
    done: list[Termination] = []
    timeout: float | None = None
    opponent_roles: list[OpponentRole] = []
    roles: list[Role] = []
    index = 1
    while index < len(lines):
        line = lines[index]
        index += 1
        keyword = line.take("a keyword").upper()
        if keyword not in _KEYWORDS:
            expected = ("APPLICABLE, DONE, TIMEOUT or ROLE" if not roles else "ROLE")
            raise line.error(f"expected {expected}, found {line.tokens[0]!r}")
        if keyword == "PLAY":
            raise line.error("a second PLAY line: one play a file")
        if keyword in ("APPLICABLE", "DONE", "TIMEOUT") and roles:
            raise line.error(f"{keyword} after the team roles: expected ROLE")
        if keyword == "APPLICABLE":
            applicable.append(_literals(line, "APPLICABLE"))
        elif keyword == "DONE":
            word = line.take("a result: succeeded, completed, aborted or failed")
            try:
                result = Result(word.lower())
            except ValueError:
                raise line.error(f"expected a result (succeeded, completed, aborted or "
                                 f"failed), found {word!r}") from None
            done.append(Termination(result, _literals(line, f"DONE {result.value}"),
                                    line.lineno))
        elif keyword == "TIMEOUT":
            if timeout is not None:
                raise line.error("a second TIMEOUT")
            timeout = line.number("the timeout in seconds")
            if timeout <= 0:
                raise line.error(f"the timeout must be > 0 s, got {timeout:g}")
            line.end("TIMEOUT's seconds")
        else:
            number = line.integer("the role's number")
            if keyword == "OROLE" or line.peek() is not None:
                if roles:
                    raise line.error("an opponent role after the team roles: opponent roles "
                                     "come first")
                if number != len(opponent_roles):
                    raise line.error(f"expected opponent role {len(opponent_roles)}, "
                                     f"found {number}")
                criterion = line.take("an opponent-role criterion")
                if criterion not in OPPONENT_CRITERIA:
                    raise line.error(f"unknown opponent-role criterion {criterion!r} "
                                     f"(one of {', '.join(OPPONENT_CRITERIA)})")
                line.end("the criterion")
                opponent_roles.append(OpponentRole(number, criterion, line.lineno))
                continue
            if number != len(roles) + 1:
                raise line.error(f"expected ROLE {len(roles) + 1}, found ROLE {number}")
            tactics = []
            while True:
                if index >= len(lines):
                    last = lines[-1].lineno
                    raise ParseError(source, last, f"expected 'none' to end ROLE {number}, "
                                                   f"found the end of the play")
                step = lines[index]
                index += 1
                if step.tokens[0] == "none":
                    step.pos = 1
                    step.end(f"'none' (it ends ROLE {number} alone on its line)")
                    break
                if step.tokens[0].upper() in _KEYWORDS:
                    raise step.error(f"expected a tactic or 'none' to end ROLE {number}, "
                                     f"found {step.tokens[0]!r}")
                tactics.append(_tactic(step))
            if not tactics:
                raise lines[index - 1].error(f"expected at least one tactic in ROLE {number}")
            roles.append(Role(number, tuple(tactics), line.lineno))
    if not applicable:
        raise ParseError(source, lines[-1].lineno, "expected at least one APPLICABLE line")
    if not roles:
        raise ParseError(source, lines[-1].lineno, "expected at least one team ROLE")
    play = Play(name, tuple(applicable), tuple(done), timeout, tuple(opponent_roles),
                tuple(roles), source)
    _check_references(play, source)
    return play


def parse_bytes(data: bytes, source: str = "<play>") -> Play:
    """Parse a play from raw bytes (UTF-8, an optional byte-order mark)."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b"\n") + 1
        raise ParseError(source, line, "expected UTF-8 text") from None
    return parse_play(text, source)


def load_play(path: str | os.PathLike) -> Play:
    """Read and parse a play file."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as error:
        raise ValueError(f"{path}: cannot read the play ({error.strerror})") from None
    return parse_bytes(data, str(path))


def parse_tactic(text: str, source: str = "<tactic>") -> TacticCall:
    """One tactic with its arguments, as a play's role writes it (``shoot Aim``,
    ``defend_point {-1400 250} 500 1000``): millimetres in, metres out."""
    lines = _lines(text, source)
    if len(lines) != 1:
        raise ParseError(source, 1, f"expected one tactic on one line, got {text!r}")
    return _tactic(lines[0])
