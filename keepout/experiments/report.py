"""The Markdown report: each thesis claim beside what was measured, figures, and timing."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from keepout.experiments.stats import LEVEL, Claim
from keepout.experiments.thesis import Beside


@dataclass(frozen=True)
class Timing:
    """Attributes:
    measured_s: summed task wall time of this sweep (tasks run now or earlier), s.
    units: work units (trials, games) per task kind in this sweep.
    rate: measured seconds per unit by task kind (one core each, all cores busy).
    full_units: work units at full size.
    full_core_s: extrapolated core-seconds at full size.
    critical_path_s: the longest chain of dependent tasks at full size, s: no number of
        cores finishes faster.
    """

    measured_s: float
    units: dict[str, int]
    rate: dict[str, float]
    full_units: int
    full_core_s: float
    critical_path_s: float

    def cores_for(self, seconds: float) -> int | None:
        """Cores at which the full size fits in ``seconds``, if any number does."""
        if math.isnan(self.full_core_s) or not self.critical_path_s <= seconds:
            return None
        return max(1, math.ceil(self.full_core_s / seconds))


def _hours(seconds: float) -> str:
    return f"{seconds / 3600:.1f} h" if seconds >= 3600 else f"{seconds / 60:.1f} min"


def timing_section(timing: Timing) -> list[str]:
    lines = ["## Cost", "",
             "| task kind | units | measured s/unit |", "|---|---:|---:|"]
    for kind in sorted(timing.units):
        lines.append(f"| {kind} | {timing.units[kind]} | {timing.rate[kind]:.4f} |")
    cores = timing.cores_for(3600.0)
    lines += ["",
              f"This sweep: {_hours(timing.measured_s)} of task time. At full size "
              f"({timing.full_units:,} units) the same rates give "
              f"{_hours(timing.full_core_s)} of core time: {_hours(timing.full_core_s / 2)} "
              f"on this 2-core machine. The longest chain of dependent tasks takes "
              f"{_hours(timing.critical_path_s)}, so "
              + (f"**{cores} cores** finish it in one hour." if cores else
                 "it cannot finish in one hour on any number of cores at this speed."),
              "Rates are per busy core; resumed tasks count only the time of their last "
              "attempt, so a resumed sweep underestimates them. Goofspiel sizes not run "
              "here are scaled from a measured size by cards per game.", ""]
    return lines


def claims_section(claims: Sequence[Claim]) -> list[str]:
    lines = ["## Claims", "",
             f"One-sided Welch t-tests at the {1 - LEVEL:.0%} level (two-sided where the "
             "thesis claims no difference); a paired t-test on each run's difference where "
             "both values come from the same runs (a learning curve's points). Means ± 95% "
             "intervals; `n` counts runs, or a single run's trials when there is one run "
             "(which ignores run-to-run variance). A claim of equality is *inconclusive* "
             "unless an equivalence test (TOST) within a stated margin supports it: not "
             "finding a difference does not show there is none.", "",
             "| § | claim | thesis found | measured | p | verdict |",
             "|---|---|---|---|---:|---|"]
    for c in claims:
        measured = f"{c.left_label} {c.left} {c.relation} {c.right_label} {c.right}"
        p = "–" if math.isnan(c.p_value) else f"{c.p_value:.3g}"
        lines.append(f"| {c.section} | {c.statement} | {c.thesis} | {measured} | {p} | "
                     f"**{c.verdict}** |")
    return lines + [""]


def thesis_section(rows: Sequence[Beside]) -> list[str]:
    """The thesis's numbers beside ours: only values its text states, each with where."""
    lines = ["## The thesis's numbers beside ours", "",
             "Only values the thesis's text states are given (none is read off a plot: the "
             "figures' images are not in the text); where it states none, the row says what "
             "it does state. Ours: mean [95% interval] over runs.", "",
             "| quantity | thesis | ours | thesis inside our interval | where the thesis "
             "states it |", "|---|---|---|---|---|"]
    lines += [f"| {r.quantity} | {r.thesis} | {r.ours} | {r.inside} | {r.where} |"
              for r in rows]
    return lines + [""]


def render_report(title: str, config: dict, claims: Sequence[Claim], figures: Sequence[Path],
                  timing: Timing, notes: Sequence[str], folder: Path,
                  thesis: Sequence[Beside] = ()) -> str:
    lines = [f"# {title}", ""]
    for note in notes:
        lines += [note, ""]
    lines += thesis_section(thesis)
    lines += claims_section(claims)
    lines += ["## Figures", ""]
    for figure in figures:
        lines += [f"![{figure.stem}]({figure.relative_to(folder)})", ""]
    lines += ["The table behind them is `results.csv`.", ""]
    lines += timing_section(timing)
    lines += ["## Configuration", "", "```json", json.dumps(config, indent=2, sort_keys=True),
              "```", ""]
    return "\n".join(lines)
