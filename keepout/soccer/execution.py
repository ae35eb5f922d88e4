"""Play execution (§7.2.3): a play's roles on robots, decision by decision.

The executor turns a parsed :class:`~keepout.soccer.play.Play` into tactics on robots and
decides, every decision, five things the thesis names:

* **role assignment**: roles are filled in priority order (ROLE 1 first) from the field
  robots not yet given a role; each role takes the candidate its current tactic rates
  cheapest (:meth:`Tactic.cost`: lower is better, ``inf`` cannot), ties to the lower robot
  index. The goalie (``ExecutorConfig.goalie``) is never a candidate;
* **role switching**: the assignment is redone every decision with a bias to the robot
  already in the role: another robot takes it over only when its cost is lower than the
  holder's by more than ``switch_margin`` (cost units; a margin of 0 switches on any
  improvement);
* **synchronized sequencing**: all roles share one step counter. Role ``r`` runs
  ``tactics[min(step, len - 1)]`` (a role whose sequence is shorter stays on its last
  tactic). The *active player* is the robot whose role's current tactic is active
  (Table 7.1; the highest-priority such role if several are). When its tactic reports
  ``SUCCEEDED``, every role advances one step together;
* **opportunism**: any field robot whose quick shot (:class:`ShotEvaluator`) would take at
  most ``opportunity_time`` s and succeed with probability at least ``opportunity_probability``
  shoots at once instead of running its role's tactic (the likeliest such robot, if several);
  when the chance is gone it returns to its role. An opportunistic shot advances no
  sequence: only a goal from it counts, as a goal;
* **termination**, checked in this order at every decision: a referee event
  (:data:`REFEREE_RESULTS`: goals and penalty kicks are successes or failures, our free
  kick completes the play, theirs aborts it), then the play's ``DONE`` conditions (the first
  that holds), then the timeout (the play's ``TIMEOUT`` or ``default_timeout``: aborted),
  then, after the tactics have run, the end of the sequences: when the active player's
  tactic succeeds and no later step brings a new active tactic, the play is completed.

Tactics are objects behind the small :class:`Tactic` protocol, made by a
:class:`TacticFactory` from each tactic line of the play, one instance per (role, step), so a
tactic's own state survives a change of the robot running it. The executor writes no
command itself except ``stop`` for a field robot left without a role; tactics write their
robot's row of the command record. keepout's reading of what the thesis leaves open: a
tactic that reports ``FAILED`` ends nothing by itself (it is asked again next decision;
DONE conditions, goals and the timeout end the play), and opponent roles are refilled each
decision, in order, each from the opponents not yet taken.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Protocol

import numpy as np

from keepout.engine.command import CommandRecord
from keepout.soccer.play import Play, Result, Role, TacticCall
from keepout.soccer.predicates import all_hold
from keepout.soccer.view import TeamView

#: The executor's default timeout (s) for a play that sets none; the thesis gives no value.
DEFAULT_TIMEOUT = 30.0


class TacticStatus(enum.Enum):
    """What a tactic reports after each decision it runs."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


class RefereeEvent(enum.Enum):
    """A stoppage the match reports to the executor, from the team's side."""

    GOAL_FOR = "goal_for"
    GOAL_AGAINST = "goal_against"
    PENALTY_FOR = "penalty_for"
    PENALTY_AGAINST = "penalty_against"
    FREE_KICK_FOR = "free_kick_for"
    FREE_KICK_AGAINST = "free_kick_against"


#: §7.2.3: "Goals are always considered successes or failures, as appropriate. Penalty
#: kicks are also considered play successes and failures. A free kick for our team deems the
#: play as completed, while a free kick for the opponent sets the play outcome to aborted."
REFEREE_RESULTS: Mapping[RefereeEvent, Result] = MappingProxyType({
    RefereeEvent.GOAL_FOR: Result.SUCCEEDED,
    RefereeEvent.GOAL_AGAINST: Result.FAILED,
    RefereeEvent.PENALTY_FOR: Result.SUCCEEDED,
    RefereeEvent.PENALTY_AGAINST: Result.FAILED,
    RefereeEvent.FREE_KICK_FOR: Result.COMPLETED,
    RefereeEvent.FREE_KICK_AGAINST: Result.ABORTED,
})


@dataclass(frozen=True)
class Bindings:
    """Who fills what this decision, for tactics that refer to roles (``pass 3``) or
    opponent roles (``mark 0``): team role number -> robot index, opponent role number ->
    opponent index (into ``TeamView.opponent_positions``)."""

    roles: Mapping[int, int]
    opponents: Mapping[int, int]

    def robot_of(self, role: int) -> int | None:
        return self.roles.get(role)

    def opponent_of(self, role: int) -> int | None:
        return self.opponents.get(role)


class Tactic(Protocol):
    """What the executor needs of one tactic instance (one tactic line of a play)."""

    def cost(self, robot: int, view: TeamView, bindings: Bindings) -> float:
        """How well ``robot`` would fill the role running this tactic: lower is better
        (e.g. seconds to reach the ball or the tactic's position), ``inf`` cannot."""
        ...

    def step(self, robot: int, view: TeamView, bindings: Bindings,
             commands: CommandRecord) -> TacticStatus:
        """Run one decision for ``robot``: write its row of ``commands``, report status."""
        ...


class TacticFactory(Protocol):
    """Makes the tactic instance of one tactic line of a play."""

    def __call__(self, call: TacticCall) -> Tactic:
        ...


@dataclass(frozen=True)
class ShotChance:
    """How long an immediate shot by a robot would take (s) and how likely it scores."""

    time: float
    probability: float


class ShotEvaluator(Protocol):
    """The opportunism of §7.2.3: rate and take an immediate shot."""

    def chance(self, robot: int, view: TeamView) -> ShotChance:
        """The duration and likelihood of ``robot`` shooting now."""
        ...

    def shoot(self, robot: int, view: TeamView, commands: CommandRecord) -> TacticStatus:
        """One decision of the immediate shot."""
        ...


@dataclass(frozen=True)
class ExecutorConfig:
    """Attributes:
    goalie: the robot index of our goalie (fills no role), or None.
    switch_margin: a robot takes over a filled role only when cheaper by more than this.
    default_timeout: s, for a play with no ``TIMEOUT``.
    opportunity_time: s, the longest immediate shot taken opportunistically.
    opportunity_probability: the least scoring probability of such a shot.
    """

    goalie: int | None = None
    switch_margin: float = 0.5
    default_timeout: float = DEFAULT_TIMEOUT
    opportunity_time: float = 0.5
    opportunity_probability: float = 0.7

    def __post_init__(self) -> None:
        if self.goalie is not None and self.goalie < 0:
            raise ValueError(f"ExecutorConfig.goalie must be a robot index >= 0, got "
                             f"{self.goalie}")
        if not (math.isfinite(self.switch_margin) and self.switch_margin >= 0):
            raise ValueError(f"ExecutorConfig.switch_margin must be finite and >= 0, got "
                             f"{self.switch_margin}")
        if not (math.isfinite(self.default_timeout) and self.default_timeout > 0):
            raise ValueError(f"ExecutorConfig.default_timeout must be finite and > 0 s, got "
                             f"{self.default_timeout}")
        if not (math.isfinite(self.opportunity_time) and self.opportunity_time >= 0):
            raise ValueError(f"ExecutorConfig.opportunity_time must be finite and >= 0 s, "
                             f"got {self.opportunity_time}")
        if not 0 <= self.opportunity_probability <= 1:
            raise ValueError(f"ExecutorConfig.opportunity_probability must lie in [0, 1], "
                             f"got {self.opportunity_probability}")


@dataclass(frozen=True)
class Decision:
    """What the executor decided at one decision (also what a recording shows).

    Attributes:
        time: s, the match clock.
        step: the shared sequence step the roles ran (0-based).
        roles: team role number -> robot.
        opponents: opponent role number -> opponent index.
        tactics: robot -> the tactic it ran (``"shoot (opportunistic)"`` for a shot).
        active_robot: the active player, or None when no role's tactic is active.
        opportunist: the robot that shot opportunistically, or None.
        statuses: robot -> its tactic's status.
        result: the play's result if it ended at this decision, else None.
        reason: why it ended ("referee goal_for", "DONE line 4", "timeout", "completed").
        play: the play's name.
    """

    time: float
    step: int
    roles: Mapping[int, int]
    opponents: Mapping[int, int]
    tactics: Mapping[int, str]
    active_robot: int | None
    opportunist: int | None
    statuses: Mapping[int, TacticStatus]
    result: Result | None = None
    reason: str = ""
    play: str = ""


def fill_opponent_roles(play: Play, view: TeamView) -> dict[int, int]:
    """Opponent roles in order, each the untaken opponent that best meets its criterion
    (nearest the ball, our goal or theirs; ties to the lower index)."""
    half = view.field.length / 2
    targets = {"closest_to_ball": view.ball_position, "closest_to_our_goal": np.array([-half, 0.0]),
               "closest_to_their_goal": np.array([half, 0.0])}
    taken: dict[int, int] = {}
    for role in play.opponent_roles:
        distances = np.linalg.norm(view.opponent_positions - targets[role.criterion], axis=1)
        free = [i for i in range(len(distances)) if i not in taken.values()]
        if free:
            taken[role.number] = min(free, key=lambda i: (distances[i], i))
    return taken


def assign_roles(costs: Sequence[Mapping[int, float]], previous: Sequence[int | None],
                 margin: float) -> list[int | None]:
    """Role assignment with switching (§7.2.3), as a pure function for testing.

    ``costs[k]``: candidate robot -> cost of role k's tactic (roles in priority order);
    ``previous[k]``: the robot that held role k, or None. Role k goes to the cheapest robot
    not taken by an earlier role, unless its holder is still free and no more than
    ``margin`` dearer. Returns the robot of each role (None: no robot left to fill it, or
    every candidate costs ``inf``)."""
    taken: set[int] = set()
    out: list[int | None] = []
    for role_costs, holder in zip(costs, previous, strict=True):
        free = {robot: cost for robot, cost in role_costs.items()
                if robot not in taken and not math.isnan(cost)}
        finite = {robot: cost for robot, cost in free.items() if cost < math.inf}
        if not finite:
            out.append(None)
            continue
        best = min(finite, key=lambda robot: (finite[robot], robot))
        if holder in finite and finite[holder] <= finite[best] + margin:
            best = holder
        taken.add(best)
        out.append(best)
    return out


def _call_at(role: Role, step: int) -> tuple[int, TacticCall]:
    index = min(step, len(role.tactics) - 1)
    return index, role.tactics[index]


class PlayExecutor:
    """Runs one play from its start to its result (see the module docstring).

    ``field_robots``: the indices (into ``TeamView.own_positions``) of the robots that may
    fill roles; the configured goalie is removed from them."""

    def __init__(self, play: Play, factory: TacticFactory, field_robots: Sequence[int],
                 config: ExecutorConfig | None = None,
                 shots: ShotEvaluator | None = None) -> None:
        self.play = play
        self.config = config or ExecutorConfig()
        robots = [int(r) for r in field_robots]
        if len(set(robots)) != len(robots) or any(r < 0 for r in robots):
            raise ValueError(f"field_robots must be distinct indices >= 0, got {robots}")
        self.robots = tuple(r for r in robots if r != self.config.goalie)
        if not self.robots:
            raise ValueError("no field robot to fill the play's roles (the goalie fills none)")
        check = getattr(factory, "check", None)
        if callable(check):
            check(play)  # a tactic the match lacks is an error before anything runs
        self.factory = factory
        self.shots = shots
        self.timeout = play.timeout if play.timeout is not None else self.config.default_timeout
        self.step_index = 0
        self.start_time: float | None = None
        self.result: Result | None = None
        self._holders: list[int | None] = [None] * len(play.roles)
        self._tactics: dict[tuple[int, int], Tactic] = {}
        self._last = max(len(role.tactics) for role in play.roles)

    def tactic(self, role: Role, step: int) -> Tactic:
        """The instance running role ``role`` at ``step`` (made on first use)."""
        index, call = _call_at(role, step)
        key = (role.number, index)
        if key not in self._tactics:
            self._tactics[key] = self.factory(call)
        return self._tactics[key]

    def _active_role(self, roles: Mapping[int, int]) -> Role | None:
        for role in self.play.roles:
            if role.number in roles and _call_at(role, self.step_index)[1].active:
                return role
        return None

    def _later_active(self) -> bool:
        """Whether a later step brings some role a new active tactic."""
        return any(step < len(role.tactics) and role.tactics[step].active
                   for role in self.play.roles
                   for step in range(self.step_index + 1, self._last))

    def _opportunist(self, view: TeamView) -> int | None:
        if self.shots is None:
            return None
        best: tuple[float, float, int] | None = None
        for robot in self.robots:
            chance = self.shots.chance(robot, view)
            if (chance.time <= self.config.opportunity_time
                    and chance.probability >= self.config.opportunity_probability):
                key = (-chance.probability, chance.time, robot)
                best = key if best is None or key < best else best
        return None if best is None else best[2]

    def _ended(self, time: float, step: int, result: Result, reason: str,
               roles: Mapping[int, int] | None = None,
               opponents: Mapping[int, int] | None = None, **kwargs) -> Decision:
        self.result = result
        return Decision(time, step, MappingProxyType(dict(roles or {})),
                        MappingProxyType(dict(opponents or {})),
                        MappingProxyType(kwargs.get("tactics", {})), kwargs.get("active"),
                        kwargs.get("opportunist"), MappingProxyType(kwargs.get("statuses", {})),
                        result, reason, self.play.name)

    def decide(self, view: TeamView, time: float, commands: CommandRecord,
               event: RefereeEvent | None = None) -> Decision:
        """One decision at match time ``time`` (s): terminate, or assign and run tactics."""
        if self.result is not None:
            raise RuntimeError(f"play {self.play.name!r} has already ended "
                               f"({self.result.value}); select a new play")
        if not math.isfinite(time):
            raise ValueError(f"decision time must be finite, got {time}")
        if max(self.robots) >= len(view.own_positions):
            raise ValueError(f"field robot {max(self.robots)} is not in the view's "
                             f"{len(view.own_positions)} own robots")
        if self.start_time is None:
            self.start_time = time
        step = self.step_index
        if event is not None:
            return self._ended(time, step, REFEREE_RESULTS[RefereeEvent(event)],
                               f"referee {RefereeEvent(event).value}", dict(self._holder_map()))
        for termination in self.play.done:
            if all_hold(termination.conjunction, view):
                return self._ended(time, step, termination.result,
                                   f"DONE line {termination.line}", dict(self._holder_map()))
        if time - self.start_time >= self.timeout:
            return self._ended(time, step, Result.ABORTED, "timeout", dict(self._holder_map()))

        opponents = fill_opponent_roles(self.play, view)
        previous_bindings = Bindings(MappingProxyType(self._holder_map()),
                                     MappingProxyType(opponents))
        costs = [{robot: float(self.tactic(role, step).cost(robot, view, previous_bindings))
                  for robot in self.robots} for role in self.play.roles]
        self._holders = assign_roles(costs, self._holders, self.config.switch_margin)
        roles = self._holder_map()
        bindings = Bindings(MappingProxyType(roles), MappingProxyType(opponents))
        active = self._active_role(roles)
        active_robot = roles[active.number] if active is not None else None
        opportunist = self._opportunist(view)

        tactics: dict[int, str] = {}
        statuses: dict[int, TacticStatus] = {}
        for role in self.play.roles:
            robot = roles.get(role.number)
            if robot is None or robot == opportunist:
                continue
            tactics[robot] = _call_at(role, step)[1].tactic
            statuses[robot] = TacticStatus(self.tactic(role, step).step(robot, view, bindings,
                                                                         commands))
        if opportunist is not None:
            tactics[opportunist] = "shoot (opportunistic)"
            statuses[opportunist] = TacticStatus(self.shots.shoot(opportunist, view, commands))
        for robot in self.robots:
            if robot not in tactics:
                commands.stop(robot)
                tactics[robot] = "stop (no role)"
        details = dict(tactics=tactics, active=active_robot, opportunist=opportunist,
                       statuses=statuses)
        if (active_robot is not None and active_robot != opportunist
                and statuses[active_robot] is TacticStatus.SUCCEEDED):
            if not self._later_active():
                return self._ended(time, step, Result.COMPLETED, "completed", roles, opponents,
                                   **details)
            self.step_index += 1
        return Decision(time, step, MappingProxyType(roles), MappingProxyType(opponents),
                        MappingProxyType(tactics), active_robot, opportunist,
                        MappingProxyType(statuses), play=self.play.name)

    def _holder_map(self) -> dict[int, int]:
        return {role.number: robot for role, robot in zip(self.play.roles, self._holders,
                                                          strict=True) if robot is not None}

