"""The tactics of Tables 7.1 and 7.6 and the parameters each accepts in a play.

Only the signatures live here, so that the parser can check a play; what each tactic does
comes with the match. Parameters are typed by :class:`ParamKind`, which also fixes the unit
conversion the parser applies (the play text is in millimetres, keepout is in metres):

=================  ===============================  ==========================
kind               play text                        parsed value
=================  ===============================  ==========================
``COORDINATE``     ``{x y}``, ``{B x y}``           :class:`Coordinate` (m)
``REGION``         ``{R c1 c2 width}``, ``{C c r}`` ``Rectangle``/``Circle`` (m)
``DISTANCE``       mm                               float, m
``ANGLE``          rad (the thesis is silent)       float, rad
``SPEED``          mm/s                             float, m/s
``ANGULAR_SPEED``  rad/s                            float, rad/s
``SIDE``           ``-1``, ``0``, ``1``             int
``ROLE``           a team role's number             int
``OPPONENT_ROLE``  an opponent role's number        int
``CHOICE``         a keyword (aliases accepted)     the canonical keyword, str
=================  ===============================  ==========================

Spellings: ``shoot`` takes ``A``/``Aim``, ``N``/``NoAim``/``Noaim`` or ``D``/``Deflect``
followed by a role (Table 7.6 underlines the initials; Table 7.2 writes ``shoot A``, Table
7.7 ``shoot Aim`` and ``shoot NoAim``); the canonical keywords are ``aim``, ``noaim`` and
``deflect``. ``mark`` takes ``ball``/``our-goal``/``their-goal``/``shot`` (Table 7.6) or the
``from_`` forms of the plays (``mark 0 from_shot``, Table 7.5); canonical: ``from_ball``,
``from_our_goal``, ``from_their_goal``, ``from_shot``.

One choice of keepout's: Table 7.7 writes ``position_for_rebound`` with no region, so that
tactic's region is optional (the tactic then picks its own); every other region is required.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType


class ParamKind(enum.Enum):
    """What a tactic parameter is, and so how its text is read and converted."""

    COORDINATE = "coordinate"
    REGION = "region"
    DISTANCE = "distance"
    ANGLE = "theta"
    SPEED = "speed"
    ANGULAR_SPEED = "angular speed"
    SIDE = "side preference"
    ROLE = "role"
    OPPONENT_ROLE = "opponent role"
    CHOICE = "keyword"


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: its name, kind and, for ``CHOICE``, the canonical keywords with their
    accepted spellings and the parameters each keyword brings after it."""

    name: str
    kind: ParamKind
    optional: bool = False
    aliases: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    follow: Mapping[str, tuple[ParamSpec, ...]] = field(
        default_factory=lambda: MappingProxyType({}))

    def canonical(self, word: str) -> str | None:
        """The canonical keyword spelled ``word`` (case-insensitive), or None."""
        return self.aliases.get(word.lower())


@dataclass(frozen=True)
class TacticSpec:
    """A tactic's name, whether it is *active* (manipulates the ball: the active player of
    §7.2.3 runs one) and its parameters in order."""

    name: str
    active: bool
    params: tuple[ParamSpec, ...] = ()

    def signature(self) -> str:
        """Table 7.6's notation: ``<kind>``, optional ones in brackets."""
        parts = []
        for param in self.params:
            if param.kind is ParamKind.CHOICE:
                words = sorted(set(param.aliases.values()))
                text = "(" + " | ".join(
                    " ".join([w, *(f"<{p.kind.value}>" for p in param.follow.get(w, ()))])
                    for w in words) + ")"
            else:
                text = f"<{param.name}>"
            parts.append(f"[{text}]" if param.optional else text)
        return " ".join([self.name, *parts])


def _choice(name: str, spellings: dict[str, tuple[str, ...]],
            follow: dict[str, tuple[ParamSpec, ...]] | None = None) -> ParamSpec:
    aliases = {canonical: canonical for canonical in spellings}
    for canonical, words in spellings.items():
        aliases.update({word.lower(): canonical for word in words})
    return ParamSpec(name, ParamKind.CHOICE, aliases=MappingProxyType(aliases),
                     follow=MappingProxyType(follow or {}))


def _p(name: str, kind: ParamKind, optional: bool = False) -> ParamSpec:
    return ParamSpec(name, kind, optional)


_C, _R, _D = ParamKind.COORDINATE, ParamKind.REGION, ParamKind.DISTANCE

_SHOOT_MODE = _choice(
    "mode", {"aim": ("a",), "noaim": ("n",), "deflect": ("d",)},
    follow={"deflect": (_p("target", ParamKind.ROLE),)})
_MARK_FROM = _choice(
    "from", {"from_ball": ("ball",), "from_our_goal": ("our-goal", "our_goal"),
             "from_their_goal": ("their-goal", "their_goal"), "from_shot": ("shot",)})

_ACTIVE = (
    TacticSpec("shoot", True, (_SHOOT_MODE,)),
    TacticSpec("steal", True, (_p("coordinate", _C, optional=True),)),
    TacticSpec("clear", True),
    TacticSpec("active_def", True, (_p("coordinate", _C, optional=True),)),
    TacticSpec("pass", True, (_p("target", ParamKind.ROLE),)),
    TacticSpec("dribble_to_shoot", True, (_p("region", _R),)),
    TacticSpec("dribble_to_region", True, (_p("region", _R),)),
    TacticSpec("spin_to_region", True, (_p("region", _R),)),
    TacticSpec("receive_pass", True),
    TacticSpec("receive_deflection", True),
    TacticSpec("dribble_to_position", True,
               (_p("coordinate", _C), _p("theta", ParamKind.ANGLE))),
    TacticSpec("position_for_start", True,
               (_p("coordinate", _C), _p("theta", ParamKind.ANGLE))),
    TacticSpec("position_for_kick", True),
    TacticSpec("position_for_penalty", True),
    TacticSpec("charge_ball", True),
)
_NON_ACTIVE = (
    TacticSpec("position_for_loose_ball", False, (_p("region", _R),)),
    TacticSpec("position_for_rebound", False, (_p("region", _R, optional=True),)),
    TacticSpec("position_for_pass", False, (_p("region", _R),)),
    TacticSpec("position_for_deflection", False, (_p("region", _R),)),
    TacticSpec("defend_line", False, (_p("coordinate_1", _C), _p("coordinate_2", _C),
                                      _p("min_dist", _D), _p("max_dist", _D))),
    TacticSpec("defend_point", False,
               (_p("coordinate_1", _C), _p("min_dist", _D), _p("max_dist", _D))),
    TacticSpec("defend_lane", False, (_p("coordinate_1", _C), _p("coordinate_2", _C))),
    TacticSpec("block", False,
               (_p("min_dist", _D), _p("max_dist", _D), _p("side_pref", ParamKind.SIDE))),
    TacticSpec("mark", False, (_p("opponent", ParamKind.OPPONENT_ROLE), _MARK_FROM)),
    TacticSpec("goalie", False),
    TacticSpec("stop", False),
    TacticSpec("velocity", False, (_p("vx", ParamKind.SPEED), _p("vy", ParamKind.SPEED),
                                   _p("vtheta", ParamKind.ANGULAR_SPEED))),
    TacticSpec("position", False, (_p("coordinate", _C), _p("theta", ParamKind.ANGLE))),
)

#: Every tactic of Table 7.6 (the same 28 as Table 7.1), by name.
TACTICS: Mapping[str, TacticSpec] = MappingProxyType(
    {spec.name: spec for spec in _ACTIVE + _NON_ACTIVE})
