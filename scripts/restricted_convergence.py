"""Restricted v. unrestricted WoLF-PHC: steps until play stays near equilibrium (§5.3).

The thesis remarks that play converges faster when one player is restricted ("in the case
of the Colonel Blotto game this is a dramatic difference"). For each seed this runs
WoLF-PHC with Appendix A's chapter 5 rates twice, with and without the restriction, and
records the steps until the joint policy's distance from the (restricted) equilibrium set
stays below each threshold to the end of the run. Runs that never settle are censored: they
count as the run's length in the mean (a lower bound) and are reported separately.

    python scripts/restricted_convergence.py --game rps --steps 100000 --seeds 10
    python scripts/restricted_convergence.py --game blotto --steps 1600000 --seeds 4

Writes ``<out>/<game>-<restriction>.json`` (every run's distance trajectory and summary)
and a trajectory figure of seed 0 for each condition.
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from keepout.experiments.stats import sample
from keepout.learning.games.limitations import ACTION_NAMES, DEFAULT_RESTRICTION, LIMITATIONS
from keepout.learning.restricted_phc import CHAPTER_5_RATES, LearningRun, learning_run


def _run(job: tuple[str, str, bool, int, int, int]) -> LearningRun:
    game, name, restricted, steps, seed, every = job
    lim = LIMITATIONS[game][name]
    rs = lim.restrictions if restricted else (None,) * lim.game.n_players
    return learning_run(lim.game, rs, CHAPTER_5_RATES[game], steps, seed, every)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--game", choices=sorted(CHAPTER_5_RATES), default="rps")
    parser.add_argument("--restriction", default=None, help="a convex LIMITATIONS entry")
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--thresholds", type=float, nargs="+", default=[0.1, 0.05])
    parser.add_argument("--record-every", type=int, default=1000)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("runs/restricted"))
    args = parser.parse_args()
    name = args.restriction or DEFAULT_RESTRICTION[args.game]
    if name not in LIMITATIONS[args.game] or not LIMITATIONS[args.game][name].convex:
        parser.error(f"no convex restriction {name!r} for {args.game}")
    if args.steps < args.record_every or args.seeds < 1 or min(args.thresholds) <= 0:
        parser.error("need steps >= record-every, at least one seed, positive thresholds")
    args.out.mkdir(parents=True, exist_ok=True)

    jobs = [(args.game, name, restricted, args.steps, seed, args.record_every)
            for restricted in (True, False) for seed in range(args.seeds)]
    with ProcessPoolExecutor(args.workers) as pool:
        runs = list(pool.map(_run, jobs))
    by_condition = {"restricted": runs[: args.seeds], "unrestricted": runs[args.seeds:]}

    summary: dict = {"game": args.game, "restriction": name, "steps": args.steps,
                     "seeds": args.seeds, "record_every": args.record_every,
                     "rates": "Appendix A, chapter 5", "conditions": {}}
    print(f"{args.game}, restriction {name}: {args.seeds} seeds x {args.steps} steps")
    for condition, group in by_condition.items():
        entry: dict = {"final_distance": [float(r.distance[-1]) for r in group],
                       "distance": [r.distance.tolist() for r in group], "thresholds": {}}
        for threshold in args.thresholds:
            steps = [r.converged_at(threshold) for r in group]
            censored = sum(s is None for s in steps)
            s = sample([args.steps if x is None else x for x in steps])
            entry["thresholds"][str(threshold)] = {
                "steps": steps, "mean": s.mean, "half_width_95": s.half_width,
                "censored": censored}
            print(f"  {condition:12s} distance < {threshold}: {s.mean:,.0f} ± "
                  f"{s.half_width:,.0f} steps (95% t, n={s.n}; {censored} never settled)")
        final = sample(entry["final_distance"])
        print(f"  {condition:12s} final distance {final}")
        summary["conditions"][condition] = entry
    path = args.out / f"{args.game}-{name}.json"
    path.write_text(json.dumps(summary))
    print(f"wrote {path}")

    from keepout.experiments.trajectories import trajectory_figure

    for condition, group in by_condition.items():
        run = group[0]
        figure = trajectory_figure(args.out / f"{args.game}-{name}-{condition}.png",
                                   run.record, run.record_every, run.equilibrium.sets,
                                   ACTION_NAMES[args.game],
                                   f"{args.game} ({condition}), WoLF-PHC, seed 0")
        print(f"wrote {figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
