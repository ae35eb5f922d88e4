"""The play evaluation of §7.3.2: four offensive plays against three defences (Table 7.8).

Each pairing of an offensive play of Table 7.7 (``plays/table_7_7/``) with a defence
(``plays/defences/``) runs ``trials`` independent trials, two attackers against one
defender from the kick-off; a trial succeeds when the offense scores within ``time_limit``
(20 s). The trials are split into chunks, one runner task each
(:mod:`keepout.experiments.runner`), so they spread over cores and a stopped evaluation
resumes where it stopped. Trial ``i`` of pairing ``(p, d)`` draws from
``default_rng([seed, p, d, i])``, so the outcome of a trial does not depend on the chunking.

The trial itself is pluggable: a module-level function named ``"module:function"``,
:data:`TrialFn`, which the match provides (:data:`MATCH_TRIAL`). :func:`table_trial` is a
stand-in that draws each outcome from the thesis's Table 7.8, so the harness can run before
the match exists; what it produces is the thesis's numbers resampled, never a measurement.

From the measured counts: success rates with 95% Wilson intervals beside Table 7.8, and the
thesis's two claims checked on a table (:func:`check_claims`): no play is best against every
defence, and each play is the best response to some mix of defences (a linear programme per
play).
"""

from __future__ import annotations

import csv
import importlib
import io
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from scipy import optimize, stats

from keepout.experiments.runner import (
    RayOptions,
    Task,
    completed,
    execute,
    run_sweep,
    task_folder,
)
from keepout.soccer.adaptation import THESIS_TABLE_7_8, SuccessTable
from keepout.soccer.play import Play
from keepout.soccer.play_language import load_play

PLAYS_FOLDER = Path(__file__).parent / "plays"
OFFENSIVE_PLAYS = PLAYS_FOLDER / "table_7_7"
DEFENCES = PLAYS_FOLDER / "defences"
#: Table 7.7's order of the plays and defences (the rows and columns of Table 7.8).
PLAY_FILES = ("shoot_1.play", "shoot_2.play", "screen_1.play", "screen_2.play")
DEFENCE_FILES = ("block.play", "active_def.play", "brick.play")
#: The match's trial function (issue 21: :func:`keepout.soccer.match_plays.play_trial`).
MATCH_TRIAL = "keepout.soccer.match:evaluation_trial"
STAND_IN_TRIAL = "keepout.soccer.evaluation:table_trial"
THESIS_TRIALS = 750

#: ``trial(offence, defence, rng, time_limit) -> scored``: one trial of two attackers running
#: ``offence`` against one defender running ``defence`` from the kick-off; True when the
#: offense scores within ``time_limit`` s. It draws every random number from ``rng``. What
#: the match's version is expected to do: the attackers'
#: :class:`keepout.soccer.execution.PlayExecutor` runs
#: ``offence`` (no goalie; field robots = the two attackers) and is started again on the same
#: play whenever it ends without a goal (a shot taken completes it); the defender's runs
#: ``defence`` likewise; the trial ends at the first goal or at ``time_limit``.
TrialFn = Callable[[Play, Play, np.random.Generator, float], bool]


def evaluation_plays() -> tuple[tuple[Play, ...], tuple[Play, ...]]:
    """The offensive plays and the defences of Table 7.7, in the thesis's order."""
    return (tuple(load_play(OFFENSIVE_PLAYS / name) for name in PLAY_FILES),
            tuple(load_play(DEFENCES / name) for name in DEFENCE_FILES))


def resolve_trial(spec: str) -> TrialFn:
    """The trial function named ``"module:function"``; a clear error if there is none."""
    module_name, _, name = spec.partition(":")
    if not module_name or not name:
        raise ValueError(f"--trial must be 'module:function', got {spec!r}")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        hint = (" (the soccer match of issue 20 provides it; until then use "
                f"--trial {STAND_IN_TRIAL}, which resamples Table 7.8)"
                if spec == MATCH_TRIAL else "")
        raise ValueError(f"cannot import the trial module {module_name!r}: {error}{hint}") \
            from None
    function = getattr(module, name, None)
    if not callable(function):
        raise ValueError(f"{module_name} has no trial function {name!r}")
    return function


def table_trial(offence: Play, defence: Play, rng: np.random.Generator,
                time_limit: float) -> bool:
    """A stand-in trial: success with the thesis's Table 7.8 rate for this pairing (by the
    plays' names). It exercises the harness; it measures nothing."""
    return bool(rng.random() < THESIS_TABLE_7_8.against(defence.name)[
        _index(THESIS_TABLE_7_8.plays, offence.name, "thesis Table 7.8 play")])


def _index(names: Sequence[str], name: str, what: str) -> int:
    if name not in names:
        raise ValueError(f"no {what} {name!r} (has {', '.join(names)})")
    return list(names).index(name)


@dataclass(frozen=True)
class EvaluationConfig:
    """Attributes:
    trials: per pairing (the thesis: 750).
    seed: of every trial's generator.
    chunk: trials per runner task.
    time_limit: s, a goal within it is a success (the thesis: 20).
    trial: the trial function, ``"module:function"``.
    plays, defences: play files (paths), rows and columns of the table.
    realism: the sensing, a realism preset's name or TOML file (:mod:`keepout.realism`;
        the match's trial only, which gets its world as ``config=``).
    """

    trials: int = THESIS_TRIALS
    seed: int = 0
    chunk: int = 125
    time_limit: float = 20.0
    trial: str = MATCH_TRIAL
    plays: tuple[str, ...] = tuple(str(OFFENSIVE_PLAYS / name) for name in PLAY_FILES)
    defences: tuple[str, ...] = tuple(str(DEFENCES / name) for name in DEFENCE_FILES)
    realism: str = "thesis"

    def __post_init__(self) -> None:
        if self.realism != "thesis":
            if self.trial != MATCH_TRIAL:
                raise ValueError(f"realism {self.realism!r}: only the match's trial "
                                 f"({MATCH_TRIAL}) builds a world, not {self.trial}")
            self.world()  # a bad preset or file fails here
        if self.trials < 1 or self.chunk < 1:
            raise ValueError(f"trials and chunk must be at least 1, got {self.trials} and "
                             f"{self.chunk}")
        if not (math.isfinite(self.time_limit) and self.time_limit > 0):
            raise ValueError(f"time_limit must be finite and > 0 s, got {self.time_limit}")
        if len(self.plays) < 2 or not self.defences:
            raise ValueError("need at least two offensive plays and one defence")


    def world(self) -> dict | None:
        """The realism's world as JSON for the tasks' params; None for the thesis's (the
        trial's own default)."""
        if self.realism == "thesis":
            return None
        from keepout.realism import load_realism

        return asdict(load_realism(self.realism).world)


def _chunk_key(play: int, defence: int, first: int) -> str:
    return f"p{play}-d{defence}-t{first:06d}"


def pairing_chunk(params: dict, folder: Path, report, inputs: dict) -> dict:
    """Runner task: trials ``first .. first + count - 1`` of one pairing."""
    trial = resolve_trial(params["trial"])
    offence, defence = load_play(params["play_file"]), load_play(params["defence_file"])
    extra = {}
    if "world" in params:
        from keepout.sim.config import WorldConfig

        extra["config"] = WorldConfig.from_dict(params["world"])
    outcomes = []
    for i in range(params["first"], params["first"] + params["count"]):
        rng = np.random.default_rng([params["seed"], params["play"], params["defence"], i])
        outcomes.append(bool(trial(offence, defence, rng, params["time_limit"], **extra)))
        report(len(outcomes))
    return {"play": params["play"], "defence": params["defence"], "first": params["first"],
            "outcomes": outcomes}


def evaluation_tasks(config: EvaluationConfig) -> list[Task]:
    """One task per chunk of every pairing, the first chunk of every pairing before any
    second one (a run stopped part way has every pairing's first chunks)."""
    tasks = []
    world = config.world()
    for first in range(0, config.trials, config.chunk):
        count = min(config.chunk, config.trials - first)
        for p, play_file in enumerate(config.plays):
            for d, defence_file in enumerate(config.defences):
                params = {"kind": "soccer-trial", "play": p, "defence": d, "first": first,
                          "count": count, "seed": config.seed, "trial": config.trial,
                          "time_limit": config.time_limit, "play_file": play_file,
                          "defence_file": defence_file}
                if world is not None:  # the thesis's: left out, so older sweeps resume
                    params["world"] = world
                tasks.append(Task(_chunk_key(p, d, first), pairing_chunk, params, count))
    return tasks


def run_in_process(tasks: Sequence[Task], root: Path) -> dict[str, dict]:
    """The runner's tasks one after the other in this process (no Ray), resuming the same
    way: a task whose ``result.json`` exists is not run again."""
    results = {}
    for task in tasks:
        stored = completed(root, task)
        results[task.key] = stored if stored is not None else execute(
            task.fn, task.key, task.params, str(task_folder(root, task.key)), None, [])
    return results


@dataclass(frozen=True)
class MeasuredTable:
    """Successes and trials of every pairing (plays x defences)."""

    plays: tuple[str, ...]
    defences: tuple[str, ...]
    successes: np.ndarray
    trials: np.ndarray
    source: str

    @property
    def rates(self) -> np.ndarray:
        return self.successes / self.trials

    def intervals(self) -> tuple[np.ndarray, np.ndarray]:
        """95% Wilson intervals of every rate."""
        return wilson(self.successes, self.trials)

    def success_table(self) -> SuccessTable:
        return SuccessTable(self.plays, self.defences, self.rates, self.source)


def gather(results: dict[str, dict], plays: Sequence[str],
           defences: Sequence[str], source: str) -> MeasuredTable:
    """Counts per pairing from the chunks' results (each trial counted once)."""
    successes = np.zeros((len(plays), len(defences)), dtype=int)
    trials = np.zeros_like(successes)
    for result in results.values():
        outcomes = result["outcomes"]
        successes[result["play"], result["defence"]] += sum(outcomes)
        trials[result["play"], result["defence"]] += len(outcomes)
    if np.any(trials == 0):
        raise ValueError("a pairing has no trials")
    return MeasuredTable(tuple(plays), tuple(defences), successes, trials, source)


def wilson(successes: np.ndarray, trials: np.ndarray,
           level: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
    """The Wilson score interval of a binomial proportion (sound near 0 and 1)."""
    k, n = np.asarray(successes, dtype=float), np.asarray(trials, dtype=float)
    z = stats.norm.ppf(0.5 + level / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def thesis_counts(table: SuccessTable = THESIS_TABLE_7_8,
                  trials: int = THESIS_TRIALS) -> MeasuredTable:
    """Table 7.8 as counts: its percentages times its 750 trials (not whole numbers: the
    thesis prints rounded percentages; intervals and tests take them as they are)."""
    n = np.full(table.rates.shape, trials)
    return MeasuredTable(table.plays, table.defences, table.rates * trials, n, table.source)


def greater_p_value(k1: float, n1: float, k2: float, n2: float) -> float:
    """One-sided two-proportion z-test of rate 1 > rate 2 (pooled variance)."""
    pooled = (k1 + k2) / (n1 + n2)
    se = math.sqrt(pooled * (1 - pooled) * (1 / n1 + 1 / n2))
    if se == 0:
        return 1.0
    return float(stats.norm.sf((k1 / n1 - k2 / n2) / se))


@dataclass(frozen=True)
class BestResponse:
    """A play's best case: the mix of defences (probabilities) under which it beats the
    next best play by the largest margin (success rate; >= 0: a best response)."""

    play: str
    mix: tuple[float, ...]
    margin: float


def best_response_mix(rates: np.ndarray, play: int) -> tuple[np.ndarray, float]:
    """Maximise t subject to (rates[play] - rates[other]) . q >= t for every other play,
    q a distribution over the defences. Returns (q, t)."""
    rates = np.asarray(rates, dtype=float)
    k, m = rates.shape
    others = [i for i in range(k) if i != play]
    a_ub = np.hstack([-(rates[play] - rates[others]), np.ones((len(others), 1))])
    a_eq = np.hstack([np.ones((1, m)), np.zeros((1, 1))])
    result = optimize.linprog(np.r_[np.zeros(m), -1.0], A_ub=a_ub, b_ub=np.zeros(len(others)),
                              A_eq=a_eq, b_eq=[1.0], bounds=[(0, 1)] * m + [(None, None)],
                              method="highs")
    if not result.success:  # pragma: no cover - the programme is always feasible
        raise RuntimeError(f"best-response programme failed: {result.message}")
    mix = np.clip(result.x[:m], 0.0, None)  # the solver's -1e-17s
    return mix / mix.sum(), float(result.x[m])


@dataclass(frozen=True)
class ClaimCheck:
    """The thesis's two claims on one table.

    Attributes:
        best_by_defence: defence -> the play with the highest rate against it.
        no_single_best: no play has the highest rate against every defence.
        no_single_best_significant: for every play some defence has another play
            significantly better (one-sided two-proportion z-test, 5%); None without counts.
        responses: each play's best-response mix and margin.
        every_play_a_best_response: every margin >= 0.
        bootstrap_support: play -> the fraction of parametric bootstrap resamples of the
            table in which it is still a best response to some mix (None without counts).
    """

    best_by_defence: dict[str, str]
    no_single_best: bool
    no_single_best_significant: bool | None
    responses: tuple[BestResponse, ...]
    every_play_a_best_response: bool
    bootstrap_support: dict[str, float] | None


def check_claims(table: SuccessTable | MeasuredTable, *, bootstrap: int = 0,
                 seed: int = 0, level: float = 0.05) -> ClaimCheck:
    """The claims of §7.3.2 on ``table`` (rates, or counts for the significance parts)."""
    rates = np.asarray(table.rates, dtype=float)
    plays, defences = table.plays, table.defences
    best = rates.argmax(axis=0)
    best_by_defence = {d: plays[int(best[j])] for j, d in enumerate(defences)}
    no_single_best = len(set(best.tolist())) > 1
    significant = None
    support = None
    if isinstance(table, MeasuredTable):
        k, n = table.successes, table.trials

        def beaten(p: int) -> bool:
            return any(greater_p_value(k[o, j], n[o, j], k[p, j], n[p, j]) < level
                       for j in range(len(defences)) for o in range(len(plays)) if o != p)

        significant = all(beaten(p) for p in range(len(plays)))
        if bootstrap > 0:
            rng = np.random.default_rng(seed)
            draws = rng.binomial(n, rates, size=(bootstrap, *rates.shape)) / n
            support = {plays[p]: float(np.mean([best_response_mix(r, p)[1] >= 0
                                                for r in draws]))
                       for p in range(len(plays))}
    responses = tuple(BestResponse(plays[p], tuple(float(q) for q in mix), margin)
                      for p in range(len(plays))
                      for mix, margin in [best_response_mix(rates, p)])
    return ClaimCheck(best_by_defence, no_single_best, significant, responses,
                      all(r.margin >= -1e-12 for r in responses), support)


def comparison_rows(measured: MeasuredTable,
                    thesis: MeasuredTable | None = None) -> list[dict]:
    """One row per pairing: our count, rate and interval, the thesis's rate and interval,
    and whether the thesis's rate lies inside our interval."""
    thesis = thesis or thesis_counts()
    low, high = measured.intervals()
    t_low, t_high = thesis.intervals()
    rows = []
    for p, play in enumerate(measured.plays):
        for d, defence in enumerate(measured.defences):
            row = {"play": play, "defence": defence,
                   "successes": int(measured.successes[p, d]),
                   "trials": int(measured.trials[p, d]), "rate": float(measured.rates[p, d]),
                   "low": float(low[p, d]), "high": float(high[p, d])}
            if play in thesis.plays and defence in thesis.defences:
                tp, td = thesis.plays.index(play), thesis.defences.index(defence)
                rate = float(thesis.rates[tp, td])
                row.update(thesis_rate=rate, thesis_low=float(t_low[tp, td]),
                           thesis_high=float(t_high[tp, td]),
                           thesis_inside=bool(low[p, d] <= rate <= high[p, d]))
            rows.append(row)
    return rows


def render_table(measured: MeasuredTable, thesis: MeasuredTable | None = None) -> str:
    """Our table beside Table 7.8: rate [95% interval] per cell, the thesis's below."""
    rows = comparison_rows(measured, thesis)
    by = {(r["play"], r["defence"]): r for r in rows}
    header = "| play | " + " | ".join(measured.defences) + " |"
    lines = [header, "|" + "---|" * (len(measured.defences) + 1)]
    for play in measured.plays:
        cells = []
        for defence in measured.defences:
            r = by[(play, defence)]
            text = f"{100 * r['rate']:.1f}% [{100 * r['low']:.1f}, {100 * r['high']:.1f}]"
            if "thesis_rate" in r:
                text += f" (thesis {100 * r['thesis_rate']:.1f}%" + \
                    ("" if r["thesis_inside"] else ", outside") + ")"
            cells.append(text)
        lines.append(f"| {play} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def render_claims(check: ClaimCheck, defences: Sequence[str]) -> str:
    """The claims' verdicts, one a line."""
    lines = ["best play by defence: " + ", ".join(f"{d}: {p}"
                                                 for d, p in check.best_by_defence.items())]
    verdict = "holds" if check.no_single_best else "does not hold"
    if check.no_single_best_significant is not None:
        verdict += (" (significant: every play is beaten somewhere at 5%)"
                    if check.no_single_best_significant else
                    " (not significant: some play is beaten nowhere at 5%)")
    lines.append(f"claim 'no play is best against every defence': {verdict}")
    lines.append("claim 'each play is the best response to some mix': "
                 + ("holds" if check.every_play_a_best_response else "does not hold"))
    for r in check.responses:
        mix = ", ".join(f"{d} {q:.2f}" for d, q in zip(defences, r.mix, strict=True))
        support = ("" if check.bootstrap_support is None else
                   f"; a best response in {100 * check.bootstrap_support[r.play]:.1f}% of "
                   f"bootstrap tables")
        lines.append(f"  {r.play}: margin {100 * r.margin:+.2f} points at mix ({mix}){support}")
    return "\n".join(lines)


def write_outputs(measured: MeasuredTable, folder: Path, config: EvaluationConfig,
                  check: ClaimCheck) -> dict[str, Path]:
    """``table.csv`` (``play,<defence>...``, what ``adapt --table`` reads),
    ``pairings.csv`` (counts, intervals, the thesis's), ``report.md`` and ``table.json``
    (the pairings and both tables' claims, machine-readable), all atomic."""
    from keepout.atomic import write_json_atomic, write_text_atomic

    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["play", *measured.defences])
    for p, play in enumerate(measured.plays):
        writer.writerow([play, *(f"{rate:.6f}" for rate in measured.rates[p])])
    paths = {"table": write_text_atomic(folder / "table.csv", out.getvalue())}
    rows = comparison_rows(measured)
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n",
                            extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    paths["pairings"] = write_text_atomic(folder / "pairings.csv", out.getvalue())
    report = (f"# Play evaluation (§7.3.2, Table 7.8)\n\n"
              f"Trial function: `{config.trial}`"
              + (" -- a stand-in that resamples Table 7.8: NOT a measurement."
                 if config.trial == STAND_IN_TRIAL else "")
              + f"\n\n{config.trials} trials per pairing, seed {config.seed}, success = a goal "
                f"within {config.time_limit:g} s, realism {config.realism}; 95% Wilson "
                f"intervals.\n\n"
              + render_table(measured) + "\n\n" + render_claims(check, measured.defences)
              + "\n")
    paths["report"] = write_text_atomic(folder / "report.md", report)
    thesis_check = check_claims(thesis_counts(), bootstrap=200 if check.bootstrap_support
                                else 0, seed=config.seed)
    paths["json"] = write_json_atomic(folder / "table.json", {
        "format": "keepout.soccer-play-evaluation", "trial": config.trial,
        "trials": config.trials, "seed": config.seed, "time_limit": config.time_limit,
        "plays": list(measured.plays), "defences": list(measured.defences),
        "pairings": rows, "claims": asdict(check), "thesis_claims": asdict(thesis_check)})
    paths["config"] = write_json_atomic(folder / "config.json", {
        **asdict(config), "plays": list(config.plays), "defences": list(config.defences)})
    return paths


def run_evaluation(config: EvaluationConfig, out: Path, options: RayOptions | None = None, *,
                   in_process: bool = False, show_progress: bool = True,
                   bootstrap: int = 200) -> tuple[MeasuredTable, ClaimCheck, dict[str, Path]]:
    """Run (or resume) every pairing under ``out`` and write the table, the comparison with
    Table 7.8 and the claims."""
    resolve_trial(config.trial)          # a missing trial function fails before any task
    plays = tuple(load_play(path) for path in config.plays)
    defences = tuple(load_play(path) for path in config.defences)
    tasks = evaluation_tasks(config)
    results = (run_in_process(tasks, out) if in_process else
               run_sweep(tasks, out, options, description="soccer plays",
                         show_progress=show_progress))
    measured = gather(results, [p.name for p in plays], [d.name for d in defences],
                      f"{out / 'table.csv'}")
    check = check_claims(measured, bootstrap=bootstrap, seed=config.seed)
    return measured, check, write_outputs(measured, out, config, check)
