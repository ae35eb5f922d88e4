"""Figures in the thesis's style: grouped bars with 95% intervals, curves with 95% bands.

Plain functions of already-summarised numbers (mean, half-width); NaN half-widths (a
single run) draw no interval. An interval is clipped to the quantity's feasible range
(``bounds``: an expected discounted reward lies in [0, 1]), and every figure says under it
what its bars or bands are. Where the thesis's text states a value, a bar carries it as a
black diamond labelled "thesis". Files are rendered in memory and written atomically.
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
    """One panel of grouped bars: ``values[series][group] = (mean, half_width)``;
    ``thesis[series][group]``: the thesis's value for that bar (None where it states none)."""

    title: str
    groups: Sequence[str]
    values: dict[str, Sequence[tuple[float, float]]]
    ylabel: str
    bounds: tuple[float, float] | None = None
    thesis: dict[str, Sequence[float | None]] | None = None


@dataclass(frozen=True)
class Curves:
    """One panel of curves: ``lines[label] = (x, mean, half_width)`` arrays; optional
    horizontal ``baseline`` (label, value)."""

    title: str
    lines: dict[str, tuple[Sequence[float], Sequence[float], Sequence[float]]]
    xlabel: str
    ylabel: str
    baseline: tuple[str, float] | None = None
    bounds: tuple[float, float] | None = None


def _save(figure, path: Path) -> Path:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=120, bbox_inches="tight")
    plt.close(figure)
    write_bytes_atomic(path, buffer.getvalue())
    return path


BAR_CAPTION = ("Bars: means over runs (one run: over its trials). Whiskers: 95% t-intervals "
               "of the mean, clipped to the quantity's range.")
THESIS_CAPTION = " Black diamonds: the thesis's values, where its text states them."
CURVE_CAPTION = ("Lines: means over runs at each point. Bands: 95% t-intervals across runs, "
                 "clipped to the quantity's range.")


def clipped(mean: np.ndarray, half: np.ndarray, bounds: tuple[float, float] | None
            ) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of ``mean ± half`` within ``bounds``."""
    low, high = mean - half, mean + half
    if bounds is not None:
        low, high = np.clip(low, *bounds), np.clip(high, *bounds)
    return low, high


def _caption(figure, text: str) -> None:
    figure.text(0.5, -0.02, text, ha="center", va="top", fontsize="small", wrap=True)


def _colour(label: str, index: int) -> str:
    return COLOURS.get(label.split()[0].lower(), f"C{index}")


def bar_figure(path: Path, panels: Sequence[Bars], suptitle: str = "",
               caption: str = BAR_CAPTION) -> Path:
    figure, axes = plt.subplots(1, len(panels), figsize=(4.5 * len(panels), 3.8),
                                squeeze=False)
    for ax, panel in zip(axes[0], panels, strict=True):
        n_series = len(panel.values)
        width = 0.8 / max(n_series, 1)
        x = np.arange(len(panel.groups))
        marked = False
        for i, (label, values) in enumerate(panel.values.items()):
            means = np.array([m for m, _ in values], dtype=float)
            halves = np.nan_to_num(np.array([h for _, h in values], dtype=float))
            low, high = clipped(means, halves, panel.bounds)
            at = x + (i - (n_series - 1) / 2) * width
            ax.bar(at, means, width, yerr=np.vstack([means - low, high - means]),
                   capsize=3, label=label, color=_colour(label, i), edgecolor="black",
                   linewidth=0.5)
            stated = (panel.thesis or {}).get(label)
            if stated is not None:
                shown = [(a, v) for a, v in zip(at, stated, strict=True) if v is not None]
                if shown:
                    ax.plot(*zip(*shown, strict=True), linestyle="none", marker="D",
                            color="black", markersize=6, zorder=3,
                            label=None if marked else "thesis")
                    marked = True
        ax.set_xticks(x, panel.groups)
        ax.set_title(panel.title)
        ax.set_ylabel(panel.ylabel)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.legend(fontsize="small")
    if suptitle:
        figure.suptitle(suptitle)
    if any(panel.thesis for panel in panels) and caption == BAR_CAPTION:
        caption += THESIS_CAPTION
    _caption(figure, caption)
    return _save(figure, path)


def curve_figure(path: Path, panels: Sequence[Curves], suptitle: str = "",
                 caption: str = CURVE_CAPTION) -> Path:
    figure, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.8),
                                squeeze=False)
    for ax, panel in zip(axes[0], panels, strict=True):
        for i, (label, (x, mean, half)) in enumerate(panel.lines.items()):
            x, mean = np.asarray(x, dtype=float), np.asarray(mean, dtype=float)
            half = np.nan_to_num(np.asarray(half, dtype=float))
            colour = _colour(label, i)
            ax.plot(x, mean, label=label, color=colour, marker="o" if x.size < 12 else None,
                    markersize=3)
            low, high = clipped(mean, half, panel.bounds)
            ax.fill_between(x, low, high, color=colour, alpha=0.2, linewidth=0)
        if panel.baseline is not None:
            ax.axhline(panel.baseline[1], color="black", linestyle="--", linewidth=1,
                       label=panel.baseline[0])
        ax.set_title(panel.title)
        ax.set_xlabel(panel.xlabel)
        ax.set_ylabel(panel.ylabel)
        ax.legend(fontsize="small")
    if suptitle:
        figure.suptitle(suptitle)
    _caption(figure, caption)
    return _save(figure, path)
