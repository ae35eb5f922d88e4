"""Figure 6.8 re-measured with a second challenger: keepout's WoLF, Fast and Slow policies
against the thesis's challenger (GraWoLF at delta_l) and the deep one (PPO through
``keepout/Attacker-v0`` / ``Defender-v0``), side by side with 95% intervals over runs.

Run r of each variant trains ``--train-trials`` in self-play (seed r); both sides are frozen
and each is challenged by both kinds (``--challenger-trials`` GraWoLF trials,
``--deep-steps`` PPO decisions), every pair evaluated over ``--eval-trials`` trials. The
value is the attacker's expected discounted reward: the attacker's worst case is the lowest
value a challenger holds it to, the defender's the highest.

With ``--out FILE.json`` every finished (run, variant) is saved there at once (atomically),
with the sizes; started again on the same file the script skips what is done, so a killed
sweep resumes and ``--runs`` can be raised later (each (run, variant) depends only on its
run's seeds, so the values are those of one uninterrupted sweep). ``--report-only`` prints
the table of the file's complete runs.

    python scripts/keepout_robustness.py --runs 2 --train-trials 100 --challenger-trials 100 \\
        --deep-steps 4096 --eval-trials 50 --out first.json    # a first reading (minutes)
    python scripts/keepout_robustness.py --runs 10  # the thesis's sizes (4,000 trials; days)
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from scipy import stats

from keepout.atomic import write_json_atomic
from keepout.experiments.stats import sample
from keepout.learning.challengers import DEEP_STEPS

VARIANTS = ("wolf", "fast", "slow")
SIDES = ("attacker", "defender")
KINDS = ("grawolf", "deep")
SIZES = ("train_trials", "challenger_trials", "deep_steps", "eval_trials")
CHECKPOINTS = ("challenger_checkpoints", "deep_checkpoints")
"""The options a results file is tied to (``--runs`` is not: a file can be extended); a
file written before checkpoints existed has none."""
KIND_OF = {"challenger_checkpoints": "grawolf", "deep_checkpoints": "deep"}

Values = dict[str, dict]
"""One (run, variant): side -> challenger kind -> the attacker's value at the full size,
and side -> ``"at"`` -> kind -> ``{str(size): value}`` at each checkpoint and the full
size (one training each, evaluated on the way)."""


def grawolf_value(policy: Path, side: str, trials: int, eval_trials: int, seed: int,
                  folder: Path) -> float:
    """The value of ``policy`` playing ``side`` against a GraWoLF challenger trained
    ``trials`` trials against it (the thesis's challenger)."""
    return grawolf_values(policy, side, [trials], eval_trials, seed, folder)[trials]


GRAWOLF_CHECKPOINT_EVERY = 4000
"""A GraWoLF challenger's checkpoint interval (under a minute of training here): a killed
challenger resumed from ``folder`` loses at most this many trials."""


def grawolf_values(policy: Path, side: str, trials: Sequence[int], eval_trials: int,
                   seed: int, folder: Path) -> dict[int, float]:
    """:func:`grawolf_value` after each count in ``trials`` of one challenger's training
    (resumed from its checkpoint at each count, which ends as an uninterrupted run). A run
    already in ``folder`` is resumed, so a killed or finished challenger trains on from its
    last checkpoint; a count below what it has trained is refused by its :class:`Run`."""
    from keepout.task.evaluate import evaluate
    from keepout.task.players import make_player
    from keepout.task.training import Run, TrainConfig
    from keepout.task.trial import KeepoutMatch

    other = SIDES[1 - SIDES.index(side)]
    players = {side: str(policy), other: "challenger"}
    sizes = sorted(set(int(n) for n in trials))
    values = {}
    existing = (folder / "config.json").is_file()
    for k, n in enumerate(sizes):
        train = TrainConfig(attacker=players["attacker"], defender=players["defender"],
                            trials=n, seed=seed, checkpoint_every=GRAWOLF_CHECKPOINT_EVERY)
        with Run(train, folder, resume=existing or k > 0) as run:
            challenger = run.train().policies[other]
            config = run.config.keepout
            match = KeepoutMatch(config, run.config.world_config())
        pair = {side: make_player(str(policy), side, config),
                other: make_player(str(challenger), other, config)}
        values[n] = evaluate(match, pair, eval_trials, seed + 1).value.mean
    return values


def measure(run: int, name: str, sizes: dict, folder: Path) -> Values:
    """Train ``name`` in self-play (seed ``run``), then challenge each side by each kind,
    each challenger evaluated at its checkpoints too."""
    from keepout.learning import deep
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(attacker=name, defender=name, trials=sizes["train_trials"],
                              seed=run, checkpoint_every=sizes["train_trials"]),
                  folder / "selfplay").train()
    out: Values = {}
    for side in SIDES:
        policy = summary.policies[side].resolve()
        grawolf = grawolf_values(
            policy, side, [*sizes["challenger_checkpoints"], sizes["challenger_trials"]],
            sizes["eval_trials"], 1000 + run, folder / f"grawolf-{side}")
        verdicts = deep.keepout_challenger_checkpoints(
            str(policy), side, [*sizes["deep_checkpoints"], sizes["deep_steps"]],
            sizes["eval_trials"], 1000 + run)
        at = {"grawolf": {str(n): float(v) for n, v in grawolf.items()},
              "deep": {str(n): float(v.returns.mean()) for n, v in verdicts.items()}}
        out[side] = {"grawolf": at["grawolf"][str(sizes["challenger_trials"])],
                     "deep": at["deep"][str(sizes["deep_steps"])], "at": at}
    return out


def worst(side: str, got: dict[str, float]) -> tuple[str, float]:
    """The challenger that found ``side``'s worst case and its value (an attacker's worst
    case is the lowest value, a defender's the highest; a tie goes to the first kind)."""
    pick = min if side == "attacker" else max
    kind = pick(KINDS, key=lambda k: got[k])
    return kind, got[kind]


class Results:
    """The results file: the sizes and ``values[run][variant]``, saved atomically."""

    def __init__(self, path: Path | None, sizes: dict) -> None:
        self.path = path
        self.sizes = {**dict.fromkeys(CHECKPOINTS, []), **sizes}
        for key in CHECKPOINTS:
            self.sizes[key] = sorted(int(n) for n in self.sizes[key])
        self.values: dict[int, dict[str, Values]] = {}
        self.seconds: dict[int, dict[str, float]] = {}

    @classmethod
    def load(cls, path: Path) -> Results:
        """Read ``path``; a file that is not a results file is a one-line error."""
        try:
            data = json.loads(path.read_text())
            sizes = {key: int(data["sizes"][key]) for key in SIZES}
            sizes.update({key: [int(n) for n in data["sizes"].get(key, [])]
                          for key in CHECKPOINTS})
            out = cls(path, sizes)
            for run, by in data["values"].items():
                for name, values in by.items():
                    if name not in VARIANTS:
                        raise ValueError(f"unknown variant {name!r}")
                    out.values.setdefault(int(run), {})[name] = {
                        side: _side_values(values[side]) for side in SIDES}
            for run, by in data.get("seconds", {}).items():
                out.seconds[int(run)] = {name: float(s) for name, s in by.items()}
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
            raise SystemExit(f"keepout_robustness: {path} is not a readable results file "
                             f"({type(error).__name__}: {error})") from None
        return out

    @classmethod
    def open(cls, path: Path | None, sizes: dict) -> Results:
        """The results at ``path`` if it exists (refused if its sizes differ), else empty."""
        if path is None or not path.exists():
            return cls(path, sizes)
        out = cls.load(path)
        differ = [f"--{key.replace('_', '-')} {_shown(out.sizes[key])} there, "
                  f"{_shown(sizes[key])} here"
                  for key in (*SIZES, *CHECKPOINTS) if out.sizes[key] != sizes[key]]
        if differ:
            raise SystemExit(f"keepout_robustness: {path} holds other sizes: "
                             + "; ".join(differ))
        return out

    def done(self, run: int, name: str) -> bool:
        return name in self.values.get(run, {})

    def add(self, run: int, name: str, values: Values, seconds: float) -> None:
        self.values.setdefault(run, {})[name] = values
        self.seconds.setdefault(run, {})[name] = seconds
        if self.path is not None:
            write_json_atomic(self.path, {
                "sizes": self.sizes,
                "values": {str(r): by for r, by in sorted(self.values.items())},
                "seconds": {str(r): by for r, by in sorted(self.seconds.items())}})

    def complete_runs(self) -> list[int]:
        """The runs that hold every variant (only these enter the table)."""
        return sorted(r for r, by in self.values.items() if set(by) == set(VARIANTS))


def _side_values(values: dict) -> dict:
    """One side's saved values, checked: a float per kind, and the checkpoints' if any."""
    out: dict = {kind: float(values[kind]) for kind in KINDS}
    if "at" in values:
        out["at"] = {kind: {str(int(n)): float(v) for n, v in values["at"][kind].items()}
                     for kind in KINDS}
    return out


def _shown(size: int | list[int]) -> str:
    return " ".join(map(str, size)) if isinstance(size, list) else str(size)


def merge(results: Results, others: Sequence[Path]) -> Results:
    """``results`` with the runs of ``others`` (files of the same sizes, e.g. a sweep split
    over processes by ``--first-run`` / ``--variants``) added; a clash is an error."""
    for path in others:
        more = Results.load(path)
        differ = [key for key in (*SIZES, *CHECKPOINTS) if more.sizes[key] != results.sizes[key]]
        if differ:
            raise SystemExit(f"keepout_robustness: {path} holds other sizes than "
                             f"{results.path} ({', '.join(differ)})")
        for run, by in more.values.items():
            for name, values in by.items():
                if results.done(run, name) and results.values[run][name] != values:
                    raise SystemExit(f"keepout_robustness: run {run}, {name} differs "
                                     f"between {results.path} and {path}")
                results.values.setdefault(run, {})[name] = values
                results.seconds.setdefault(run, {})[name] = more.seconds.get(run, {}).get(
                    name, float("nan"))
    return results


def check(args: argparse.Namespace) -> None:
    """Bad options are one-line errors, before anything is trained or written."""
    for key in SIZES:
        if getattr(args, key) < 1:
            raise SystemExit(f"keepout_robustness: --{key.replace('_', '-')} must be at "
                             f"least 1, got {getattr(args, key)}")
    if args.first_run < 0:
        raise SystemExit(f"keepout_robustness: --first-run must be at least 0, "
                         f"got {args.first_run}")
    if args.runs <= args.first_run:
        raise SystemExit(f"keepout_robustness: --runs ({args.runs}) must be greater than "
                         f"--first-run ({args.first_run})")
    for key in CHECKPOINTS:
        full = args.challenger_trials if key == "challenger_checkpoints" else args.deep_steps
        bad = [n for n in getattr(args, key) if not 1 <= n < full]
        if bad:
            raise SystemExit(f"keepout_robustness: --{key.replace('_', '-')} must lie "
                             f"between 1 and the full size {full} (exclusive), got {bad}")
    if args.plot is not None and args.plot.suffix.lower() != ".png":
        raise SystemExit(f"keepout_robustness: --plot must name a .png file, got {args.plot}")
    if args.plot is not None and not args.plot.parent.is_dir():
        raise SystemExit(f"keepout_robustness: --plot: folder {args.plot.parent} "
                         f"does not exist")
    if args.merge and not args.report_only:
        raise SystemExit("keepout_robustness: --merge is for --report-only")
    for path in args.merge:
        if not path.is_file():
            raise SystemExit(f"keepout_robustness: --merge: {path} does not exist")
    if args.report_only and args.out is None:
        raise SystemExit("keepout_robustness: --report-only needs --out FILE.json")
    if args.report_only and not args.out.exists():
        raise SystemExit(f"keepout_robustness: --report-only: {args.out} does not exist")
    if args.out is not None and args.out.is_dir():
        raise SystemExit(f"keepout_robustness: --out {args.out} is a folder, not a file")


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--train-trials", type=int, default=4000)
    parser.add_argument("--challenger-trials", type=int, default=4000)
    parser.add_argument("--deep-steps", type=int, default=DEEP_STEPS["keepout"])
    parser.add_argument("--eval-trials", type=int, default=1000)
    parser.add_argument("--challenger-checkpoints", type=int, nargs="*", default=[],
                        help="GraWoLF trial counts, below --challenger-trials, at which "
                             "the challenger is evaluated on the way (convergence)")
    parser.add_argument("--deep-checkpoints", type=int, nargs="*", default=[],
                        help="PPO decision counts, below --deep-steps, likewise")
    parser.add_argument("--variants", nargs="+", choices=VARIANTS, default=list(VARIANTS),
                        help="only these variants (to split a sweep over processes)")
    parser.add_argument("--plot", type=Path, default=None,
                        help="a PNG of each challenger's value against its training, "
                             "by variant (needs checkpoints and two complete runs)")
    parser.add_argument("--merge", type=Path, nargs="+", default=[],
                        help="with --report-only: add the runs of these files")
    parser.add_argument("--first-run", type=int, default=0,
                        help="start at this run (seeds as in a whole --runs run; to go on "
                             "with more runs of an earlier one)")
    parser.add_argument("--out", type=Path, default=None,
                        help="results file (JSON): each finished (run, variant) is saved "
                             "there; an existing file of the same sizes is resumed")
    parser.add_argument("--report-only", action="store_true",
                        help="print the table of --out's complete runs and stop")
    args = parser.parse_args(argv)
    check(args)
    return args


def main(argv: Sequence[str] | None = None) -> Results:
    args = parse(argv)
    if args.report_only:
        results = merge(Results.load(args.out), args.merge)
        report(results)
        plot(results, args.plot)
        return results
    results = Results.open(args.out, {key: getattr(args, key)
                                      for key in (*SIZES, *CHECKPOINTS)})
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(args.first_run, args.runs):
            for name in (v for v in VARIANTS if v in args.variants):
                if results.done(run, name):
                    print(f"run {run}, {name}: in {args.out}, skipped", flush=True)
                    continue
                began = time.time()
                got = measure(run, name, results.sizes, Path(tmp) / f"{name}-{run}")
                results.add(run, name, got, time.time() - began)
                for side in SIDES:
                    kind, value = worst(side, got[side])
                    print(f"run {run}, {name} {side}: GraWoLF {got[side]['grawolf']:+.4f}, "
                          f"deep {got[side]['deep']:+.4f}, worst {value:+.4f} ({kind}) "
                          f"({time.time() - start:.0f} s)", flush=True)
            if len(results.complete_runs()) >= 2:
                report(results)
    plot(results, args.plot)
    return results


def report(results: Results) -> None:
    """The table over the complete runs, each run's values and who found each worst case."""
    runs = results.complete_runs()
    s = results.sizes
    print(f"\nkeepout: the attacker's expected discounted reward against each challenger, "
          f"{len(runs)} runs ({', '.join(map(str, runs))}), self-play {s['train_trials']} "
          f"trials, GraWoLF challenger {s['challenger_trials']} trials, PPO "
          f"{s['deep_steps']} decisions, {s['eval_trials']} evaluation trials"
          + "".join(f", {KIND_OF[key]} checkpoints {_shown(s[key])}" for key in CHECKPOINTS
                    if s[key]) + "; 95% intervals "
          "over runs; p: one-sided Welch tests of WoLF more robust (attacker higher, "
          "defender lower)")
    if len(runs) < 2:
        print(f"(only {len(runs)} complete run: no intervals)", flush=True)
        return
    table: dict[tuple[str, str], dict[str, list[float]]] = {}
    found = {side: dict.fromkeys(KINDS, 0) for side in SIDES}
    for run in runs:
        for name in VARIANTS:
            for side in SIDES:
                got = results.values[run][name][side]
                kind, value = worst(side, got)
                found[side][kind] += 1
                for k in (*KINDS, "worst"):
                    table.setdefault((side, k), {}).setdefault(name, []).append(
                        value if k == "worst" else got[k])
    print("| side | challenger | " + " | ".join(VARIANTS) + " | WoLF more robust than Fast "
          "(p) | than Slow (p) |")
    print("|---" * (len(VARIANTS) + 4) + "|")
    for (side, kind), by in table.items():
        cells = [f"{x.mean:.3f} ± {x.half_width:.3f}" for x in map(sample, by.values())]
        better = "greater" if side == "attacker" else "less"
        tests = [stats.ttest_ind(by["wolf"], by[o], equal_var=False, alternative=better)
                 for o in ("fast", "slow")]
        label = "worst of the two" if kind == "worst" else kind
        print(f"| {side} | {label} | " + " | ".join(cells) + " | "
              + " | ".join(f"{t.pvalue:.3f}" for t in tests) + " |")
    checkpoints(results, runs)
    print("\nper run (GraWoLF / deep):")
    for side in SIDES:
        for name in VARIANTS:
            cells = [f"{results.values[r][name][side]['grawolf']:.3f} / "
                     f"{results.values[r][name][side]['deep']:.3f}" for r in runs]
            print(f"  {side} {name}: " + ", ".join(cells))
    for side in SIDES:
        counts = ", ".join(f"{kind} {n}" for kind, n in found[side].items())
        by = table[(side, "worst")]
        pick = max if side == "attacker" else min
        best = pick(VARIANTS, key=lambda name: np.mean(by[name]))
        print(f"{side}: worst case found by {counts}; most robust (best mean worst case): "
              f"{best}")
    seconds = [t for r in runs for t in results.seconds.get(r, {}).values()]
    if seconds:
        print(f"time per (run, variant): {np.mean(seconds):.0f} s on average "
              f"({min(seconds):.0f}-{max(seconds):.0f} s)", flush=True)


def plot(results: Results, path: Path | None) -> None:
    """Each side's value against each challenger's training size, a line per variant
    (means and 95% bands over the complete runs): a flat end is a converged challenger."""
    runs = results.complete_runs()
    if path is None:
        return
    at = [results.values[r][n][side].get("at") for r in runs for n in VARIANTS
          for side in SIDES]
    if len(runs) < 2 or not all(at):
        print(f"(no plot: it needs checkpoints and 2 complete runs; {path} not written)")
        return
    from keepout.experiments.plots import LABEL, Curves, curve_figure

    panels = []
    for side in SIDES:
        for kind, unit in (("grawolf", "GraWoLF trials (thousands)"),
                           ("deep", "PPO decisions (thousands)")):
            lines = {}
            for name in VARIANTS:
                sizes = sorted(int(n) for n in results.values[runs[0]][name][side]["at"][kind])
                got = [sample([results.values[r][name][side]["at"][kind][str(n)]
                               for r in runs]) for n in sizes]
                lines[LABEL[name]] = ([n / 1000 for n in sizes], [g.mean for g in got],
                                      [g.half_width for g in got])
            panels.append(Curves(f"frozen {side}, {kind} challenger", lines, unit,
                                 "attacker's discounted reward", bounds=(0.0, 1.0)))
    curve_figure(path, panels, f"keepout: challengers by training, {len(runs)} runs "
                 f"(attacker: lower is stronger; defender: higher)")
    print(f"plot: {path}")


def checkpoints(results: Results, runs: list[int]) -> None:
    """Each challenger at each checkpoint: the table's columns, and how far the value moved
    since the previous size over every (run, variant) policy (95% interval, paired), which
    is how one tells a challenger has converged (the change no longer differs from 0)."""
    at = [results.values[r][n][side].get("at") for r in runs for n in VARIANTS
          for side in SIDES]
    if not all(at):
        return
    print("\neach challenger at each size (one training, evaluated on the way); change: "
          "the mean move from the previous size over the runs' policies, 95% interval "
          "(stronger: an attacker's value down, a defender's up)")
    print("| side | challenger | size | " + " | ".join(VARIANTS)
          + " | WoLF more robust than Fast (p) | than Slow (p) | change |")
    print("|---" * (len(VARIANTS) + 6) + "|")
    for side in SIDES:
        for kind in KINDS:
            sizes = sorted(int(n) for n in results.values[runs[0]]["wolf"][side]["at"][kind])
            previous: list[float] | None = None
            for n in sizes:
                by = {name: [results.values[r][name][side]["at"][kind][str(n)] for r in runs]
                      for name in VARIANTS}
                cells = [f"{x.mean:.3f} ± {x.half_width:.3f}" for x in map(sample, by.values())]
                better = "greater" if side == "attacker" else "less"
                tests = [stats.ttest_ind(by["wolf"], by[o], equal_var=False,
                                         alternative=better).pvalue for o in ("fast", "slow")]
                flat = [v for name in VARIANTS for v in by[name]]
                change = ""
                if previous is not None:
                    moved = sample(np.subtract(flat, previous))
                    change = f"{moved.mean:+.3f} ± {moved.half_width:.3f}"
                print(f"| {side} | {kind} | {n} | " + " | ".join(cells) + " | "
                      + " | ".join(f"{t:.3f}" for t in tests) + f" | {change} |")
                previous = flat


if __name__ == "__main__":
    main()
