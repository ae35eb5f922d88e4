"""Tactic scenarios with measured rates (issue 20, item 5): seeded trials, Wilson intervals.

Each scenario places robots and the ball (the placement drawn from the trial's own
Generator), runs the tactics through a :class:`~keepout.soccer.match.Match` and judges the
trial on the true state. ``python -m keepout.soccer.scenarios [TRIALS] [--only core|goalie|
tactics]`` prints every rate with its 95% interval (``--help``): the tactics of item 5, the
goalie's midfield shots with the reaction bound (:mod:`keepout.soccer.shot_bound`) and the
rest of Table 7.1 (:mod:`keepout.soccer.tactic_trials`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.stats import binomtest

from keepout.sim.robots import robot_kind
from keepout.soccer.match import Match
from keepout.soccer.shot_bound import Shot, reachable
from keepout.soccer.tactics import TOUCH, make_tactic


@dataclass(frozen=True)
class Rate:
    """``successes`` of ``trials``, with the 95% Wilson interval."""

    name: str
    successes: int
    trials: int

    @property
    def rate(self) -> float:
        return self.successes / self.trials

    @property
    def interval(self) -> tuple[float, float]:
        ci = binomtest(self.successes, self.trials).proportion_ci(0.95, method="wilson")
        return float(ci.low), float(ci.high)

    def __str__(self) -> str:
        low, high = self.interval
        return (f"{self.name}: {self.successes}/{self.trials} = {self.rate:.2f} "
                f"(95% Wilson [{low:.2f}, {high:.2f}])")


def _goal(match: Match) -> bool:
    return bool(match.result.goals)


def shoot_trial(seed: int, defence: tuple[str, ...] = ()) -> bool:
    """``shoot Aim`` from the penalty spot at the east goal; ``defence`` the away tactics
    (a ``goalie`` starts on its line). A goal within 6 s is a success."""
    rng = np.random.default_rng([seed, 11])
    poses = {"home0": (rng.uniform(0.3, 0.6), rng.uniform(-0.3, 0.3), rng.uniform(-1, 1))}
    for k, _ in enumerate(defence):
        poses[f"away{k}"] = (1.28 - 0.3 * k, rng.uniform(-0.1, 0.1), math.pi)
    match = Match(["shoot Aim"], list(defence), seed=seed, poses=poses, ball=(0.95, 0.0),
                  seconds=6.0)
    match.play(stop_when=_goal)
    return bool(match.result.home)


def midfield_shot(seed: int, defence: tuple[str, ...], settle: float = 0.0) -> Shot:
    """A ``shoot Aim`` from midfield against ``defence`` (the away tactics; a ``goalie``
    starts on its goal line, the others 0.5 m out), for 6 s: the shot as the true state had
    it (:class:`~keepout.soccer.shot_bound.Shot`, with the first ``goalie``'s path, else
    the first defender's). ``settle`` (s): the shooter first stands still that long
    while the defence takes up its positions (a shot against a settled defence, not one
    caught on its line)."""
    rng = np.random.default_rng([seed, 13])
    ball = (rng.uniform(-0.1, 0.1), rng.uniform(-0.4, 0.4))
    poses = {"home0": (ball[0] - 0.3, ball[1], 0.0)}
    places = iter([(0.9, 0.0), (0.9, 0.4), (0.9, -0.4)])
    for k, tactic in enumerate(defence):
        poses[f"away{k}"] = (*((1.28, 0.0) if tactic == "goalie" else next(places)), math.pi)
    match = Match(["stop" if settle > 0 else "shoot Aim"], list(defence), seed=seed,
                  poses=poses, ball=ball, seconds=6.0 + settle)
    keeper = f"away{defence.index('goalie')}" if "goalie" in defence else \
        ("away0" if defence else None)
    rows: list[np.ndarray] = []

    def record(m: Match) -> None:
        state = (np.concatenate([m.world.true_pose(keeper)[:2], m.world.true_velocity(keeper)[:2]])
                 if keeper else np.full(4, np.nan))
        rows.append(np.concatenate([[m.world.time, m.world.kicks[0]], m.world.true_ball(),
                                    state]))

    def goal_or_shoot(m: Match) -> bool:
        if settle > 0 and m.tactics[0].name == "stop" and m.world.time >= settle:
            m.tactics[0] = make_tactic("shoot Aim")
        return _goal(m)

    record(match)
    match.play(on_frame=record, stop_when=goal_or_shoot)
    table = np.array(rows)
    kicked = np.flatnonzero(table[:, 1] > 0)
    first = int(kicked[0]) - 1 if len(kicked) else len(table)
    return Shot(goal=match.result.home > 0, path=table[first:, [0, 2, 3]],
                keeper=table[first:, 4:8], line=match.world.preset.half_length,
                goal_width=match.world.preset.goal_width)


def midfield_shot_stopped(seed: int, defence: tuple[str, ...], settle: float = 0.0) -> bool:
    """:func:`midfield_shot` not scored within its 6 s."""
    return not midfield_shot(seed, defence, settle).goal


@dataclass(frozen=True)
class ShotSummary:
    """Midfield shots against a goalie: how each ended, and how many of those on target the
    goalie could have reached by reacting after the kick (:func:`~keepout.soccer.
    shot_bound.reachable` at the robot's rated acceleration) or covered without reacting
    (its velocity at the kick carried on)."""

    trials: int
    stopped: int
    not_kicked: int
    off_target: int
    on_target: int
    saved_on_target: int
    reachable: int
    covered: int
    saved_unreachable: int

    def lines(self, label: str) -> list[str]:
        return [str(Rate(f"{label}: stopped", self.stopped, self.trials)),
                f"  no shot in 6 s {self.not_kicked}, off target {self.off_target}, on target "
                f"{self.on_target} (saved {self.saved_on_target})",
                str(Rate("  on target, reachable after the kick at 3 m/s^2 (bound)",
                         self.reachable, max(self.on_target, 1))),
                str(Rate("  on target, covered at the kick without reacting", self.covered,
                         max(self.on_target, 1))),
                f"  saved though called unreachable (the bound's check, 0 expected): "
                f"{self.saved_unreachable}"]


def shot_summary(trials: int, settle: float = 0.0, defence: tuple[str, ...] = ("goalie",),
                 first_seed: int = 0) -> ShotSummary:
    """:class:`ShotSummary` over ``trials`` seeded :func:`midfield_shot`."""
    acceleration = robot_kind("omni").rated_acceleration
    counts = dict.fromkeys(("stopped", "not_kicked", "off_target", "on_target",
                            "saved_on_target", "reachable", "covered", "saved_unreachable"), 0)
    for seed in range(first_seed, first_seed + trials):
        shot = midfield_shot(seed, defence, settle)
        counts["stopped"] += not shot.goal
        if not shot.kicked:
            counts["not_kicked"] += 1
        elif not shot.on_target():
            counts["off_target"] += 1
        else:
            counts["on_target"] += 1
            counts["saved_on_target"] += not shot.goal
            can = reachable(shot, acceleration)
            counts["reachable"] += can
            counts["covered"] += reachable(shot, 0.0)
            counts["saved_unreachable"] += not shot.goal and not can
    return ShotSummary(trials, **counts)


def pass_trial(seed: int) -> bool:
    """``pass 1`` then ``receive_pass`` between robots 1.5 m apart: the ball at the
    receiver's front (true state) within 6 s."""
    rng = np.random.default_rng([seed, 17])
    y = rng.uniform(-0.5, 0.5)
    ball = (-0.6, y)
    poses = {"home0": (-0.9, y + rng.uniform(-0.1, 0.1), 0.0),
             "home1": (0.9, y + rng.uniform(-0.2, 0.2), math.pi)}
    match = Match(["pass 1", "receive_pass"], [], seed=seed, poses=poses, ball=ball,
                  seconds=6.0)

    def received(m: Match) -> bool:
        x, yy, theta = m.world.true_pose("home1")
        rel = m.world.true_ball() - np.array([x, yy])
        along = rel[0] * math.cos(theta) + rel[1] * math.sin(theta)
        return bool(m.world.kicks[0]) and abs(along - TOUCH) < 0.03 and \
            float(np.hypot(*rel)) < TOUCH + 0.04

    match.play(stop_when=received)
    return received(match)


def mark_fraction(seed: int) -> float:
    """``mark 0 from_ball`` against an opponent driving across the field: the fraction of
    frames (after the first second) with the marker within 0.12 m of the segment from the
    opponent to the ball."""
    rng = np.random.default_rng([seed, 19])
    ball = (rng.uniform(-0.8, -0.4), rng.uniform(-0.5, 0.5))
    target = f"position {{{-int(rng.uniform(-900, -300))} {int(rng.uniform(-700, 700))}}} 0"
    poses = {"home0": (-0.9, 0.0, 0.0), "away0": (-0.2, rng.uniform(-0.6, 0.6), math.pi)}
    match = Match(["mark 0 from_ball"], [target], seed=seed, poses=poses, ball=ball,
                  seconds=5.0)
    hits, frames = 0, 0

    def count(m: Match) -> None:
        nonlocal hits, frames
        if m.world.time < 1.0:
            return
        a, p = m.world.true_pose("away0")[:2], m.world.true_pose("home0")[:2]
        b = m.world.true_ball()
        d = b - a
        t = float(np.clip((p - a) @ d / max(float(d @ d), 1e-9), 0, 1))
        frames += 1
        hits += float(np.hypot(*(a + t * d - p))) < 0.12

    match.play(on_frame=count)
    return hits / max(frames, 1)


def measure(name: str, trial: Callable[[int], bool], trials: int, first_seed: int = 0) -> Rate:
    return Rate(name, sum(bool(trial(first_seed + k)) for k in range(trials)), trials)


def main(argv: list[str] | None = None) -> None:
    """``python -m keepout.soccer.scenarios [TRIALS] [--only ...]``: every rate with its
    95% Wilson interval."""
    import argparse

    from keepout.soccer.tactic_trials import TRIALS

    parser = argparse.ArgumentParser(prog="python -m keepout.soccer.scenarios",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("trials", nargs="?", type=int, default=50,
                        help="seeded trials per rate (default 50)")
    parser.add_argument("--only", choices=("core", "goalie", "tactics"), action="append",
                        help="core: shoot, pass, goalie/block, mark; goalie: the midfield "
                             "shots' outcomes and reaction bound; tactics: the rest of "
                             "Table 7.1 (repeatable; default all)")
    args = parser.parse_args(argv)
    if args.trials < 1:
        parser.error(f"trials must be at least 1, got {args.trials}")
    trials, only = args.trials, set(args.only or ("core", "goalie", "tactics"))
    if "core" in only:
        print(measure("shoot Aim, penalty spot, empty goal", shoot_trial, trials))
        print(measure("shoot Aim, penalty spot, against a goalie",
                      lambda s: shoot_trial(s, ("goalie",)), trials))
        print(measure("pass -> receive_pass, 1.5 m", pass_trial, trials))
        for settle, when in ((0.0, "from the start"), (1.0, "settled 1 s")):
            for defence in (("goalie", "block 300 900 0"), ("goalie",), ("block 300 900 0",),
                            ()):
                label = " + ".join(defence) or "nobody"
                print(measure(f"midfield shot stopped by {label}, defence {when}",
                              lambda s, d=defence, t=settle: midfield_shot_stopped(s, d, t),
                              trials))
        fractions = [mark_fraction(k) for k in range(trials)]
        print(f"mark 0 from_ball: between opponent and ball in {np.mean(fractions):.2f} of "
              f"frames (sd {np.std(fractions, ddof=1):.2f}, n={trials} trials)")
    if "goalie" in only:
        for settle, when in ((0.0, "from the start"), (1.0, "settled 1 s")):
            print("\n".join(shot_summary(trials, settle).lines(f"goalie {when}")))
    if "tactics" in only:
        for name, trial in TRIALS.items():
            print(measure(name, trial, trials))


if __name__ == "__main__":
    main()
