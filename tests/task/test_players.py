"""Keepout players: how a learner starts, for each side and each critic start."""

import numpy as np
import pytest

from keepout.learning import GraWoLFConfig
from keepout.task.config import KeepoutConfig
from keepout.task.players import make_learner


@pytest.mark.parametrize("start, lowest", [
    ("lowest", {"attacker": 0.0, "defender": -1.0}),
    ("zero", {"attacker": 0.0, "defender": 0.0}),
])
def test_a_learners_critic_starts_as_configured_and_its_policy_random(start, lowest):
    config = KeepoutConfig(critic_start=start)
    features = np.arange(7 * config.tilings).reshape(7, config.tilings)
    for side in ("attacker", "defender"):
        for name in ("wolf", "challenger"):
            learner = make_learner(name, config, side)
            np.testing.assert_allclose(learner.values(features), lowest[side])
            np.testing.assert_allclose(learner.probabilities(features), 1 / 7)
            assert GraWoLFConfig.from_dict(learner.config.to_dict()) == learner.config


def test_a_checkpoint_from_before_the_critic_start_loads_as_zero():
    spec = make_learner("wolf", KeepoutConfig(), "defender").config.to_dict()
    del spec["initial_weight"]
    assert GraWoLFConfig.from_dict(spec).initial_weight == 0.0


def test_an_unknown_critic_start_is_refused():
    with pytest.raises(ValueError, match="critic_start"):
        KeepoutConfig(critic_start="hopeful")
