"""Play execution (§7.2.3) on scripted situations.

The tactics here are doubles of the match's tactics (``tactic_doubles.py``): each rates
robots from a table the test sets and reports the status the test scripts, and writes a
recognisable command, so every rule of the executor is checked on its own.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from tactic_doubles import Scripts, Shots

from keepout.engine.command import CommandMode, CommandRecord
from keepout.soccer.execution import (
    REFEREE_RESULTS,
    ExecutorConfig,
    PlayExecutor,
    RefereeEvent,
    ShotChance,
    TacticStatus,
    assign_roles,
    fill_opponent_roles,
)
from keepout.soccer.play import Result
from keepout.soccer.play_language import load_play, parse_play
from keepout.soccer.tactic_adapter import RegistryFactory
from keepout.soccer.view import Possession, TeamView

PLAYS = Path(__file__).parents[2] / "keepout" / "soccer" / "plays"


def view(ball=(0.5, 0.0), own=None, opponents=None, possession=Possession.OURS) -> TeamView:
    own = np.array(own if own is not None else [[-1.3, 0.0], [0.0, 0.5], [0.2, -0.5],
                                                 [-0.5, 0.3], [-0.8, -0.3]])
    opponents = np.array(opponents if opponents is not None else [[0.8, 0.1], [0.3, -0.2]])
    return TeamView(np.array(ball), np.zeros(2), own, opponents, (possession,))


PASS_PLAY = load_play(PLAYS / "two_attackers_pass.play")        # Table 7.5
NAIVE = load_play(PLAYS / "naive_offense.play")                  # Table 7.2


def executor(play=PASS_PLAY, robots=(1, 2, 3, 4), config=None, shots=None):
    scripts = Scripts()
    return PlayExecutor(play, scripts, robots, config or ExecutorConfig(), shots), scripts


def test_roles_filled_in_priority_order_from_the_remaining_robots():
    # role 0 takes the cheapest of all; role 1 the cheapest of the rest; a robot whose
    # every cost is inf is left out; ties go to the lower index
    costs = [{1: 3.0, 2: 1.0, 3: 2.0}, {1: 5.0, 2: 0.0, 3: 5.0}, {1: math.inf, 3: math.inf}]
    assert assign_roles(costs, [None] * 3, margin=0.0) == [2, 1, None]
    assert assign_roles([{4: 1.0, 2: 1.0}], [None], margin=0.0) == [2]


def test_executor_assigns_by_each_roles_tactic_costs():
    ex, scripts = executor()
    # pass (role 1) is cheapest for robot 4; block (role 2) cheapest for robot 4 too, but
    # robot 4 is taken, so block goes to the next best
    scripts.costs["pass"] = {1: 2.0, 2: 3.0, 3: 4.0, 4: 0.1}
    scripts.costs["block"] = {1: 1.0, 2: 5.0, 3: 0.5, 4: 0.0}
    decision = ex.decide(view(), 0.0, CommandRecord(5))
    assert decision.roles[1] == 4 and decision.roles[2] == 3
    assert set(decision.roles.values()) == {1, 2, 3, 4}
    assert decision.tactics[4] == "pass" and decision.active_robot == 4


def test_the_holder_keeps_its_role_unless_another_is_much_better():
    ex, scripts = executor(config=ExecutorConfig(switch_margin=0.5))
    scripts.costs["pass"] = {1: 1.0, 2: 2.0, 3: 3.0, 4: 4.0}
    commands = CommandRecord(5)
    assert ex.decide(view(), 0.0, commands).roles[1] == 1
    scripts.costs["pass"][2] = 0.6          # better by 0.4 < margin: no switch
    assert ex.decide(view(), 0.1, commands).roles[1] == 1
    scripts.costs["pass"][2] = 0.4          # better by 0.6 > margin: switch
    decision = ex.decide(view(), 0.2, commands)
    assert decision.roles[1] == 2 and decision.active_robot == 2
    # with no bias the first improvement switches
    ex0, scripts0 = executor(config=ExecutorConfig(switch_margin=0.0))
    scripts0.costs["pass"] = {1: 1.0, 2: 2.0, 3: 3.0, 4: 4.0}
    ex0.decide(view(), 0.0, commands)
    scripts0.costs["pass"][2] = 0.9
    assert ex0.decide(view(), 0.1, commands).roles[1] == 2


def test_a_switched_role_keeps_its_tactic_instance():
    ex, scripts = executor(config=ExecutorConfig(switch_margin=0.0))
    scripts.costs["pass"] = {1: 0.0, 2: 1.0, 3: 2.0, 4: 3.0}
    commands = CommandRecord(5)
    ex.decide(view(), 0.0, commands)
    scripts.costs["pass"] = {1: 9.0, 2: 0.0, 3: 2.0, 4: 3.0}
    ex.decide(view(), 0.1, commands)
    passes = [t for t in scripts.made if t.call.tactic == "pass"]
    assert len(passes) == 1 and passes[0].runs == [1, 2]


def test_the_goalie_fills_no_role_and_its_command_is_untouched():
    ex, scripts = executor(robots=(0, 1, 2, 3, 4), config=ExecutorConfig(goalie=0))
    scripts.costs["pass"] = {0: -10.0}      # the goalie would be the best passer
    commands = CommandRecord(5)
    commands.go_to(0, -1.35, 0.0)
    decision = ex.decide(view(), 0.0, commands)
    assert 0 not in decision.roles.values() and 0 not in decision.tactics
    assert commands.array[0]["mode"] == CommandMode.POSE and commands.array[0]["x"] == -1.35
    with pytest.raises(ValueError, match="no field robot"):
        PlayExecutor(PASS_PLAY, Scripts(), (0,), ExecutorConfig(goalie=0))


def test_fewer_robots_than_roles_fill_the_first_roles_and_spare_robots_stop():
    ex, scripts = executor(robots=(1, 2))
    decision = ex.decide(view(), 0.0, CommandRecord(5))
    assert sorted(decision.roles) == [1, 2]          # roles 3 and 4 unfilled
    one_role = parse_play("PLAY One\nAPPLICABLE offense\nROLE 1\n shoot A\n none\n")
    ex, _ = executor(one_role, robots=(1, 2, 3))
    commands = CommandRecord(5)
    for robot in (1, 2, 3):
        commands.go_to(robot, 1.0, 1.0)
    decision = ex.decide(view(), 0.0, commands)
    assert decision.roles == {1: 1}
    assert decision.tactics[2] == decision.tactics[3] == "stop (no role)"
    assert commands.array[2]["mode"] == commands.array[3]["mode"] == CommandMode.STOP


def test_every_role_advances_when_the_active_players_tactic_succeeds():
    ex, scripts = executor()
    scripts.costs["pass"] = {1: 0.0}
    scripts.costs["position_for_pass"] = {3: 0.0}
    commands = CommandRecord(5)
    first = ex.decide(view(), 0.0, commands)
    assert first.tactics[1] == "pass" and first.tactics[3] == "position_for_pass"
    # a non-active role's success moves nothing
    scripts.succeed("position_for_pass")
    assert ex.decide(view(), 0.1, commands).step == 0 and ex.step_index == 0
    scripts.succeed("pass")
    ex.decide(view(), 0.2, commands)
    assert ex.step_index == 1
    scripts.costs["mark"] = {1: 0.0}
    scripts.costs["receive_pass"] = {3: 0.0}
    second = ex.decide(view(), 0.3, commands)
    assert second.step == 1
    assert second.tactics[second.roles[1]] == "mark"
    assert second.tactics[second.roles[3]] == "receive_pass"
    assert second.tactics[second.roles[2]] == "block"        # one tactic: stays on it
    assert second.active_robot == second.roles[3]            # receive_pass is active
    scripts.succeed("receive_pass")
    ex.decide(view(), 0.4, commands)
    scripts.costs["shoot"] = {3: 0.0}
    third = ex.decide(view(), 0.5, commands)
    assert third.tactics[third.roles[3]] == "shoot" and third.tactics[third.roles[1]] == "mark"
    # mark 0 is bound to opponent role 0: the opponent closest to the ball
    marks = [t for t in scripts.made if t.call.tactic == "mark"]
    assert marks[0].bindings[-1].opponent_of(0) == 1
    scripts.succeed("shoot")
    last = ex.decide(view(), 0.6, commands)
    assert last.result is Result.COMPLETED and last.reason == "completed"
    with pytest.raises(RuntimeError, match="already ended"):
        ex.decide(view(), 0.7, commands)


def test_a_single_active_tactic_that_succeeds_completes_the_play():
    # Table 7.2: "if a robot was able to complete a shot, even if no goal was scored, the
    # play is considered completed"
    ex, scripts = executor(NAIVE)
    scripts.succeed("shoot")
    assert ex.decide(view(), 0.0, CommandRecord(5)).result is Result.COMPLETED


def test_a_failed_tactic_ends_nothing_by_itself():
    ex, scripts = executor(NAIVE)
    scripts.statuses["shoot"] = [TacticStatus.FAILED]
    decision = ex.decide(view(), 0.0, CommandRecord(5))
    assert decision.result is None and TacticStatus.FAILED in decision.statuses.values()
    assert ex.decide(view(), 0.1, CommandRecord(5)).result is None


def test_a_robot_with_a_quick_likely_shot_takes_it_then_returns_to_its_role():
    shots = Shots()
    config = ExecutorConfig(opportunity_time=0.5, opportunity_probability=0.7)
    ex, scripts = executor(config=config, shots=shots)
    scripts.costs["block"] = {2: 0.0}
    commands = CommandRecord(5)
    shots.chances = {2: ShotChance(0.3, 0.6), 4: ShotChance(0.9, 0.95)}  # unlikely / slow
    assert ex.decide(view(), 0.0, commands).opportunist is None and shots.shot == []
    shots.chances = {2: ShotChance(0.3, 0.8), 4: ShotChance(0.2, 0.9)}
    decision = ex.decide(view(), 0.1, commands)
    assert decision.opportunist == 4 and shots.shot == [4]             # the likeliest
    assert decision.tactics[4] == "shoot (opportunistic)"
    assert commands.array[4]["kick_speed"] == 5.0
    role_of_4 = next(r for r, robot in decision.roles.items() if robot == 4)
    shots.chances = {}
    back = ex.decide(view(), 0.2, commands)
    assert back.opportunist is None and back.roles[role_of_4] == 4
    assert back.tactics[4] != "shoot (opportunistic)"


def test_an_opportunistic_shot_does_not_advance_the_sequence():
    shots = Shots()
    ex, scripts = executor(shots=shots)
    scripts.costs["pass"] = {1: 0.0}
    shots.chances = {1: ShotChance(0.1, 0.99)}
    scripts.succeed("pass")                 # not run: robot 1 shoots instead
    decision = ex.decide(view(), 0.0, CommandRecord(5))
    assert decision.opportunist == 1 and ex.step_index == 0
    assert scripts.statuses["pass"] == [TacticStatus.SUCCEEDED]


@pytest.mark.parametrize("event", list(RefereeEvent))
def test_referee_events_end_the_play_with_the_thesis_result(event):
    ex, _ = executor()
    decision = ex.decide(view(), 0.0, CommandRecord(5), event=event)
    assert decision.result is REFEREE_RESULTS[event]
    assert decision.reason == f"referee {event.value}"


def test_referee_results_are_those_of_section_7_2_3():
    assert REFEREE_RESULTS[RefereeEvent.GOAL_FOR] is Result.SUCCEEDED
    assert REFEREE_RESULTS[RefereeEvent.GOAL_AGAINST] is Result.FAILED
    assert REFEREE_RESULTS[RefereeEvent.PENALTY_FOR] is Result.SUCCEEDED
    assert REFEREE_RESULTS[RefereeEvent.PENALTY_AGAINST] is Result.FAILED
    assert REFEREE_RESULTS[RefereeEvent.FREE_KICK_FOR] is Result.COMPLETED
    assert REFEREE_RESULTS[RefereeEvent.FREE_KICK_AGAINST] is Result.ABORTED


def test_done_conditions_end_the_play_with_their_result():
    ex, _ = executor()                              # DONE aborted !offense
    commands = CommandRecord(5)
    assert ex.decide(view(possession=Possession.OURS), 0.0, commands).result is None
    lost = ex.decide(view(possession=Possession.THEIRS), 0.1, commands)
    assert lost.result is Result.ABORTED and lost.reason == f"DONE line {PASS_PLAY.done[0].line}"
    two = parse_play("PLAY Two\nAPPLICABLE offense\nDONE succeeded ball_x_gt 1000\n"
                     "DONE failed ball_x_lt -1000\nROLE 1\n shoot A\n none\n")
    ex, _ = executor(two)
    assert ex.decide(view(ball=(1.2, 0.0)), 0.0, commands).result is Result.SUCCEEDED
    ex, _ = executor(two)
    assert ex.decide(view(ball=(-1.2, 0.0)), 0.0, commands).result is Result.FAILED


def test_the_timeout_aborts_the_play():
    corner = load_play(PLAYS / "two_attackers_corner_dribble_1.play")    # TIMEOUT 15
    ex, _ = executor(corner)
    commands = CommandRecord(5)
    assert ex.decide(view(), 100.0, commands).result is None
    assert ex.decide(view(), 114.9, commands).result is None
    timed_out = ex.decide(view(), 115.0, commands)
    assert timed_out.result is Result.ABORTED and timed_out.reason == "timeout"
    ex, _ = executor(NAIVE, config=ExecutorConfig(default_timeout=2.0))  # no TIMEOUT line
    assert ex.decide(view(), 0.0, commands).result is None
    assert ex.decide(view(), 2.0, commands).result is Result.ABORTED


def test_termination_order_referee_then_done_then_timeout():
    ex, _ = executor(config=ExecutorConfig(default_timeout=1.0))
    commands = CommandRecord(5)
    ex.decide(view(), 0.0, commands)
    # at 5 s the timeout has passed and offense is lost; the goal still decides
    assert ex.decide(view(possession=Possession.THEIRS), 5.0, commands,
                     event=RefereeEvent.GOAL_FOR).result is Result.SUCCEEDED
    ex, _ = executor(config=ExecutorConfig(default_timeout=1.0))
    ex.decide(view(), 0.0, commands)
    assert ex.decide(view(possession=Possession.THEIRS), 5.0, commands).reason.startswith("DONE")


def test_opponent_roles_take_distinct_opponents_by_criterion():
    play = parse_play("PLAY O\nAPPLICABLE offense\nROLE 0 closest_to_ball\n"
                      "ROLE 1 closest_to_ball\nROLE 2 closest_to_our_goal\n"
                      "ROLE 1\n shoot A\n none\n")
    v = view(ball=(0.0, 0.0), opponents=[[0.1, 0.0], [0.2, 0.0], [-1.0, 0.0]])
    assert fill_opponent_roles(play, v) == {0: 0, 1: 1, 2: 2}
    v = view(ball=(0.0, 0.0), opponents=[[0.1, 0.0]])
    assert fill_opponent_roles(play, v) == {0: 0}


def test_a_tactic_the_match_lacks_is_named_before_anything_runs():
    factory = RegistryFactory({"shoot": Scripts()})
    with pytest.raises(ValueError, match=r"defend_lane \(line 13\), defend_point \(line 10\)"):
        PlayExecutor(NAIVE, factory, (1, 2, 3, 4))
    scripts = Scripts()
    builders = {name: scripts for name in ("shoot", "defend_point", "defend_lane")}
    ex = PlayExecutor(NAIVE, RegistryFactory(builders), (1, 2, 3, 4))
    assert ex.decide(view(), 0.0, CommandRecord(5)).tactics[1] == "shoot"


@pytest.mark.parametrize("kwargs, message", [
    (dict(goalie=-1), "goalie"), (dict(switch_margin=-0.1), "switch_margin"),
    (dict(default_timeout=0.0), "default_timeout"), (dict(opportunity_time=math.nan),
                                                     "opportunity_time"),
    (dict(opportunity_probability=1.5), "opportunity_probability")])
def test_bad_configuration_is_a_clear_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ExecutorConfig(**kwargs)


def test_bad_robots_and_time_are_clear_errors():
    with pytest.raises(ValueError, match="distinct"):
        PlayExecutor(NAIVE, Scripts(), (1, 1))
    ex, _ = executor()
    with pytest.raises(ValueError, match="finite"):
        ex.decide(view(), math.nan, CommandRecord(5))
    with pytest.raises(ValueError, match="field robot 4 is not in the view's 3 own robots"):
        ex.decide(view(own=np.zeros((3, 2))), 0.0, CommandRecord(5))
