"""A team's strategy layer (Figure 7.3, §7.2): select a play, execute it, adapt on its result.

:class:`TeamStrategy` is the loop the match calls once a decision: with no play running it
selects one among those applicable (:class:`~keepout.soccer.match_playbook.MatchPlaybook`,
``Pr(p | w)``), runs it with a :class:`~keepout.soccer.execution.PlayExecutor`, and when the
play ends reports its result to the playbook, which adapts and saves the match's weights.
Two choices of keepout's: a referee event that arrives while no play runs is credited to no
play; and when no play is applicable the field robots stop until one is.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import MappingProxyType

from keepout.engine.command import CommandRecord
from keepout.soccer.execution import (
    Decision,
    ExecutorConfig,
    PlayExecutor,
    RefereeEvent,
    ShotEvaluator,
    TacticFactory,
)
from keepout.soccer.match_playbook import MatchPlaybook
from keepout.soccer.view import TeamView


class TeamStrategy:
    """Play selection, execution and adaptation for one team over one match."""

    def __init__(self, playbook: MatchPlaybook, factory: TacticFactory,
                 field_robots: Sequence[int], config: ExecutorConfig | None = None,
                 shots: ShotEvaluator | None = None) -> None:
        self.playbook = playbook
        self.factory = factory
        self.field_robots = tuple(field_robots)
        self.config = config or ExecutorConfig()
        self.shots = shots
        self.executor: PlayExecutor | None = None
        for play in playbook.playbook.plays:  # every play's tactics exist, before any runs
            PlayExecutor(play, factory, self.field_robots, self.config, shots)

    def decide(self, view: TeamView, time: float, commands: CommandRecord,
               event: RefereeEvent | None = None) -> Decision:
        """One decision: the running play's, or a new play's first."""
        if self.executor is None:
            mask = self.playbook.playbook.applicable_mask(view)
            if event is not None or not mask.any():
                for robot in self.executor_robots():
                    commands.stop(robot)
                reason = ("referee event with no play running" if event is not None
                          else "no play applicable")
                return Decision(time, 0, MappingProxyType({}), MappingProxyType({}),
                                MappingProxyType({}), None, None, MappingProxyType({}),
                                reason=reason)
            index = self.playbook.select(view)
            self.executor = PlayExecutor(self.playbook.playbook.plays[index], self.factory,
                                         self.field_robots, self.config, self.shots)
        decision = self.executor.decide(view, time, commands, event)
        if decision.result is not None:
            self.playbook.finish(decision.result)
            self.executor = None
        return decision

    def executor_robots(self) -> tuple[int, ...]:
        """The robots that may fill roles (the goalie left out)."""
        return tuple(r for r in self.field_robots if r != self.config.goalie)
