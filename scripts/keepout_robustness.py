"""Figure 6.8 re-measured with a second challenger: keepout's WoLF, Fast and Slow policies
against the thesis's challenger (GraWoLF at delta_l) and the deep one (PPO through
``keepout/Attacker-v0`` / ``Defender-v0``), side by side with 95% intervals over runs.

Run r of each variant trains ``--train-trials`` in self-play (seed r); both sides are frozen
and each is challenged by both kinds (``--challenger-trials`` GraWoLF trials,
``--deep-steps`` PPO decisions), every pair evaluated over ``--eval-trials`` trials. The
value is the attacker's expected discounted reward: the attacker's worst case is the lowest
value a challenger holds it to, the defender's the highest.

    python scripts/keepout_robustness.py --runs 2 --train-trials 100 --challenger-trials 100 \\
        --deep-steps 4096 --eval-trials 50          # a first reading (minutes)
    python scripts/keepout_robustness.py --runs 10  # the thesis's sizes (4,000 trials; days)
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy import stats

from keepout.experiments.stats import sample
from keepout.learning import deep
from keepout.learning.challengers import DEEP_STEPS
from keepout.task.evaluate import evaluate
from keepout.task.players import make_player
from keepout.task.training import Run, TrainConfig
from keepout.task.trial import KeepoutMatch

VARIANTS = ("wolf", "fast", "slow")
SIDES = ("attacker", "defender")


def grawolf_value(policy: Path, side: str, trials: int, eval_trials: int, seed: int,
                  folder: Path) -> float:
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--train-trials", type=int, default=4000)
    parser.add_argument("--challenger-trials", type=int, default=4000)
    parser.add_argument("--deep-steps", type=int, default=DEEP_STEPS["keepout"])
    parser.add_argument("--eval-trials", type=int, default=1000)
    parser.add_argument("--first-run", type=int, default=0,
                        help="start at this run (seeds as in a whole --runs run; to go on "
                             "with more runs of an earlier one)")
    args = parser.parse_args()
    values: dict[tuple[str, str], dict[str, list[float]]] = {}
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(args.first_run, args.runs):
            for name in VARIANTS:
                folder = Path(tmp) / f"{name}-{run}"
                summary = Run(TrainConfig(attacker=name, defender=name,
                                          trials=args.train_trials, seed=run,
                                          checkpoint_every=args.train_trials),
                              folder / "selfplay").train()
                for side in SIDES:
                    policy = summary.policies[side].resolve()
                    got = {"grawolf": grawolf_value(policy, side, args.challenger_trials,
                                                    args.eval_trials, 1000 + run,
                                                    folder / f"grawolf-{side}"),
                           "deep": float(deep.keepout_challenger(
                               str(policy), side, args.deep_steps, args.eval_trials,
                               1000 + run).returns.mean())}
                    worse = max if side == "defender" else min
                    got["worst"] = worse(got.values())
                    for kind, v in got.items():
                        values.setdefault((side, kind), {}).setdefault(name, []).append(v)
                        print(f"run {run}, {name} {side}, {kind}: {v:+.4f} "
                              f"({time.time() - start:.0f} s)", flush=True)
            if run >= args.first_run + 1:
                report(values, run + 1 - args.first_run, args)


def report(values, runs: int, args) -> None:
    print(f"\nkeepout: the attacker's expected discounted reward against each challenger, "
          f"{runs} runs, self-play {args.train_trials} trials, GraWoLF challenger "
          f"{args.challenger_trials} trials, PPO {args.deep_steps} decisions, "
          f"{args.eval_trials} evaluation trials; 95% intervals over runs")
    print("| side | challenger | " + " | ".join(VARIANTS) + " | WoLF more robust than Fast "
          "(p) | than Slow (p) |")
    print("|---" * (len(VARIANTS) + 4) + "|")
    for (side, kind), by in values.items():
        cells = [str(sample(by[name])).replace(f" (n={runs} runs)", "") for name in VARIANTS]
        better = "greater" if side == "attacker" else "less"
        tests = [stats.ttest_ind(by["wolf"], by[o], equal_var=False, alternative=better)
                 for o in ("fast", "slow")]
        print(f"| {side} | {kind} | " + " | ".join(cells) + " | "
              + " | ".join(f"{t.pvalue:.3f}" for t in tests) + " |")
    for side in SIDES:
        by = values[(side, "worst")]
        pick = max if side == "attacker" else min
        best = pick(VARIANTS, key=lambda name: np.mean(by[name]))
        print(f"most robust {side} (best mean worst case): {best}", flush=True)


if __name__ == "__main__":
    main()
