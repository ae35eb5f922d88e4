"""One experiment end to end: its tasks on the runner, one results table, figures, a report.

An :class:`Experiment` is data plus three pure steps — gather rows from task results, draw
figures from rows, state claims from rows — so each step is testable without Ray, and the
report can be rebuilt from a finished sweep.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from keepout.experiments.files import write_csv_atomic, write_json_atomic, write_text_atomic
from keepout.experiments.report import Timing, render_report
from keepout.experiments.runner import RayOptions, Task, run_sweep
from keepout.experiments.stats import Claim
from keepout.experiments.thesis import Beside
from keepout.lock import FolderLock


@dataclass(frozen=True)
class Experiment:
    """Attributes:
    game, name: e.g. ("keepout", "challengers"); results go to ``out/<name>/``.
    title: the report's heading, naming the thesis figures reproduced.
    config: the experiment's exact settings (written as ``config.json``).
    tasks: the independent runs, dependencies first.
    rows: task results by key -> the results table (one dict per row).
    figures: (rows, folder) -> the PNG files written.
    claims: (rows, task results) -> the thesis's claims beside the measurements.
    full_tasks: the tasks at full size, to extrapolate the wall time from this sweep's.
    notes: paragraphs for the report (protocol, deviations from the thesis).
    unit: what the tasks' costs count (trial, game), for the progress display.
    thesis: (rows, task results) -> the thesis's numbers beside ours
        (:mod:`keepout.experiments.thesis`), the report's first table.
    """

    game: str
    name: str
    title: str
    config: dict
    tasks: Sequence[Task]
    rows: Callable[[dict[str, dict]], list[dict]]
    figures: Callable[[list[dict], Path], list[Path]]
    claims: Callable[[list[dict], dict[str, dict]], list[Claim]]
    full_tasks: Sequence[Task]
    notes: Sequence[str] = ()
    unit: str = "trial"
    thesis: Callable[[list[dict], dict[str, dict]], list[Beside]] | None = None


def run_experiment(experiment: Experiment, out: Path, options: RayOptions | None = None,
                   show_progress: bool = True) -> Path:
    """Run (or resume) the sweep under ``out`` and write config, table, figures and report
    into ``out/<name>/``; returns the report's path. ``out`` is locked meanwhile: a second
    sweep there is refused, naming the process that holds it."""
    folder = out / experiment.name
    with FolderLock(out):
        return _run_locked(experiment, out, folder, options, show_progress)


def _run_locked(experiment: Experiment, out: Path, folder: Path, options: RayOptions | None,
                show_progress: bool) -> Path:
    write_json_atomic(folder / "config.json", {"game": experiment.game,
                                               "experiment": experiment.name,
                                               **experiment.config})
    results = run_sweep(experiment.tasks, out, options,
                        description=f"{experiment.game} {experiment.name}",
                        show_progress=show_progress, unit=experiment.unit)
    rows = experiment.rows(results)
    write_csv_atomic(folder / "results.csv", rows)
    figures = experiment.figures(rows, folder)
    claims = experiment.claims(rows, results)
    timing = measure_timing(experiment.tasks, results, experiment.full_tasks)
    thesis = experiment.thesis(rows, results) if experiment.thesis is not None else []
    report = render_report(experiment.title, experiment.config, claims, figures, timing,
                           experiment.notes, folder, thesis)
    path = folder / "report.md"
    write_text_atomic(path, report)
    return path


def kind_of(task: Task) -> str:
    return task.params["kind"]


def _scaled_rate(kind: str, rate: dict[str, float]) -> float:
    """An unmeasured ``<base>-n<N>`` kind (goofspiel with N cards) from a measured one of the
    same base, scaled by N/M: a game's cost grows with its rounds (measured here: n = 4, 8,
    13 cost 2.7, 5.8, 7.6 ms a self-play game, so the scaling overestimates large n)."""
    base, _, n = kind.rpartition("-n")
    for known, value in rate.items():
        known_base, _, m = known.rpartition("-n")
        if base and known_base == base and n.isdigit() and m.isdigit():
            return value * int(n) / int(m)
    return math.nan


def measure_timing(tasks: Sequence[Task], results: dict[str, dict],
                   full_tasks: Sequence[Task]) -> Timing:
    """Seconds per unit of work by task kind, measured on this sweep's tasks, applied to
    the full-size tasks; the critical path is the longest chain of ``needs``."""
    seconds: dict[str, float] = defaultdict(float)
    units: dict[str, int] = defaultdict(int)
    for task in tasks:
        seconds[kind_of(task)] += results[task.key]["wall_s"]
        units[kind_of(task)] += task.cost
    rate = {kind: seconds[kind] / units[kind] for kind in units if units[kind]}
    for task in full_tasks:
        rate.setdefault(kind_of(task), _scaled_rate(kind_of(task), rate))
    by_key = {task.key: task for task in full_tasks}
    chain: dict[str, float] = {}
    for task in full_tasks:
        own = rate.get(kind_of(task), math.nan) * task.cost
        chain[task.key] = own + max((chain[key] for key in task.needs), default=0.0)
    full = sum(rate.get(kind_of(task), math.nan) * task.cost for task in by_key.values())
    return Timing(measured_s=sum(seconds.values()), units=dict(units), rate=rate,
                  full_units=sum(task.cost for task in full_tasks), full_core_s=full,
                  critical_path_s=max(chain.values(), default=0.0))
