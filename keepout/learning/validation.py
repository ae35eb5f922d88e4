"""Seeded experiments that set the learners beside the thesis's reported results.

Each ``validate_*`` function runs one family of experiments at a given size and returns
:class:`Row` s: what was measured, our number, the thesis's, and whether they agree in
direction. The command line prints them (``keepout games validate``); the tests run reduced
sizes and assert the same directions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from keepout.learning.games.matrix import (
    GAMES,
    distance_from_equilibrium,
    matrix_learner,
    play_repeated,
)
from keepout.learning.phc import PHCVariant


@dataclass(frozen=True)
class Row:
    """One line of a validation table.

    Attributes:
        experiment: game and protocol.
        measure: what the numbers are.
        ours: our measured value(s), formatted.
        thesis: the thesis's value or qualitative result, with its figure.
        agrees: whether ours points the same way as the thesis.
        note: size of the run, or why it differs.
    """

    experiment: str
    measure: str
    ours: str
    thesis: str
    agrees: bool
    note: str = ""


def matrix_distance(game: str, variant: PHCVariant, steps: int, seed: int,
                    ratio: float = 2.0, progress: bool = False) -> float:
    """Mean distance of the joint policy from equilibrium over the last fifth of training."""
    g = GAMES[game]
    learners = [matrix_learner(g, i, variant, ratio=ratio) for i in range(g.n_players)]
    record = play_repeated(g, learners, steps, np.random.default_rng(seed),
                           record_every=max(steps // 1000, 1), progress=progress)
    distance = distance_from_equilibrium(g, record)
    return float(distance[-max(len(distance) // 5, 1):].mean())


def validate_matrix(steps: int = 50_000, three_player_steps: int = 120_000,
                    seeds: Sequence[int] = (0,), progress: bool = False) -> list[Row]:
    """WoLF-PHC spirals in, PHC circles (Figs 4.3-4.4); 3-player pennies needs ratio 3 (4.7)."""
    rows = []
    for game, figure in (("matching-pennies", "Fig 4.3"), ("rps", "Fig 4.4")):
        wolf = [matrix_distance(game, PHCVariant.WOLF, steps, s, progress=progress)
                for s in seeds]
        phc = [matrix_distance(game, PHCVariant.PHC, steps, s, progress=progress)
               for s in seeds]
        rows.append(Row(
            f"{game}, self-play", "distance from equilibrium, last 20% (WoLF-PHC / PHC)",
            f"{np.mean(wolf):.3f} / {np.mean(phc):.3f}",
            f"{figure}: WoLF-PHC spirals in, PHC keeps circling",
            bool(np.mean(wolf) < 0.5 * np.mean(phc)),
            f"{steps} steps, seeds {list(seeds)}"))
    two = [matrix_distance("three-pennies", PHCVariant.WOLF, three_player_steps, s, ratio=2.0,
                           progress=progress) for s in seeds]
    three = [matrix_distance("three-pennies", PHCVariant.WOLF, three_player_steps, s,
                             ratio=3.0, progress=progress) for s in seeds]
    rows.append(Row(
        "three-player pennies, WoLF-PHC", "distance, last 20% (delta_l/delta_w = 2 / 3)",
        f"{np.mean(two):.3f} / {np.mean(three):.3f}",
        "Fig 4.7: converges with ratio 3, not with 2",
        bool(np.mean(three) < 0.1 and np.mean(two) > 0.3),
        f"{three_player_steps} steps, seeds {list(seeds)}"))
    return rows


def format_table(rows: Sequence[Row]) -> str:
    """A plain-text table, one experiment a line, with a MATCH / DIFFERS column."""
    header = ("experiment", "measure", "ours", "thesis", "verdict", "run")
    lines = [(r.experiment, r.measure, r.ours, r.thesis, "match" if r.agrees else "DIFFERS",
              r.note) for r in rows]
    widths = [max(len(str(x[i])) for x in [header, *lines]) for i in range(len(header))]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [fmt.format(*header), fmt.format(*("-" * w for w in widths))]
    out += [fmt.format(*line) for line in lines]
    return "\n".join(out)
