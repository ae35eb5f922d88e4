"""The rest of Table 7.1 (issue 20): each tactic's seeded trial (keepout.soccer.tactic_trials),
judged on the true state. The default run plays a few seeds of each and asserts a lower
bound; the 30-seed rates are expensive."""

import pytest

from keepout.soccer import tactic_trials
from keepout.soccer.scenarios import measure
from keepout.soccer.tactics import TACTIC_CLASSES, Status, Tactic


@pytest.mark.parametrize("name", sorted(tactic_trials.TRIALS))
def test_each_tactic_succeeds_on_most_of_a_few_seeds(name):
    rate = measure(name, tactic_trials.TRIALS[name], 3)
    assert rate.successes >= 2, rate


class _Liar(Tactic):
    """Reports success at once and does nothing: the judges must look at the world."""

    def step(self, view, order):
        order.stop()
        return Status.SUCCEEDED


@pytest.mark.parametrize("name", sorted(tactic_trials.TRIALS))
def test_a_tactic_that_only_claims_success_fails_its_trial(name, monkeypatch):
    monkeypatch.setitem(TACTIC_CLASSES, name, _Liar)
    assert not tactic_trials.TRIALS[name](0)


@pytest.mark.expensive
@pytest.mark.parametrize("name", sorted(tactic_trials.TRIALS))
def test_each_tactic_succeeds_in_most_of_30_seeded_trials(name):
    rate = measure(name, tactic_trials.TRIALS[name], 30)
    print(rate)
    assert rate.interval[0] > 0.75, rate
