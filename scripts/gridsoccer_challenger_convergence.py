"""Does grid soccer's Q-learning challenger still change with more training? (§4.4.3)

For each seed a learner (``--learner``) trains ``--train-steps`` in self-play (the thesis:
one million); A's frozen policy is then challenged by one Q-learning challenger (the soccer
rates, optimistic Q = 1, epsilon 0.05) evaluated after each count of ``--steps``
(cumulative). Every value is exact: A's share of goals against the challenger as it plays
(its epsilon included), from the chain the two policies induce, beside the exact best
response (the MDP A's policy induces, solved). The share of the exploitability recovered is
``(50 - challenger) / (50 - exact)``.

    python scripts/gridsoccer_challenger_convergence.py --small      # a few minutes
    python scripts/gridsoccer_challenger_convergence.py --seeds 3    # the thesis's sizes
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from keepout.learning.games.gridsoccer import (
    GridSoccer,
    behaviour_table,
    soccer_config,
    train,
    train_challenger,
)
from keepout.learning.games.gridsoccer_exact import best_response, induced_model, percent_won
from keepout.learning.phc import PolicyHillClimber
from keepout.learning.validation import SOCCER_PLAYERS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--learner", default="WoLF", choices=list(SOCCER_PLAYERS))
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--train-steps", type=int, default=1_000_000)
    parser.add_argument("--steps", type=int, nargs="+",
                        default=[100_000, 300_000, 1_000_000, 3_000_000])
    parser.add_argument("--small", action="store_true",
                        help="2 seeds, 100,000 training steps, challengers 30,000 to 1,000,000")
    args = parser.parse_args()
    if args.small:
        args.seeds, args.train_steps = 2, 100_000
        args.steps = [30_000, 100_000, 300_000, 1_000_000]
    variant, losing = SOCCER_PLAYERS[args.learner]
    steps = sorted(args.steps)
    table: dict[int, list[float]] = {}
    exact: list[float] = []
    start = time.time()
    for seed in range(args.seeds):
        rng = np.random.default_rng([seed, 1])
        a, b = (PolicyHillClimber(soccer_config(variant, losing)) for _ in "ab")
        train(GridSoccer(rng), a, b, args.train_steps)
        pi_a = behaviour_table(a)
        model = induced_model(pi_a)
        exact.append(best_response(pi_a).percent_won)
        ch_rng, challenger, done = np.random.default_rng([seed, 2]), None, 0
        for count in steps:
            challenger = train_challenger(a, ch_rng, count - done, challenger)
            done = count
            table.setdefault(count, []).append(percent_won(model, behaviour_table(challenger)))
            print(f"seed {seed}, {count} challenger steps: {table[count][-1]:.2f}% "
                  f"(exact best response {exact[-1]:.2f}%)", flush=True)
        print(f"seed {seed} done ({time.time() - start:.0f} s)", flush=True)
    print(f"\ngrid soccer, {args.learner} trained {args.train_steps} steps, seeds "
          f"0..{args.seeds - 1}: A's % of goals against its Q challenger (exact), mean ± sd")
    print(f"exact best response: {np.mean(exact):.2f} ± {np.std(exact):.2f}")
    print("| challenger steps | % won by A | share of exploitability |")
    print("|---|---|---|")
    gap = 50.0 - np.array(exact)
    for count, values in sorted(table.items()):
        share = np.mean((50.0 - np.array(values)) / gap)
        print(f"| {count} | {np.mean(values):.2f} ± {np.std(values):.2f} | {100 * share:.0f}% |")


if __name__ == "__main__":
    main()
