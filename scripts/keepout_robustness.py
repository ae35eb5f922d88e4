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
"""The options a results file is tied to (``--runs`` is not: a file can be extended)."""

Values = dict[str, dict[str, float]]
"""One (run, variant): side -> challenger kind -> the attacker's value."""


def grawolf_value(policy: Path, side: str, trials: int, eval_trials: int, seed: int,
                  folder: Path) -> float:
    """The value of ``policy`` playing ``side`` against a GraWoLF challenger trained
    ``trials`` trials against it (the thesis's challenger)."""
    from keepout.task.evaluate import evaluate
    from keepout.task.players import make_player
    from keepout.task.training import Run, TrainConfig
    from keepout.task.trial import KeepoutMatch

    other = SIDES[1 - SIDES.index(side)]
    players = {side: str(policy), other: "challenger"}
    train = TrainConfig(attacker=players["attacker"], defender=players["defender"],
                        trials=trials, seed=seed, checkpoint_every=trials)
    with Run(train, folder) as run:
        challenger = run.train().policies[other]
        config = run.config.keepout
        match = KeepoutMatch(config, run.config.world_config())
    pair = {side: make_player(str(policy), side, config),
            other: make_player(str(challenger), other, config)}
    return evaluate(match, pair, eval_trials, seed + 1).value.mean


def measure(run: int, name: str, sizes: dict[str, int], folder: Path) -> Values:
    """Train ``name`` in self-play (seed ``run``), then challenge each side by each kind."""
    from keepout.learning import deep
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(attacker=name, defender=name, trials=sizes["train_trials"],
                              seed=run, checkpoint_every=sizes["train_trials"]),
                  folder / "selfplay").train()
    out: Values = {}
    for side in SIDES:
        policy = summary.policies[side].resolve()
        out[side] = {
            "grawolf": grawolf_value(policy, side, sizes["challenger_trials"],
                                     sizes["eval_trials"], 1000 + run,
                                     folder / f"grawolf-{side}"),
            "deep": float(deep.keepout_challenger(
                str(policy), side, sizes["deep_steps"], sizes["eval_trials"],
                1000 + run).returns.mean())}
    return out


def worst(side: str, got: dict[str, float]) -> tuple[str, float]:
    """The challenger that found ``side``'s worst case and its value (an attacker's worst
    case is the lowest value, a defender's the highest; a tie goes to the first kind)."""
    pick = min if side == "attacker" else max
    kind = pick(KINDS, key=lambda k: got[k])
    return kind, got[kind]


class Results:
    """The results file: the sizes and ``values[run][variant]``, saved atomically."""

    def __init__(self, path: Path | None, sizes: dict[str, int]) -> None:
        self.path, self.sizes = path, dict(sizes)
        self.values: dict[int, dict[str, Values]] = {}
        self.seconds: dict[int, dict[str, float]] = {}

    @classmethod
    def load(cls, path: Path) -> Results:
        """Read ``path``; a file that is not a results file is a one-line error."""
        try:
            data = json.loads(path.read_text())
            out = cls(path, {key: int(data["sizes"][key]) for key in SIZES})
            for run, by in data["values"].items():
                for name, values in by.items():
                    if name not in VARIANTS:
                        raise ValueError(f"unknown variant {name!r}")
                    out.values.setdefault(int(run), {})[name] = {
                        side: {kind: float(values[side][kind]) for kind in KINDS}
                        for side in SIDES}
            for run, by in data.get("seconds", {}).items():
                out.seconds[int(run)] = {name: float(s) for name, s in by.items()}
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
            raise SystemExit(f"keepout_robustness: {path} is not a readable results file "
                             f"({type(error).__name__}: {error})") from None
        return out

    @classmethod
    def open(cls, path: Path | None, sizes: dict[str, int]) -> Results:
        """The results at ``path`` if it exists (refused if its sizes differ), else empty."""
        if path is None or not path.exists():
            return cls(path, sizes)
        out = cls.load(path)
        differ = [f"--{key.replace('_', '-')} {out.sizes[key]} there, {sizes[key]} here"
                  for key in SIZES if out.sizes[key] != sizes[key]]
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
        results = Results.load(args.out)
        report(results)
        return results
    results = Results.open(args.out, {key: getattr(args, key) for key in SIZES})
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(args.first_run, args.runs):
            for name in VARIANTS:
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
    return results


def report(results: Results) -> None:
    """The table over the complete runs, each run's values and who found each worst case."""
    runs = results.complete_runs()
    s = results.sizes
    print(f"\nkeepout: the attacker's expected discounted reward against each challenger, "
          f"{len(runs)} runs ({', '.join(map(str, runs))}), self-play {s['train_trials']} "
          f"trials, GraWoLF challenger {s['challenger_trials']} trials, PPO "
          f"{s['deep_steps']} decisions, {s['eval_trials']} evaluation trials; 95% intervals "
          f"over runs; p: one-sided Welch tests of WoLF more robust (attacker higher, "
          f"defender lower)")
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


if __name__ == "__main__":
    main()
