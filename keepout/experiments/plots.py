"""Figures in the thesis's style: grouped bars with 95% intervals, curves with 95% bands.

Plain functions of already-summarised numbers (mean, half-width); NaN half-widths (a
single run) draw no interval. Files are rendered in memory and written atomically.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from keepout.experiments.files import write_bytes_atomic  # noqa: E402

LABEL = {"wolf": "WoLF", "fast": "Fast", "slow": "Slow"}
COLOURS = {"wolf": "tab:blue", "fast": "tab:red", "slow": "tab:green", "random": "tab:gray"}


@dataclass(frozen=True)
class Bars:
    """One panel of grouped bars: ``values[series][group] = (mean, half_width)``."""

    title: str
    groups: Sequence[str]
    values: dict[str, Sequence[tuple[float, float]]]
    ylabel: str


@dataclass(frozen=True)
class Curves:
    """One panel of curves: ``lines[label] = (x, mean, half_width)`` arrays; optional
    horizontal ``baseline`` (label, value)."""

    title: str
    lines: dict[str, tuple[Sequence[float], Sequence[float], Sequence[float]]]
    xlabel: str
    ylabel: str
    baseline: tuple[str, float] | None = None


def _save(figure, path: Path) -> Path:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=120, bbox_inches="tight")
    plt.close(figure)
    write_bytes_atomic(path, buffer.getvalue())
    return path


def _colour(label: str, index: int) -> str:
    return COLOURS.get(label.split()[0].lower(), f"C{index}")


def bar_figure(path: Path, panels: Sequence[Bars], suptitle: str = "") -> Path:
    figure, axes = plt.subplots(1, len(panels), figsize=(4.5 * len(panels), 3.8),
                                squeeze=False)
    for ax, panel in zip(axes[0], panels, strict=True):
        n_series = len(panel.values)
        width = 0.8 / max(n_series, 1)
        x = np.arange(len(panel.groups))
        for i, (label, values) in enumerate(panel.values.items()):
            means = np.array([m for m, _ in values], dtype=float)
            halves = np.nan_to_num(np.array([h for _, h in values], dtype=float))
            ax.bar(x + (i - (n_series - 1) / 2) * width, means, width, yerr=halves,
                   capsize=3, label=label, color=_colour(label, i), edgecolor="black",
                   linewidth=0.5)
        ax.set_xticks(x, panel.groups)
        ax.set_title(panel.title)
        ax.set_ylabel(panel.ylabel)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.legend(fontsize="small")
    if suptitle:
        figure.suptitle(suptitle)
    return _save(figure, path)


def curve_figure(path: Path, panels: Sequence[Curves], suptitle: str = "") -> Path:
    figure, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.8),
                                squeeze=False)
    for ax, panel in zip(axes[0], panels, strict=True):
        for i, (label, (x, mean, half)) in enumerate(panel.lines.items()):
            x, mean = np.asarray(x, dtype=float), np.asarray(mean, dtype=float)
            half = np.nan_to_num(np.asarray(half, dtype=float))
            colour = _colour(label, i)
            ax.plot(x, mean, label=label, color=colour, marker="o" if x.size < 12 else None,
                    markersize=3)
            ax.fill_between(x, mean - half, mean + half, color=colour, alpha=0.2,
                            linewidth=0)
        if panel.baseline is not None:
            ax.axhline(panel.baseline[1], color="black", linestyle="--", linewidth=1,
                       label=panel.baseline[0])
        ax.set_title(panel.title)
        ax.set_xlabel(panel.xlabel)
        ax.set_ylabel(panel.ylabel)
        ax.legend(fontsize="small")
    if suptitle:
        figure.suptitle(suptitle)
    return _save(figure, path)
