"""Figure 6.3 re-measured: is WoLF still the most robust when the challenger is stronger?

Each run trains WoLF, Fast and Slow in self-play (``--train-games``, the thesis's 40,000;
run r of every variant shares its seed) and freezes player one. Its worst-case value is
then measured three ways: the thesis's challenger as the thesis sized it (GraWoLF at
delta_l, 10,000 games, on the learners' own coder), the full-strength challenger (its own
coder with more tilings, :data:`CHALLENGER_GAMES`), the deep challenger (PPO through
``keepout/Goofspiel-v0``, ``--deep-steps``; 0 leaves it out) and, for n <= 6, the exact
best response. Learned challengers are scored exactly for n <= 6 (the tree enumerated against
both frozen policies), else over ``--eval-games``. Means with 95% intervals over runs, and
one-sided Welch tests of WoLF above Fast and above Slow.

    python scripts/goofspiel_robustness.py --small          # 4 runs, 10,000 training games
    python scripts/goofspiel_robustness.py --runs 30        # the thesis's size
    python scripts/goofspiel_robustness.py --runs 30 --out fig63.json   # resumable

With ``--out`` the values are written (atomically) after every run, and a killed sweep
started again with the same command goes on from the first run the file lacks: every run
is seeded by its number alone, so the resumed sweep ends with the same values.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
from scipy import stats

from keepout.atomic import write_json_atomic
from keepout.experiments.stats import sample
from keepout.learning.games.goofspiel import (
    CHALLENGER_GAMES,
    challenger_coder,
    goofspiel_coder,
    play_agents,
)
from keepout.learning.games.goofspiel_exact import agent_bidder, best_response, exact_value
from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config
from keepout.learning.policy import UniformPolicy
from keepout.learning.validation import EXACT_CARDS, train_goofspiel_challenger

VARIANTS = ("wolf", "fast", "slow")
KINDS = ("thesis challenger", "full-strength challenger", "deep challenger",
         "exact best response")


def challenged(n: int, policy, coder, ch_coder, games: int, eval_games: int,
               rng: np.random.Generator) -> float:
    fixed = train_goofspiel_challenger(n, policy, coder, games, rng, ch_coder).frozen()
    if n <= EXACT_CARDS:
        return exact_value(n, agent_bidder(policy, coder), agent_bidder(fixed, ch_coder))
    return float(np.mean([play_agents(n, policy, fixed, coder, rng, ch_coder)
                          for _ in range(eval_games)]) / (n * (n + 1) / 2))


def worst_cases(n: int, policy, run: int, thesis_games: int, full_games: int,
                eval_games: int, deep_steps: int = 0) -> dict[str, float]:
    coder = goofspiel_coder(n, seed=run)
    rng = np.random.default_rng([run, 3])
    out = {"thesis challenger": challenged(n, policy, coder, coder, thesis_games,
                                           eval_games, rng)}
    if full_games:
        out["full-strength challenger"] = challenged(n, policy, coder,
                                                     challenger_coder(n, seed=run),
                                                     full_games, eval_games, rng)
    if deep_steps:
        from keepout.learning.challengers import sampled_values
        from keepout.learning.deep import goofspiel_challenger

        one = agent_bidder(policy, coder)
        two = goofspiel_challenger(n, one, deep_steps, run)
        out["deep challenger"] = (exact_value(n, one, two) if n <= EXACT_CARDS else float(
            sampled_values(n, one, two, eval_games, rng).mean()))
    if n <= EXACT_CARDS:
        out["exact best response"] = best_response(n, agent_bidder(policy, coder)).value
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cards", type=int, default=4)
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--train-games", type=int, default=40_000)
    parser.add_argument("--thesis-games", type=int, default=10_000)
    parser.add_argument("--full-games", type=int, default=CHALLENGER_GAMES,
                        help="games of the full-strength challenger (0: leave it out)")
    parser.add_argument("--eval-games", type=int, default=1_000)
    parser.add_argument("--deep-steps", type=int, default=0,
                        help="PPO steps of the deep challenger (0: leave it out)")
    parser.add_argument("--skip-random", action="store_true",
                        help="leave out the random policy R (its challengers cost as much "
                             "as a learner's)")
    parser.add_argument("--small", action="store_true",
                        help="4 runs of 10,000 training games")
    parser.add_argument("--out", type=Path,
                        help="results file, written after every run; an existing one of the "
                             "same settings is resumed")
    args = parser.parse_args()
    if args.small:
        args.runs, args.train_games = 4, 10_000
    if args.runs < 1:
        sys.exit(f"--runs must be at least 1, got {args.runs}")
    for name, least in (("train_games", 1), ("thesis_games", 1), ("eval_games", 1),
                        ("full_games", 0), ("deep_steps", 0), ("cards", 2)):
        if getattr(args, name) < least:
            sys.exit(f"--{name.replace('_', '-')} must be at least {least}, "
                     f"got {getattr(args, name)}")
    if args.out is not None and not args.out.parent.is_dir():
        sys.exit(f"--out {args.out}: no folder {args.out.parent}")
    n = args.cards
    settings = {key: value for key, value in vars(args).items()
                if key not in ("out", "small", "runs")}
    values, done = resumed(args.out, settings)
    if done > args.runs:
        values = {kind: {name: v[:args.runs] for name, v in by.items()}
                  for kind, by in values.items()}
        done = args.runs
    start = time.time()
    if done:
        print(f"resuming {args.out}: {done} runs done", flush=True)
    for run in range(done, args.runs):
        for name in VARIANTS:
            coder = goofspiel_coder(n, seed=run)
            config = goofspiel_config(coder.table_size, Variant(name))
            one, two = GraWoLF(config), GraWoLF(config)
            rng = np.random.default_rng([run, 1])
            for _ in range(args.train_games):
                play_agents(n, one, two, coder, rng)
            found = worst_cases(n, one.frozen(), run, args.thesis_games, args.full_games,
                                args.eval_games, args.deep_steps)
            for kind, v in found.items():
                values.setdefault(kind, {}).setdefault(name, []).append(v)
                print(f"run {run}, {name}, {kind}: {v:+.4f}", flush=True)
            print(f"run {run}, {name}: worst case found by {min(found, key=found.get)}",
                  flush=True)
        if not args.skip_random:
            for kind, v in worst_cases(n, UniformPolicy(), run, args.thesis_games,
                                       args.full_games, args.eval_games,
                                       args.deep_steps).items():
                values[kind].setdefault("random", []).append(v)
        print(f"run {run} done ({time.time() - start:.0f} s)", flush=True)
        if args.out:
            write_json_atomic(args.out, {"settings": settings, "runs": run + 1,
                                         "values": values})
        if run >= 1:
            report(values, n, run + 1, args)
    if done >= args.runs >= 2:
        report(values, n, args.runs, args)


def resumed(path: Path | None, settings: dict) -> tuple[dict, int]:
    """The values and count of runs of an earlier sweep to go on from."""
    if path is None or not path.exists():
        return {}, 0
    try:
        saved = json.loads(path.read_text())
        saved_settings, runs = saved["settings"], int(saved["runs"])
        values = saved["values"]
    except (ValueError, KeyError, TypeError):
        sys.exit(f"--out {path} is not a results file of this script")
    if saved_settings != settings:
        changed = sorted(k for k in settings.keys() | saved_settings.keys()
                         if settings.get(k) != saved_settings.get(k))
        sys.exit(f"--out {path} holds a sweep of other settings ({', '.join(changed)})")
    return values, runs


def report(values: dict[str, dict[str, list[float]]], n: int, runs: int, args) -> None:
    """The table so far: means with 95% intervals over the runs done."""
    print(f"\ngoofspiel n = {n}: worst-case value (fraction of the points) after "
          f"{args.train_games} self-play games, {runs} runs, 95% intervals over runs; "
          f"thesis challenger {args.thesis_games} games, full-strength {args.full_games}")
    names = (*VARIANTS, *(() if args.skip_random else ("random",)))
    print("| challenger | " + " | ".join(names) + " | WoLF > Fast (p) | WoLF > Slow (p) |")
    print("|---" * (len(names) + 3) + "|")
    kinds = sorted(values, key=KINDS.index)
    for kind in kinds:
        by = values[kind]
        cells = [str(sample(by[name])).replace(f" (n={runs} runs)", "") for name in names]
        tests = [stats.ttest_ind(by["wolf"], by[o], equal_var=False, alternative="greater")
                 for o in ("fast", "slow")]
        print(f"| {kind} | " + " | ".join(cells) + " | "
              + " | ".join(p_value(t.pvalue) for t in tests) + " |")
    print("most robust (highest mean worst case): " + "; ".join(
        f"{kind}: {max(VARIANTS, key=lambda name: np.mean(values[kind][name]))}"
        for kind in kinds), flush=True)
    for name in VARIANTS:
        finders = Counter(min(kinds, key=lambda kind: values[kind][name][run])
                          for run in range(runs))
        print(f"{name}: worst case found by " + ", ".join(
            f"{kind} {count}" for kind, count in finders.items()), flush=True)
    if "exact best response" in values:
        exact = np.concatenate([values["exact best response"][name] for name in VARIANTS])
        print("share of the exact exploitability recovered, over the learned policies: "
              + "; ".join(f"{kind} {shares(values[kind], exact)}" for kind in kinds
                          if kind != "exact best response"), flush=True)


def shares(by: dict[str, list[float]], exact: np.ndarray) -> str:
    """A challenger's value over the exact best response's, mean with a 95% interval and
    the lowest, over every learned policy (WoLF's, Fast's and Slow's of each run)."""
    share = np.concatenate([by[name] for name in VARIANTS]) / exact
    summary = sample(share)
    return f"{summary.mean:.1%} ± {summary.half_width:.1%} (lowest {share.min():.1%})"


def p_value(p: float) -> str:
    return "< 0.001" if p < 0.001 else f"{p:.3f}"


if __name__ == "__main__":
    main()
