#!/usr/bin/env python3
"""Measure how the keepout circle's radius shapes the game, on the full stack.

For each radius, plays random v. random and a scripted faker v. a midpoint (pursuing)
defender, with the default 100 ms latency and with none, and prints the attacker's success
rate with a 95% interval. The default radius (``keepout.task.config``) was chosen from this
table: the game must not be degenerate (both pairings between about 10% and 90%) and
latency must help the faker. Usage:
``python scripts/measure_radius.py --radii 0.2 0.25 0.3 --trials 200``.
"""

from __future__ import annotations

import argparse
import dataclasses

from keepout.learning.policy import UniformPolicy
from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.evaluate import evaluate
from keepout.task.rules import Outcome
from keepout.task.scripted import Faker, FixedAction
from keepout.task.trial import KeepoutMatch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--radii", type=float, nargs="+", default=[0.2, 0.25, 0.3, 0.35])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--kind", default="omni", help="robot kind of both sides")
    args = parser.parse_args()
    pairings = {
        "random v random": lambda: {"attacker": UniformPolicy(), "defender": UniformPolicy()},
        "faker v midpoint": lambda: {"attacker": Faker(), "defender": FixedAction(3)},
    }
    latencies = {"100 ms": WorldConfig(), "0 ms": dataclasses.replace(
        WorldConfig(), observation_latency=0.0, command_latency=0.0)}
    print(f"{'radius':>7} {'pairing':<18} {'latency':>8} {'success':>18} {'collisions':>10}")
    for radius in args.radii:
        config = KeepoutConfig(circle_radius=radius, attacker_kind=args.kind,
                               defender_kind=args.kind)
        for latency, world_config in latencies.items():
            match = KeepoutMatch(config, world_config)
            for name, make in pairings.items():
                ev = evaluate(match, make(), args.trials, args.seed)
                s = ev.success
                print(f"{radius:>7.2f} {name:<18} {latency:>8} "
                      f"{s.mean:>9.1%} ± {s.half_width:>5.1%} "
                      f"{ev.fraction(Outcome.COLLISION):>10.1%}",
                      flush=True)


if __name__ == "__main__":
    main()
