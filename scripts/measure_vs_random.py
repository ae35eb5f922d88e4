#!/usr/bin/env python3
"""Item 8c of the keepout issue, measured: a WoLF learner trained against the random player
of the other side, then frozen and evaluated against it, beside random v. random.

Usage: ``python scripts/measure_vs_random.py [--trials 400] [--eval 300] [--seeds 1 2 3]
[--critic-start lowest|zero]``. Values are the attacker's expected discounted reward with
95% intervals: low is good for a learnt defender, high for a learnt attacker.
"""

from __future__ import annotations

import argparse

from keepout.task.config import KeepoutConfig
from keepout.task.evaluate import evaluate
from keepout.task.players import make_learner, make_player
from keepout.task.trial import KeepoutMatch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=400, help="training trials")
    parser.add_argument("--eval", type=int, default=300, help="evaluation trials")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--critic-start", choices=("lowest", "zero"), default="lowest")
    args = parser.parse_args()
    config = KeepoutConfig(critic_start=args.critic_start)
    match = KeepoutMatch(config)
    baseline = evaluate(match, {side: make_player("random", side, config)
                                for side in ("attacker", "defender")}, args.eval, seed=2)
    print(f"R v. R: {baseline.value.mean:.3f} ± {baseline.value.half_width:.3f}")
    for side, other in (("defender", "attacker"), ("attacker", "defender")):
        for seed in args.seeds:
            learner = make_learner("wolf", config, side)
            opponent = make_player("random", other, config)
            evaluate(match, {side: learner, other: opponent}, args.trials, seed=seed)
            learnt = evaluate(match, {side: learner.frozen(), other: opponent}, args.eval,
                              seed=2)
            label = "R v. LR" if side == "defender" else "LR v. R"
            print(f"{label} (training seed {seed}): {learnt.value.mean:.3f} ± "
                  f"{learnt.value.half_width:.3f}")


if __name__ == "__main__":
    main()
