"""Diagnosis of Table 7.8's trials: how each trial of a pairing ends, on the true state.

Runs the evaluation's own trials (trial ``i`` of pairing (p, d) draws from
``default_rng([seed, p, d, i])``, as ``keepout soccer plays``), and records every kick of
the attackers and where the ball goes after it (the defender touches it, it goes wide of
the posts, to a side wall, it stops, it comes back, it is kicked again, a goal), and over
the whole trial the share of the time the ball lies still within 12 cm of a wall, the
defender holds it at its front, and the ball lies still within 20 cm of the defender. It
reads the world's true state: a measurement of the trial, never an input to a robot.

    PYTHONPATH=. python scripts/table_7_8_diagnosis.py --trials 2 --defences block,active_def

One JSON line per trial, then a summary per pairing (docs/soccer/table_7_8.md).
"""

from __future__ import annotations

import argparse
import json
from collections import Counter

import numpy as np

from keepout.soccer.evaluation import evaluation_plays
from keepout.soccer.match_plays import run_trial, trial_match

WALL = 0.12  # m: a ball this near a wall is "at the wall"
STILL = 0.1  # m/s


def _fate(ball: np.ndarray, defender: np.ndarray, shot: dict, time: float,
          half_length: float, half_width: float, half_goal: float) -> str | None:
    """What became of the kick ``shot`` by now (None: still under way)."""
    if float(np.hypot(*(defender - ball[:2]))) < 0.13 and time - shot["t"] > 0.02:
        return "defender"
    if ball[0] > half_length - 0.03 and abs(ball[1]) > half_goal:
        return "wide"
    if abs(ball[1]) > half_width - 0.05:
        return "side wall"
    if float(np.hypot(*ball[2:])) < 0.2 and time - shot["t"] > 0.2:
        return "stopped"
    if ball[0] < shot["x"] - 0.3:
        return "back"
    return None


def diagnose(p: int, d: int, i: int, seed: int = 0, time_limit: float = 20.0) -> dict:
    """One trial of pairing (p, d), classified."""
    plays, defences = evaluation_plays()
    match = trial_match(plays[p], defences[d], np.random.default_rng([seed, p, d, i]),
                        time_limit)
    world = match.world
    hl, hw, hg = world.preset.half_length, world.preset.half_width, world.preset.goal_width / 2
    shots: list[dict] = []
    counts = Counter()
    previous = world.kicks.copy()

    def on_frame(m) -> None:
        nonlocal previous
        ball = np.concatenate([world.true_ball(), world.true_ball_velocity()])
        poses = world.true_poses()
        defender = poses[2]
        kicks = world.kicks.copy()
        if (kicks[:2] > previous[:2]).any():
            if shots and shots[-1]["fate"] is None:
                shots[-1]["fate"] = "kicked again"
            shots.append({"t": round(world.time, 2), "x": float(ball[0]), "fate": None})
        previous = kicks
        if shots and shots[-1]["fate"] is None:
            shots[-1]["fate"] = _fate(ball, defender[:2], shots[-1], world.time, hl, hw, hg)
        still = float(np.hypot(*ball[2:])) < STILL
        counts["frames"] += 1
        counts["still at a wall"] += still and min(hw - abs(ball[1]), hl - abs(ball[0])) < WALL
        rel = ball[:2] - defender[:2]
        along = rel[0] * np.cos(defender[2]) + rel[1] * np.sin(defender[2])
        counts["defender holds"] += float(np.hypot(*rel)) < 0.14 and along > 0.09
        counts["still by the defender"] += still and float(np.hypot(*rel)) < 0.2

    scored = run_trial(match, on_frame)
    if shots and shots[-1]["fate"] is None:
        shots[-1]["fate"] = "goal" if scored else "open"
    frames = max(counts.pop("frames"), 1)
    return {"play": plays[p].name, "defence": defences[d].name, "trial": i, "scored": scored,
            "end": round(world.time, 2), "conceded": bool(match.result.away),
            "shots": [(s["t"], s["fate"]) for s in shots],
            **{k: round(v / frames, 3) for k, v in counts.items()}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--trials", type=int, default=2, help="per pairing")
    parser.add_argument("--first", type=int, default=0, help="first trial index")
    parser.add_argument("--defences", default="block,active_def,brick")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    plays, defences = evaluation_plays()
    names = [d.name for d in defences]
    wanted = args.defences.split(",")
    for name in wanted:
        if name not in names:
            parser.error(f"no defence {name!r} (has {', '.join(names)})")
    rows = []
    for d in (names.index(n) for n in wanted):
        for p in range(len(plays)):
            for i in range(args.first, args.first + args.trials):
                row = diagnose(p, d, i, args.seed)
                rows.append(row)
                print(json.dumps(row), flush=True)
    print("\nplay, defence: goals/trials; attackers' kicks by fate; mean share of the time "
          "the ball is still at a wall / held by the defender / still by the defender")
    for key in dict.fromkeys((r["play"], r["defence"]) for r in rows):
        group = [r for r in rows if (r["play"], r["defence"]) == key]
        fates = Counter(f for r in group for _, f in r["shots"])
        share = {k: np.mean([r[k] for r in group]) for k in
                 ("still at a wall", "defender holds", "still by the defender")}
        print(f"{key[0]}, {key[1]}: {sum(r['scored'] for r in group)}/{len(group)}, "
              f"conceded {sum(r['conceded'] for r in group)}; kicks {dict(fates)}; "
              + ", ".join(f"{k} {v:.2f}" for k, v in share.items()))


if __name__ == "__main__":
    main()
