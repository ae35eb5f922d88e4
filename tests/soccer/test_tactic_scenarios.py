"""Tactic scenarios (issue 20, item 5): rates over seeded trials, each with its interval.

The full rates (50 trials each) are expensive; the default run plays a few seeded trials of
the cheapest scenarios, which must still succeed."""

import pytest

from keepout.soccer import scenarios


def test_shoot_aim_scores_from_the_penalty_spot_on_a_few_seeds():
    assert all(scenarios.shoot_trial(seed) for seed in range(2))


def test_a_settled_goalie_or_block_saves_midfield_shots_that_score_without_them():
    seeds = range(4)
    assert not any(scenarios.midfield_shot_stopped(s, (), settle=1.0) for s in seeds)
    assert sum(scenarios.midfield_shot_stopped(s, ("goalie",), settle=1.0) for s in seeds) >= 3
    assert sum(scenarios.midfield_shot_stopped(s, ("block 300 900 0",), settle=1.0)
               for s in seeds) >= 3


def test_a_goalie_caught_on_its_line_stops_most_midfield_shots():
    # it leans to the shot the shooter lines up (6 of these 10 went in before: 4/10)
    assert sum(scenarios.midfield_shot_stopped(s, ("goalie",)) for s in range(10)) >= 6


def test_the_rate_interval_is_wilson():
    rate = scenarios.Rate("x", 48, 50)
    low, high = rate.interval
    assert 0.86 < low < 0.87 and 0.98 < high < 0.995  # Wilson, not the normal approximation
    assert "48/50" in str(rate)


@pytest.mark.expensive
def test_scenario_rates():
    empty = scenarios.measure("shoot, empty goal", scenarios.shoot_trial, 50)
    print(empty)
    assert empty.successes >= 48  # at least 95% of 50
    guarded = scenarios.measure("shoot, goalie", lambda s: scenarios.shoot_trial(s, ("goalie",)),
                                50)
    print(guarded)
    assert guarded.interval[1] < empty.interval[0]  # scores less often
    passes = scenarios.measure("pass", scenarios.pass_trial, 50)
    print(passes)
    assert passes.interval[0] > 0.5  # most trials
    stopped = scenarios.measure("block+goalie", lambda s: scenarios.midfield_shot_stopped(
        s, ("goalie", "block 300 900 0")), 50)
    print(stopped)
    assert stopped.interval[0] > 0.5  # most shots


@pytest.mark.expensive
def test_mark_keeps_between_opponent_and_ball():
    fractions = [scenarios.mark_fraction(seed) for seed in range(20)]
    assert sum(fractions) / len(fractions) > 0.6


@pytest.mark.expensive
def test_goalie_and_block_alone_stop_most_midfield_shots_against_a_settled_defence():
    for defence in (("goalie",), ("block 300 900 0",)):
        settled = scenarios.measure(f"{defence} settled", lambda s, d=defence:
                                    scenarios.midfield_shot_stopped(s, d, 1.0), 50)
        print(settled)
        assert settled.interval[0] > 0.6
        cold = scenarios.measure(f"{defence} from the start", lambda s, d=defence:
                                 scenarios.midfield_shot_stopped(s, d), 100)
        print(cold)
        assert cold.interval[0] > (0.7 if defence == ("goalie",) else 0.5)  # nobody: 0/50


@pytest.mark.expensive
def test_the_goalies_saves_stay_within_the_reaction_bound():
    summary = scenarios.shot_summary(50)
    print("\n".join(summary.lines("goalie from the start")))
    assert summary.saved_unreachable <= 1  # the bound holds (a post's save aside)
    assert summary.covered < summary.saved_on_target <= summary.reachable + 1
