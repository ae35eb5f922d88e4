"""Diagnosis of Table 7.8's trials: how each trial of a pairing ends, on the true state.

Runs the evaluation's own trials (trial ``i`` of pairing (p, d) draws from
``default_rng([seed, p, d, i])``, as ``keepout soccer plays``), and records every kick of
the attackers and where the ball goes after it (the defender touches it, it goes wide of
the posts, to a side wall, it stops, it comes back, it is kicked again, a goal), and over
the whole trial the share of the time the ball lies still within 12 cm of a wall, the
defender holds it at its front, and the ball lies still within 20 cm of the defender. It
reads the world's true state: a measurement of the trial, never an input to a robot.

For each kick it also records (issue 21 item 5's candidate causes): the open angle of
their goal mouth at the ball (deg; the mouth's angle less every other robot's shadow),
as the kicker's own view had it at the decision that kicked and as the truth was then;
how long the kicker had been at the ball (within 0.3 m) before it kicked; and where the
defender stood (its distance off the ball's line to the goal's centre, and its speed).
Over the trial: the defender's speed profile (mean, 95th percentile, most, share of the
time over 1 m/s, the most acceleration over 0.1 s), the share of the time the ball lay
still within 12 cm of the end wall by their goal with the defender within 0.25 m of it,
and each stuck-ball restart's move of the ball (m).

    PYTHONPATH=. python scripts/table_7_8_diagnosis.py --trials 2 --defences block,active_def

One JSON line per trial, then a summary per pairing (docs/soccer/table_7_8.md).
"""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter

import numpy as np

from keepout.soccer.evaluation import evaluation_plays
from keepout.soccer.match_plays import run_trial, trial_match
from keepout.soccer.tactics import BALL_RADIUS, ROBOT_RADIUS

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


def open_angle(ball: np.ndarray, others: np.ndarray, half_length: float,
               half_goal: float) -> float:
    """The angle (deg) of their goal mouth (posts less a ball radius) seen from ``ball``
    that no robot in ``others`` (k, 2) shadows (its radius plus the ball's)."""
    lo = math.atan2(-half_goal + BALL_RADIUS - ball[1], half_length - ball[0])
    hi = math.atan2(half_goal - BALL_RADIUS - ball[1], half_length - ball[0])
    if hi <= lo:
        return 0.0
    shadows = []
    for other in others:
        if not np.isfinite(other).all():
            continue
        rel = other - ball
        distance = float(np.hypot(*rel))
        if rel[0] <= 0 or distance < 1e-6:
            continue
        half = math.asin(min(1.0, (ROBOT_RADIUS + BALL_RADIUS) / distance))
        bearing = math.atan2(rel[1], rel[0])
        shadows.append((max(bearing - half, lo), min(bearing + half, hi)))
    covered, reach = 0.0, lo
    for a, b in sorted(shadows):
        if b <= reach:
            continue
        covered += b - max(a, reach)
        reach = b
    return math.degrees(hi - lo - covered)


def _line_offset(point: np.ndarray, ball: np.ndarray, goal: np.ndarray) -> float:
    """``point``'s distance (m) off the line from ``ball`` to ``goal``."""
    u = (goal - ball) / max(float(np.hypot(*(goal - ball))), 1e-9)
    rel = point - ball
    return abs(float(rel[0] * u[1] - rel[1] * u[0]))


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
    goal = np.array([hl, 0.0])
    # the truth at the last decision (the frame before this step's), and per-step series
    before = {"ball": world.true_ball(), "poses": world.true_poses()}
    at_ball = [0.0, 0.0]  # s each attacker has been within 0.3 m of the ball
    speeds: list[float] = []
    restarts: list[float] = []
    n_calls = 0

    def on_frame(m) -> None:
        nonlocal previous, n_calls
        ball = np.concatenate([world.true_ball(), world.true_ball_velocity()])
        poses = world.true_poses()
        defender = poses[2]
        speeds.append(float(np.hypot(*world.true_velocities()[2, :2])))
        if len(m.result.calls) > n_calls:
            n_calls = len(m.result.calls)
            if m.result.calls[-1][1] == "stuck":
                restarts.append(round(float(np.hypot(*(ball[:2] - before["ball"]))), 3))
        kicks = world.kicks.copy()
        step = world.time - before.get("time", 0.0)
        for r in range(2):
            near = float(np.hypot(*(before["poses"][r, :2] - before["ball"]))) < 0.3
            at_ball[r] = at_ball[r] + step if near else 0.0
        if (kicks[:2] > previous[:2]).any():
            if shots and shots[-1]["fate"] is None:
                shots[-1]["fate"] = "kicked again"
            r = int(np.argmax(kicks[:2] - previous[:2]))
            view = m.teams[0]._views[r]
            seen = (np.vstack([view.teammates[[1 - r]], view.opponents])
                    if view is not None else np.empty((0, 2)))
            true_ball, true_poses = before["ball"], before["poses"][:, :2]
            shots.append({
                "t": round(world.time, 2), "x": float(ball[0]), "fate": None, "kicker": r,
                "open seen": None if view is None else round(
                    open_angle(view.ball, seen, hl, hg), 1),
                "open true": round(open_angle(true_ball, true_poses[[1 - r, 2]], hl, hg), 1),
                "waited": round(at_ball[r], 2),
                "defender off line": round(_line_offset(true_poses[2], true_ball, goal), 3),
                "defender speed": round(speeds[-2] if len(speeds) > 1 else 0.0, 2)})
        previous = kicks
        before.update(ball=ball[:2].copy(), poses=poses.copy(), time=world.time)
        if shots and shots[-1]["fate"] is None:
            shots[-1]["fate"] = _fate(ball, defender[:2], shots[-1], world.time, hl, hw, hg)
        still = float(np.hypot(*ball[2:])) < STILL
        counts["frames"] += 1
        counts["still at a wall"] += still and min(hw - abs(ball[1]), hl - abs(ball[0])) < WALL
        rel = ball[:2] - defender[:2]
        along = rel[0] * np.cos(defender[2]) + rel[1] * np.sin(defender[2])
        counts["defender holds"] += float(np.hypot(*rel)) < 0.14 and along > 0.09
        counts["still by the defender"] += still and float(np.hypot(*rel)) < 0.2
        counts["still at their end wall, defender by"] += (
            still and hl - ball[0] < WALL and float(np.hypot(*rel)) < 0.25)

    scored = run_trial(match, on_frame)
    if shots and shots[-1]["fate"] is None:
        shots[-1]["fate"] = "goal" if scored else "open"
    frames = max(counts.pop("frames"), 1)
    dt = world.time / max(len(speeds), 1)
    v = np.asarray(speeds) if speeds else np.zeros(1)
    lag = max(1, round(0.1 / dt))
    accel = np.abs(v[lag:] - v[:-lag]) / (lag * dt) if len(v) > lag else np.zeros(1)
    return {"play": plays[p].name, "defence": defences[d].name, "trial": i, "scored": scored,
            "end": round(world.time, 2), "conceded": bool(match.result.away),
            "shots": [(s["t"], s["fate"]) for s in shots], "kicks": shots,
            "defender speed": {"mean": round(float(v.mean()), 2),
                               "p95": round(float(np.percentile(v, 95)), 2),
                               "max": round(float(v.max()), 2),
                               "over 1 m/s": round(float((v > 1.0).mean()), 3),
                               "max accel": round(float(accel.max()), 2)},
            "stuck restarts": restarts,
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
        kicks = [k for r in group for k in r["kicks"]]
        seen = np.array([k["open seen"] for k in kicks if k["open seen"] is not None])
        true = np.array([k["open true"] for k in kicks])
        blocked = [k for k in kicks if k["fate"] == "defender"]
        speed = {k: np.mean([r["defender speed"][k] for r in group])
                 for k in group[0]["defender speed"]}
        print(f"  kicks {len(kicks)}: open angle seen 0 in {np.mean(seen == 0):.2f}, "
              f"< 2 deg in {np.mean(seen < 2):.2f} (median {np.median(seen):.1f} deg), "
              f"true median {np.median(true):.1f} deg; of the kicks into no opening "
              f"(seen), {sum(k['fate'] == 'defender' for k in kicks if k['open seen'] == 0)} hit "
              f"the defender; kicker at the ball median "
              f"{np.median([k['waited'] for k in kicks]):.2f} s; defender off the line "
              f"at the blocked kicks median "
              f"{np.median([k['defender off line'] for k in blocked] or [0]):.3f} m")
        print("  defender speed " + ", ".join(f"{k} {v:.2f}" for k, v in speed.items())
              + f"; ball still at their end wall with the defender by "
              f"{np.mean([r['still at their end wall, defender by'] for r in group]):.2f}; "
              f"stuck restarts moved the ball "
              f"{[m for r in group for m in r['stuck restarts']]} m")


if __name__ == "__main__":
    main()
