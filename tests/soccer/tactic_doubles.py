"""Doubles of the match's tactics for the executor's unit tests: costs and statuses the
test scripts, a recognisable command written, every call remembered."""

from __future__ import annotations

import math

from keepout.soccer.execution import Bindings, ShotChance, TacticStatus
from keepout.soccer.play import TacticCall


class ScriptedTactic:
    """A tactic double: cost from ``costs[robot]`` (default by robot index), status popped
    from ``script`` (RUNNING once empty); remembers who ran it and what it was bound to."""

    def __init__(self, call: TacticCall, world: Scripts) -> None:
        self.call = call
        self.world = world
        self.runs: list[int] = []
        self.bindings: list[Bindings] = []

    def cost(self, robot, view, bindings):
        table = self.world.costs.get(self.call.tactic, {})
        return table.get(robot, float(robot))

    def step(self, robot, view, bindings, commands):
        self.runs.append(robot)
        self.bindings.append(bindings)
        commands.go_to(robot, float(self.call.line), 0.0)  # the tactic's line marks its row
        script = self.world.statuses.get(self.call.tactic, [])
        return script.pop(0) if script else TacticStatus.RUNNING


class Scripts:
    """The tests' control of the doubles: costs by tactic and robot, statuses by tactic."""

    def __init__(self) -> None:
        self.costs: dict[str, dict[int, float]] = {}
        self.statuses: dict[str, list[TacticStatus]] = {}
        self.made: list[ScriptedTactic] = []

    def __call__(self, call: TacticCall) -> ScriptedTactic:
        tactic = ScriptedTactic(call, self)
        self.made.append(tactic)
        return tactic

    def succeed(self, tactic: str) -> None:
        self.statuses.setdefault(tactic, []).append(TacticStatus.SUCCEEDED)


class Shots:
    """An opportunism double: a chance per robot, set by the test."""

    def __init__(self) -> None:
        self.chances: dict[int, ShotChance] = {}
        self.shot: list[int] = []

    def chance(self, robot, view):
        return self.chances.get(robot, ShotChance(math.inf, 0.0))

    def shoot(self, robot, view, commands):
        self.shot.append(robot)
        commands.kick(robot, 5.0)
        return TacticStatus.RUNNING
