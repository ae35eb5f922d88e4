"""The learned challengers at their default sizes against the exact worst case: they must
recover most of it, and more training must no longer change their value (expensive: the
sizes are the defaults; scripts/*_challenger_convergence.py measure the same at more seeds)."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.games.goofspiel import (
    CHALLENGER_GAMES,
    challenger_coder,
    goofspiel_coder,
    play_agents,
)
from keepout.learning.games.goofspiel_exact import agent_bidder, best_response, exact_value
from keepout.learning.games.gridsoccer import (
    CHALLENGER_STEPS,
    GridSoccer,
    behaviour_table,
    soccer_config,
    train,
    train_challenger,
)
from keepout.learning.games.gridsoccer_exact import best_response as soccer_best_response
from keepout.learning.games.gridsoccer_exact import induced_model, percent_won
from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config
from keepout.learning.phc import PHCVariant, PolicyHillClimber
from keepout.learning.validation import train_goofspiel_challenger


@pytest.mark.expensive
def test_goofspiel_challenger_at_full_strength_has_converged():
    n, rng = 4, np.random.default_rng(11)
    coder = goofspiel_coder(n)
    one, two = (GraWoLF(goofspiel_config(coder.table_size, Variant.FAST)) for _ in "ab")
    for _ in range(10_000):
        play_agents(n, one, two, coder, rng)
    frozen = one.frozen()
    worst = best_response(n, agent_bidder(frozen, coder)).value
    ch_coder = challenger_coder(n)
    challenger = train_goofspiel_challenger(n, frozen, coder, CHALLENGER_GAMES, rng, ch_coder)
    value = exact_value(n, agent_bidder(frozen, coder), agent_bidder(challenger.frozen(),
                                                                     ch_coder))
    train_goofspiel_challenger(n, frozen, coder, CHALLENGER_GAMES, rng, ch_coder, challenger)
    longer = exact_value(n, agent_bidder(frozen, coder), agent_bidder(challenger.frozen(),
                                                                      ch_coder))
    assert worst <= min(value, longer)
    assert value / worst > 0.6  # most of the exact exploitability
    assert abs(longer - value) < 0.25 * abs(worst)  # twice the training: little change


@pytest.mark.expensive
def test_gridsoccer_challenger_at_full_strength_has_converged():
    rng = np.random.default_rng(12)
    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(rng), a, b, 200_000)
    model = induced_model(behaviour_table(a))
    exact = soccer_best_response(behaviour_table(a)).percent_won
    challenger = train_challenger(a, rng, CHALLENGER_STEPS)
    value = percent_won(model, behaviour_table(challenger))
    train_challenger(a, rng, CHALLENGER_STEPS, challenger)
    longer = percent_won(model, behaviour_table(challenger))
    assert exact <= min(value, longer)
    assert (50 - value) / (50 - exact) > 0.6
    assert abs(longer - value) < 0.25 * (50 - exact)
