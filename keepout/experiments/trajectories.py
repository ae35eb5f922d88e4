"""Strategy trajectories against the equilibrium, as in Figures 5.4-5.7.

One panel per player: each action's probability over the learning steps, with the
restricted equilibrium's probabilities as dashed lines labelled (as small rationals) at the
right. Where a player's equilibrium set is more than a point (Blotto's column player), each
action's range over the set is shaded instead of one arbitrary value drawn.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from keepout.experiments.plots import _save, plt
from keepout.learning.restricted import as_fraction


def trajectory_figure(path: Path, record: np.ndarray, record_every: int,
                      sets: Sequence[np.ndarray], action_names: Sequence[Sequence[str]],
                      title: str) -> Path:
    """Draw ``record`` ``(rows, players, max |A_i|)`` against each player's equilibrium
    set (``sets[i]``: ``(m_i, |A_i|)`` vertices) and write a PNG to ``path``."""
    steps = (np.arange(record.shape[0]) + 1) * record_every
    figure, axes = plt.subplots(1, len(sets), figsize=(5.5 * len(sets), 3.8), squeeze=False)
    for player, (ax, vertices, names) in enumerate(zip(axes[0], sets, action_names,
                                                       strict=True)):
        labels: dict[tuple[float, float], list[str]] = {}
        for a, name in enumerate(names):
            colour = f"C{a}"
            ax.plot(steps, record[:, player, a], color=colour, linewidth=1, label=name)
            low, high = float(vertices[:, a].min()), float(vertices[:, a].max())
            if high - low > 1e-9:
                ax.axhspan(low, high, color=colour, alpha=0.15, linewidth=0)
            else:
                ax.axhline(low, color=colour, linestyle="--", linewidth=0.8)
            labels.setdefault((round(low, 9), round(high, 9)), []).append(name)
        for (low, high), group in labels.items():
            value = (str(as_fraction(low)) if high - low < 1e-9
                     else f"{as_fraction(low)}..{as_fraction(high)}")
            ax.annotate(f"{', '.join(group)}: {value}", xy=(1.01, 0.5 * (low + high)),
                        xycoords=("axes fraction", "data"), fontsize="small", va="center")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("steps")
        ax.set_ylabel("probability")
        ax.set_title(f"player {player + 1}")
        ax.legend(fontsize="small", loc="upper left")
    figure.subplots_adjust(wspace=0.6)
    figure.suptitle(title)
    return _save(figure, Path(path))
