"""Figure 7.5 and the numbers behind it: the ESR of each rule against each defence, the
selection probabilities over time, and a defence that switches half-way (beyond the
thesis). Computation in :mod:`keepout.soccer.adaptation`; files written atomically here."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from keepout.atomic import write_bytes_atomic, write_text_atomic
from keepout.soccer.adaptation import (
    AdaptationCurves,
    SuccessTable,
    WoLFPlays,
    simulate_rule,
    simulate_wolf,
)
from keepout.soccer.play import Result
from keepout.soccer.playbook import DEFAULT_MIN_WEIGHT, CompetitionRule, NormalizedRule

#: Trials whose ESR the report prints (1-based, as a match counts them).
KEY_TRIALS = (1, 10, 50, 100)


@dataclass(frozen=True)
class AdaptationStudy:
    """What ``keepout soccer adapt`` computes.

    Attributes:
        table: the success table simulated.
        defences: the defences of the ESR panels (Figure 7.5's (a) block, (b) active_def);
            the next panel shows the normalized rule's selection probabilities against the
            first ((c) against block); :func:`panel_titles` names each.
        curves: curves[rule][scenario], scenario a defence or ``"a->b"`` (switching).
        switch: the switching scenario's name, or None.
    """

    table: SuccessTable
    defences: tuple[str, ...]
    curves: dict[str, dict[str, AdaptationCurves]]
    switch: str | None


def run_study(table: SuccessTable, defences: tuple[str, ...], *, trials: int, runs: int,
              seed: int, miss: Result = Result.COMPLETED, wolf: WoLFPlays | None = None,
              switch: tuple[str, str] | None = None,
              min_weight: float = DEFAULT_MIN_WEIGHT) -> AdaptationStudy:
    """Every rule on every scenario, each with its own seeded generator
    ``[seed, rule index, scenario index]`` so adding one changes no other."""
    scenarios = {d: table.against(d) for d in defences}
    switch_name = None
    if switch is not None:
        first, second = (table.against(d) for d in switch)
        half = trials // 2
        switch_name = f"{switch[0]}->{switch[1]}"
        scenarios[switch_name] = np.vstack([np.broadcast_to(first, (half, len(first))),
                                            np.broadcast_to(second,
                                                            (trials - half, len(first)))])
    rules = {
        "normalized": lambda r, g: simulate_rule(r, NormalizedRule(), g, trials=trials,
                                                 runs=runs, min_weight=min_weight),
        f"competition (miss {miss.value})": lambda r, g: simulate_rule(
            r, CompetitionRule(), g, trials=trials, runs=runs, miss=miss,
            min_weight=min_weight),
    }
    if wolf is not None:
        rules["WoLF-PHC"] = lambda r, g: simulate_wolf(r, wolf, g, trials=trials, runs=runs)
    curves = {
        name: {scenario: simulate(rates, np.random.default_rng([seed, i, j]))
               for j, (scenario, rates) in enumerate(scenarios.items())}
        for i, (name, simulate) in enumerate(rules.items())}
    return AdaptationStudy(table, tuple(defences), curves, switch_name)


def summary(study: AdaptationStudy) -> str:
    """The key numbers: ESR at trials 1, 10, 50, 100 (as available) and the bounds."""
    lines = [f"success table: {study.table.source}; plays: {', '.join(study.table.plays)}"]
    for name, by_scenario in study.curves.items():
        for scenario, c in by_scenario.items():
            trials = [t for t in KEY_TRIALS if t <= len(c.esr)]
            values = ", ".join(f"t={t}: {c.esr[t - 1]:.4f}±{c.esr_half_width[t - 1]:.4f}"
                               for t in trials)
            lines.append(f"{name:>28} v. {scenario:<18} ESR {values}; mean over trials "
                         f"{c.esr.mean():.4f}; random {_bound(c.random_bound)}, "
                         f"best play {_bound(c.best_bound)} ({c.runs} runs)")
    return "\n".join(lines)


def _bound(values: np.ndarray) -> str:
    """A bound, or 'first -> last' where the defence switches."""
    first, last = float(values[0]), float(values[-1])
    return f"{first:.4f}" if first == last else f"{first:.4f} -> {last:.4f}"


def write_csv(study: AdaptationStudy, path: Path) -> Path:
    """One row per rule, scenario and trial: ESR, its half-width, bounds, probabilities."""
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["rule", "scenario", "trial", "esr", "half_width", "random", "best",
                     *(f"p[{p}]" for p in study.table.plays)])
    for name, by_scenario in study.curves.items():
        for scenario, c in by_scenario.items():
            for t in range(len(c.esr)):
                writer.writerow([name, scenario, t + 1, f"{c.esr[t]:.6f}",
                                 f"{c.esr_half_width[t]:.6f}", f"{c.random_bound[t]:.6f}",
                                 f"{c.best_bound[t]:.6f}",
                                 *(f"{v:.6f}" for v in c.probabilities[t])])
    return write_text_atomic(path, buffer.getvalue())


#: Figure 7.5's panels: (a) ESR v. block, (b) ESR v. active_def, (c) the selection
#: probabilities v. block.
THESIS_PANELS = {"block": "a", "active_def": "b", "probabilities block": "c"}


def panel_titles(study: AdaptationStudy) -> list[str]:
    """Each panel's title: the thesis's letter where the panel is one of Figure 7.5's,
    else named as ours (a defence the figure lacks, the switching defence of item 7)."""
    titles = []
    for defence in study.defences:
        letter = THESIS_PANELS.get(defence)
        titles.append(f"({letter}) v. {defence}" if letter else f"ours: v. {defence}")
    first = study.defences[0]
    letter = THESIS_PANELS.get(f"probabilities {first}")
    what = f"normalized rule's selection v. {first}"
    titles.append(f"({letter}) {what}" if letter else f"ours: {what}")
    if study.switch:
        before, _, after = study.switch.partition("->")
        titles.append(f"beyond the thesis: v. {before}, switching to {after} half-way")
    return titles


def draw_figure(study: AdaptationStudy, path: Path) -> Path:
    """Figure 7.5: ESR panels with the random and best-play bounds, then the normalized
    rule's selection probabilities against the first defence, then the switching case."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = list(study.defences) + ["probabilities"] + ([study.switch] if study.switch
                                                         else [])
    figure, axes = plt.subplots(1, len(panels), figsize=(4.8 * len(panels), 3.8),
                                squeeze=False)
    for axis, panel, title in zip(axes[0], panels, panel_titles(study), strict=True):
        if panel == "probabilities":
            c = study.curves["normalized"][study.defences[0]]
            x = np.arange(1, len(c.esr) + 1)
            for p, name in enumerate(study.table.plays):
                axis.plot(x, c.probabilities[:, p], label=name)
            axis.set_ylim(0, 1)
            axis.set_ylabel("selection probability")
            axis.set_title(title, fontsize=9)
        else:
            for name, by_scenario in study.curves.items():
                c = by_scenario[panel]
                x = np.arange(1, len(c.esr) + 1)
                axis.plot(x, c.esr, label=name)
                # a success rate lies in [0, 1]: the band is clipped to it
                axis.fill_between(x, np.clip(c.esr - c.esr_half_width, 0.0, 1.0),
                                  np.clip(c.esr + c.esr_half_width, 0.0, 1.0), alpha=0.25)
            axis.plot(x, c.random_bound, "k:", label="random play")
            axis.plot(x, c.best_bound, "k--", label="best play")
            shown = [c.random_bound, c.best_bound] + [b[panel].esr
                                                      for b in study.curves.values()]
            low = float(min(v.min() for v in shown))
            high = float(max(v.max() for v in shown))
            axis.set_ylim(low - 0.05 * (high - low) - 0.005, high + 0.05 * (high - low) + 0.005)
            axis.set_ylabel("expected success rate")
            axis.set_title(title, fontsize=9)
        axis.set_xlabel("trial")
        axis.legend(fontsize=7, loc="best", framealpha=0.6)
    figure.suptitle(f"Playbook adaptation on {study.table.source} "
                    f"({next(iter(next(iter(study.curves.values())).values())).runs} runs)",
                    fontsize=9)
    figure.tight_layout()
    figure.text(0.5, -0.02, "Lines: ESR (probability-weighted success rate) averaged over "
                "runs. Bands: 95% normal intervals of that mean over runs, clipped to [0, 1]. "
                "Dotted and dashed: the ESR of a uniformly random play and of the best play.",
                ha="center", va="top", fontsize=7, wrap=True)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    plt.close(figure)
    return write_bytes_atomic(path, buffer.getvalue())
