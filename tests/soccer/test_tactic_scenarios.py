"""Tactic scenarios (issue 20, item 5): rates over seeded trials, each with its interval.

The full rates (50 trials each) are expensive; the default run plays a few seeded trials of
the cheapest scenarios, which must still succeed."""

import pytest

from keepout.soccer import scenarios


def test_shoot_aim_scores_from_the_penalty_spot_on_a_few_seeds():
    assert all(scenarios.shoot_trial(seed) for seed in range(2))


def test_a_settled_goalie_or_block_saves_a_midfield_shot_that_scores_without_them():
    assert not scenarios.midfield_shot_stopped(0, (), settle=1.0)
    assert scenarios.midfield_shot_stopped(0, ("goalie",), settle=1.0)
    assert scenarios.midfield_shot_stopped(0, ("block 300 900 0",), settle=1.0)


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
                                 scenarios.midfield_shot_stopped(s, d), 50)
        print(cold)
        assert cold.interval[0] > 0.3  # nobody stops none (0/50)
