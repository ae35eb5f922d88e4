"""The referee: scoring, the collision rule, the time limit and the payoffs."""

import numpy as np
import pytest

from keepout.task.config import KeepoutConfig
from keepout.task.rules import PAYOFFS, Outcome, discounted_return, judge

CONFIG = KeepoutConfig(circle_radius=0.3)


def test_attacker_scores_inside_the_circle():
    assert judge(np.array([0.0, 0.29]), np.array([0.5, 0.5]), False, 1.0, CONFIG) is Outcome.SCORED
    assert judge(np.array([0.0, 0.31]), np.array([0.5, 0.5]), False, 1.0, CONFIG) is None


def test_collision_ends_the_trial_only_with_the_defender_between():
    attacker, between, behind = np.array([0.0, 0.8]), np.array([0.0, 0.62]), np.array([0.0, 0.98])
    assert judge(attacker, between, True, 1.0, CONFIG) is Outcome.COLLISION
    assert judge(attacker, behind, True, 1.0, CONFIG) is None
    assert judge(attacker, between, False, 1.0, CONFIG) is None
    lenient = KeepoutConfig(circle_radius=0.3, collision_rule=False)
    assert judge(attacker, between, True, 1.0, lenient) is None


def test_time_limit():
    far = np.array([0.0, 0.8]), np.array([0.0, 0.4])
    assert judge(*far, False, 9.99, CONFIG) is None
    assert judge(*far, False, 10.0, CONFIG) is Outcome.TIMEOUT


def test_payoffs_are_zero_sum_and_discounted_per_second():
    for payoff in PAYOFFS.values():
        assert payoff.attacker + payoff.defender == 0
    assert discounted_return(Outcome.SCORED, 2.5, CONFIG) == pytest.approx(0.8**2.5)
    assert discounted_return(Outcome.COLLISION, 2.5, CONFIG) == 0.0
    assert discounted_return(Outcome.TIMEOUT, 10.0, CONFIG) == 0.0
