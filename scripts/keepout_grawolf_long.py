"""Keepout's GraWoLF challenger trained long: the values that
``scripts/keepout_challenger_convergence.py`` printed for Figure 6.8's policies, read back
from its logs, as (1) each policy's value by training size, (2) the mean move between
consecutive sizes over the policies measured at both (a converged challenger no longer
moves), and (3) Figure 6.8's table with the GraWoLF challenger at ``--trials``, beside the
sweep's PPO challenger (``scripts/keepout_robustness.py``'s results files).

A (policy, side, size) printed in two logs must agree to the last digit (every challenger
is seeded by its run alone), else the logs are refused.

    PYTHONPATH=. python scripts/keepout_grawolf_long.py --trials 48000
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from scipy import stats

sys.path.insert(0, str(Path(__file__).resolve().parent))
from keepout_robustness import SIDES, VARIANTS, Results, merge  # noqa: E402

from keepout.experiments.stats import sample  # noqa: E402

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results" / "figure_6_8"
HEADER = re.compile(r"^(\w+) self-play (\d+) trials, seed (\d+)"
                    r"(?:, evaluation (\d+) trials)?", re.M)
VALUE = re.compile(r"^(attacker|defender): GraWoLF challenger (\d+) trials: ([+-]?[\d.]+)",
                   re.M)

Policy = tuple[str, int, str]
"""(variant, run, frozen side)."""


def read_logs(paths: Sequence[Path], train_trials: int, eval_trials: int
              ) -> dict[Policy, dict[int, float]]:
    """Every GraWoLF value in the logs, by policy and size. A log of other self-play or
    evaluation sizes than the sweep's (a log that does not print its evaluation size is
    taken as the sweep's), or a disagreement between logs, is refused."""
    values: dict[Policy, dict[int, float]] = {}
    for path in paths:
        text = path.read_text()
        headers = set(HEADER.findall(text))
        if not headers:
            raise SystemExit(f"keepout_grawolf_long: {path} has no self-play line; is it a "
                             f"log of keepout_challenger_convergence.py?")
        if len(headers) > 1:
            raise SystemExit(f"keepout_grawolf_long: {path} holds more than one self-play "
                             f"run ({len(headers)}); give one log per run")
        variant, trials, run, evaluation = headers.pop()
        evaluation = int(evaluation or eval_trials)
        if (int(trials), evaluation) != (train_trials, eval_trials):
            raise SystemExit(f"keepout_grawolf_long: {path} has self-play {trials} trials "
                             f"and evaluation {evaluation}, the sweep {train_trials} and "
                             f"{eval_trials}")
        for side, size, value in VALUE.findall(text):
            at = values.setdefault((variant, int(run), side), {})
            if int(size) in at and at[int(size)] != float(value):
                raise SystemExit(f"keepout_grawolf_long: {path}: {variant} run {run} "
                                 f"{side} at {size} trials is {value}, another log has "
                                 f"{at[int(size)]:+.4f}")
            at[int(size)] = float(value)
    if not values:
        raise SystemExit("keepout_grawolf_long: no GraWoLF values in the logs given")
    return values


def check_against(values: dict[Policy, dict[int, float]], sweep: Results) -> int:
    """The sizes the sweep measured too must agree with the logs (the same seeds); returns
    how many were compared."""
    compared = 0
    for (variant, run, side), at in values.items():
        swept = sweep.values.get(run, {}).get(variant, {}).get(side, {})
        for size, value in swept.get("at", {}).get("grawolf", {}).items():
            if int(size) in at:
                if round(value, 4) != at[int(size)]:
                    raise SystemExit(f"keepout_grawolf_long: {variant} run {run} {side} at "
                                     f"{size} trials is {at[int(size)]:+.4f} in the logs, "
                                     f"{value:+.4f} in the sweep")
                compared += 1
    return compared


def stronger(side: str, move: float) -> float:
    """A move's sign turned so that positive is a stronger challenger (an attacker's
    value down, a defender's up)."""
    return -move if side == "attacker" else move


def by_size(values: dict[Policy, dict[int, float]]) -> None:
    print("each policy's value (the attacker's expected discounted reward) by the "
          "challenger's training trials:")
    for (variant, run, side), at in sorted(values.items(), key=lambda kv: (kv[0][2], kv[0])):
        cells = ", ".join(f"{v:.3f} ({n:,})" for n, v in sorted(at.items()))
        print(f"  {side} {variant} run {run}: {cells}")


def moves(values: dict[Policy, dict[int, float]], ladder: list[int]) -> None:
    print("\nthe value's mean move from the previous size, 95% interval over the policies "
          "measured at both, two-sided p of no move, the largest single move toward a "
          "stronger challenger (an attacker's value down, a defender's up) and the largest "
          "either way (a 200-trial evaluation's standard error is at most 0.5 / sqrt(200) = "
          "0.035):")
    print("| frozen side | from → to | policies | mean move | p | largest gain | largest "
          "move either way |")
    print("|---|---|---|---|---|---|---|")
    for side in SIDES:
        for a, b in zip(ladder, ladder[1:], strict=False):
            d = [at[b] - at[a] for (_, _, s), at in values.items()
                 if s == side and a in at and b in at]
            if not d:
                continue
            x = sample(d, "policies")
            spread, p = "", "—"
            if len(d) > 1:
                spread, p = f" ± {x.half_width:.3f}", f"{stats.ttest_1samp(d, 0).pvalue:.2f}"
            gain = max(stronger(side, m) for m in d)
            print(f"| {side} | {a:,} → {b:,} | {len(d)} | {x.mean:+.3f}{spread} | {p} | "
                  f"{gain:+.3f} | {max(map(abs, d)):.3f} |")


def figure(values: dict[Policy, dict[int, float]], sweep: Results, trials: int) -> None:
    """Figure 6.8 with GraWoLF at ``trials``: the runs at which every variant and side has
    that size, beside the sweep's PPO values for the same runs."""
    runs = [r for r in sweep.complete_runs()
            if all(trials in values.get((v, r, s), {}) for v in VARIANTS for s in SIDES)]
    print(f"\nFigure 6.8 with the GraWoLF challenger at {trials:,} trials and the sweep's PPO "
          f"({sweep.sizes['deep_steps']:,} decisions), {len(runs)} runs "
          f"({', '.join(map(str, runs))}); 95% intervals over runs; p: one-sided Welch "
          f"tests of WoLF more robust (attacker higher, defender lower)")
    if len(runs) < 2:
        print(f"(only {len(runs)} run with every policy at {trials:,} trials: no table)")
        return
    print("| side | challenger | " + " | ".join(VARIANTS)
          + " | WoLF more robust than Fast (p) | than Slow (p) |")
    print("|---" * (len(VARIANTS) + 4) + "|")
    found = {side: {"grawolf": 0, "deep": 0} for side in SIDES}
    for side in SIDES:
        pick = min if side == "attacker" else max
        table: dict[str, dict[str, list[float]]] = {"grawolf": {}, "deep": {}, "worst": {}}
        for name in VARIANTS:
            for r in runs:
                got = {"grawolf": values[(name, r, side)][trials],
                       "deep": sweep.values[r][name][side]["deep"]}
                kind = pick(got, key=got.get)
                found[side][kind] += 1
                for k, v in (*got.items(), ("worst", got[kind])):
                    table[k].setdefault(name, []).append(v)
        better = "greater" if side == "attacker" else "less"
        for kind, by in table.items():
            cells = [f"{x.mean:.3f} ± {x.half_width:.3f}" for x in map(sample, by.values())]
            tests = [stats.ttest_ind(by["wolf"], by[o], equal_var=False, alternative=better)
                     for o in ("fast", "slow")]
            label = {"grawolf": f"GraWoLF {trials:,}", "deep": "deep (PPO)",
                     "worst": "worst of the two"}[kind]
            print(f"| {side} | {label} | " + " | ".join(cells) + " | "
                  + " | ".join(f"{t.pvalue:.3f}" for t in tests) + " |")
    for side in SIDES:
        print(f"{side}: worst case found by " + ", ".join(f"{k} {n}" for k, n in
                                                         found[side].items()))


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--logs", type=Path, nargs="+",
                        default=sorted((RESULTS / "grawolf_long").glob("*.log")))
    parser.add_argument("--sweep", type=Path, nargs="+",
                        default=sorted(RESULTS.glob("[A-Z].json")),
                        help="the Figure 6.8 sweep's results files (merged)")
    parser.add_argument("--trials", type=int, default=48000,
                        help="the GraWoLF size of the Figure 6.8 table")
    parser.add_argument("--ladder", type=int, nargs="+",
                        default=[12000, 24000, 48000, 96000, 192000])
    args = parser.parse_args(argv)
    for path in (*args.logs, *args.sweep):
        if not path.is_file():
            raise SystemExit(f"keepout_grawolf_long: {path} does not exist")
    if not args.logs or not args.sweep:
        raise SystemExit("keepout_grawolf_long: give at least one log and one sweep file")
    sweep = merge(Results.load(args.sweep[0]), args.sweep[1:])
    values = read_logs(args.logs, sweep.sizes["train_trials"], sweep.sizes["eval_trials"])
    compared = check_against(values, sweep)
    print(f"{len(args.logs)} logs, {len(values)} (policy, side) pairs; {compared} values the "
          f"sweep measured too agree with it to the printed digit")
    by_size(values)
    moves(values, sorted(set(args.ladder)))
    figure(values, sweep, args.trials)


if __name__ == "__main__":
    main()
