"""The seam between the play executor and the match's tactics (issue 20).

:class:`~keepout.soccer.execution.PlayExecutor` asks a factory for one tactic object per
tactic line of a play (:class:`~keepout.soccer.execution.Tactic`: ``cost`` and ``step``).
The match's tactics are written separately; :class:`RegistryFactory` is where they plug in.
What it expects, for each tactic name of Table 7.6 the match implements, is a *builder*::

    builder(call: TacticCall) -> Tactic

that reads the call's parsed arguments (``call.arg("region")``, SI units; coordinates
resolved with :meth:`keepout.soccer.play.Coordinate.resolve` and
:func:`keepout.soccer.predicates.y_sign`) and returns an object with

* ``cost(robot, view, bindings) -> float``: lower is better, ``inf`` when the robot cannot
  run it (for ``shoot``, say, an estimate of the seconds to reach the ball and shoot);
* ``step(robot, view, bindings, commands) -> TacticStatus``: one decision; write the robot's
  row of :class:`keepout.engine.command.CommandRecord`; report ``SUCCEEDED`` when the
  tactic's subgoal is reached (a shot or pass kicked, a pass received, a region reached).

A real tactic that reads the robot's own tracker view rather than the team's
:class:`~keepout.soccer.view.TeamView` is wrapped in a builder that closes over the match's
trackers and ignores or reads ``view`` as it needs. At merge time the coordinator fills
``builders`` from issue 20's tactic classes; nothing else in the executor changes.

:class:`RealTactic` is that wrapper for :mod:`keepout.soccer.tactics`, and
:func:`real_factory` the factory of every tactic it implements, on one team's
:class:`TeamSide` (the match's trackers and command writer).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import replace
from types import MappingProxyType
from typing import Protocol

from keepout.engine.command import CommandRecord
from keepout.soccer.execution import Bindings, Tactic, TacticStatus
from keepout.soccer.play import Play, TacticCall
from keepout.soccer.tactics import TACTIC_CLASSES, Order, RobotView, Status, make_tactic
from keepout.soccer.view import TeamView

Builder = Callable[[TacticCall], Tactic]


class RegistryFactory:
    """A :class:`~keepout.soccer.execution.TacticFactory` from tactic name -> builder."""

    def __init__(self, builders: Mapping[str, Builder]) -> None:
        self.builders = MappingProxyType(dict(builders))

    def check(self, play: Play) -> None:
        """Raise, before the play starts, if any of its tactics has no builder."""
        missing = sorted({(call.tactic, call.line) for role in play.roles
                          for call in role.tactics if call.tactic not in self.builders})
        if missing:
            where = ", ".join(f"{name} (line {line})" for name, line in missing)
            raise ValueError(f"{play.source}: play {play.name!r} uses tactics the match does "
                             f"not implement: {where}")

    def __call__(self, call: TacticCall) -> Tactic:
        builder = self.builders.get(call.tactic)
        if builder is None:
            raise ValueError(f"line {call.line}: no implementation of tactic {call.tactic!r}")
        return builder(call)


# -- the match's tactics behind the executor's protocol ------------------------------------------

#: The speed (m/s) a tactic's cost turns distance into time with: a robot's typical cruise
#: speed on the small-size field (keepout's choice; the thesis rates roles by time to reach).
COST_SPEED = 1.0
#: The tactics' arguments that name a *role* (``pass 2``, ``shoot Deflect 2``) or an
#: *opponent role* (``mark 0``): the executor's bindings turn them into team indices.
_ROLE_ARGS = {"pass": "target", "shoot": "target"}
_OPPONENT_ARGS = {"mark": "opponent"}


class TeamSide(Protocol):
    """What a wrapped tactic needs of the match, for one team: each robot's own view and a
    way to write an order into the executor's command record (robots by team index)."""

    def robot_view(self, robot: int) -> RobotView | None:
        """The robot's tracked view (team frame), None before it sees itself and the ball."""
        ...

    def write(self, robot: int, order: Order, commands: CommandRecord) -> None:
        """Write ``order`` as the robot's row of ``commands``."""
        ...


def _bound(call: TacticCall, bindings: Bindings) -> TacticCall | None:
    """``call`` with its role or opponent-role argument replaced by the bound index (None:
    that role is not filled this decision)."""
    for table, lookup in ((_ROLE_ARGS, bindings.robot_of), (_OPPONENT_ARGS,
                                                            bindings.opponent_of)):
        name = table.get(call.tactic)
        value = call.arg(name) if name else None
        if value is None:
            continue
        index = lookup(int(value))
        if index is None:
            return None
        args = tuple(replace(a, value=index) if a.name == name else a for a in call.args)
        return replace(call, args=args)
    return call


def order_time(view: RobotView, order: Order, speed: float = COST_SPEED) -> float:
    """Seconds to reach the order's target at ``speed`` (0 for stop or a held velocity)."""
    if order.mode != "pose":
        return 0.0
    return math.hypot(order.x - float(view.pose[0]), order.y - float(view.pose[1])) / speed


class RealTactic:
    """One of :mod:`keepout.soccer.tactics`' tactics as an executor
    :class:`~keepout.soccer.execution.Tactic`.

    Its cost is the time (:data:`COST_SPEED`) for the robot to reach where a fresh copy of
    the tactic would send it now (behind the ball for a kick, the region for a position):
    a probe, so the running tactic's own state (its kick count) is not disturbed by rating
    other robots. ``step`` runs the tactic on the robot's own view and maps its
    :class:`~keepout.soccer.tactics.Status` one to one."""

    def __init__(self, call: TacticCall, side: TeamSide) -> None:
        self.call = call
        self.side = side
        self.tactic = make_tactic(call)  # the one whose state persists across decisions

    def cost(self, robot: int, view: TeamView, bindings: Bindings) -> float:
        robot_view = self.side.robot_view(robot)
        call = _bound(self.call, bindings)
        if robot_view is None or call is None:
            return math.inf
        order = Order()
        if make_tactic(call).step(robot_view, order) is Status.FAILED:
            return math.inf  # e.g. a pass to itself, an opponent it cannot see
        return order_time(robot_view, order)

    def step(self, robot: int, view: TeamView, bindings: Bindings,
             commands: CommandRecord) -> TacticStatus:
        order = Order()
        robot_view = self.side.robot_view(robot)
        call = _bound(self.call, bindings)
        if robot_view is None or call is None:
            self.side.write(robot, order, commands)  # a stop
            return TacticStatus.RUNNING if robot_view is None else TacticStatus.FAILED
        self.tactic.call = call
        status = self.tactic.step(robot_view, order)
        self.side.write(robot, order, commands)
        return TacticStatus(status.value)


def real_builders(side: TeamSide) -> dict[str, Builder]:
    """A builder for every tactic :mod:`keepout.soccer.tactics` implements, on ``side``."""
    return {name: (lambda call, side=side: RealTactic(call, side)) for name in TACTIC_CLASSES}


def real_factory(side: TeamSide) -> RegistryFactory:
    """The executor's factory for the match's real tactics of one team."""
    return RegistryFactory(real_builders(side))
