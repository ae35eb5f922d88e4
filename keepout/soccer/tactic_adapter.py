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
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType

from keepout.soccer.execution import Tactic
from keepout.soccer.play import Play, TacticCall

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
