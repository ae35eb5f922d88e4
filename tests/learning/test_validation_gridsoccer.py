"""Grid soccer's ordering (Figure 4.6) at a reduced size: WoLF-PHC is the hardest of the three
self-play learners to exploit, with an interval over seeds (issue 18, item 7).

The size: 100,000 self-play steps per learner (a tenth of the full run), each scored by the
exact best response (:mod:`keepout.learning.games.gridsoccer_exact`) -- the strongest
challenger there is, and one with no sampling noise, where a Q challenger needs 1,000,000
steps of its own per policy to be trustworthy (README). Fewer steps do not separate them:
after 50,000 WoLF is still exploited in nearly every game (0.04% won, README). Measured at
this size (% won against the exact best response, WoLF / PHC(L) / PHC(W)): seed 0
15.4 / 4.9 / 0.5, seed 1 19.2 / 0.1 / 1.0, seed 2 3.7 / 0.0 / 1.5, seed 3 18.5 / 0.2 / 9.9.

The interval: WoLF's lead over the better PHC varies from 2 to 18 points between seeds, so
a t-interval on its mean needs more seeds than this size affords (at four it reaches
-0.4); the test is on ranks instead. Were the three learners alike, each would be the
hardest to exploit in a seed with chance 1/3, and WoLF in all four with chance
3^-4 = 0.012; equivalently, WoLF top in 4 of 4 puts the one-sided 95% lower bound on its
chance of being top at 0.05^(1/4) = 0.47, above 1/3. About a minute per learner and seed
on one core: expensive.
"""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.validation import SOCCER_PLAYERS, gridsoccer_rows, gridsoccer_run

STEPS = 100_000
SEEDS = (0, 1, 2, 3)


@pytest.mark.expensive
def test_wolf_is_hardest_to_exploit_at_a_reduced_size():
    """The exact-best-response row's verdict is "match" and agrees with its numbers; WoLF is
    the hardest to exploit in every seed, which three alike learners would be with chance
    3^-n (below 0.05)."""
    runs = {p: [gridsoccer_run(p, STEPS, 0, 1, 0, 0, seed) for seed in SEEDS]
            for p in SOCCER_PLAYERS}  # no Q challenger: its 0 + 0 steps score nothing
    rows = gridsoccer_rows(runs, f"{STEPS} steps, exact best response, seeds {list(SEEDS)}")
    exact = next(r for r in rows if r.experiment.endswith("exact best response"))
    wolf, phc_l, phc_w = (float(x) for x in exact.ours.split(" / "))
    assert exact.agrees and wolf > max(phc_l, phc_w), exact
    won = {p: np.array([r["exact"] for r in runs[p]]) for p in SOCCER_PLAYERS}
    top = won["WoLF"] > np.maximum(won["PHC(L)"], won["PHC(W)"])
    assert top.all(), won
    assert (1 / 3) ** len(SEEDS) < 0.05
