"""Does the goofspiel challenger's value still change with more tilings or more training?

For each seed a learner (``--variant``) trains ``--train-games`` in self-play on the
learners' coder (Table 6.2's groups, the thesis's tilings); its frozen policy is then
challenged by the thesis's challenger (GraWoLF at delta_l) with each number of tilings in
``--tilings``, evaluated after each count of ``--games`` (cumulative training of one
challenger). For n <= 6 each value is exact (the game tree enumerated against both frozen
policies, so no sampling noise) and set beside the exact best response; above, it is the
mean of ``--eval-games`` games.

    python scripts/goofspiel_challenger_convergence.py --small      # about a minute
    python scripts/goofspiel_challenger_convergence.py --cards 4 --seeds 5   # full sizes
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from keepout.learning.games.goofspiel import goofspiel_coder, play_agents
from keepout.learning.games.goofspiel_exact import agent_bidder, best_response, exact_value
from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config
from keepout.learning.validation import EXACT_CARDS, train_goofspiel_challenger


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cards", type=int, default=4)
    parser.add_argument("--variant", default="fast", choices=[v.value for v in Variant])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--train-games", type=int, default=40_000)
    parser.add_argument("--tilings", type=int, nargs="+", default=[4, 8, 16, 32])
    parser.add_argument("--games", type=int, nargs="+", default=[10_000, 40_000])
    parser.add_argument("--eval-games", type=int, default=2_000)
    parser.add_argument("--first", default="hands", choices=["hands", "own", "own-bid"],
                        help="the first tiling's inputs (the learners' coder)")
    parser.add_argument("--challenger-first", default=None,
                        choices=["hands", "own", "own-bid"],
                        help="the challenger coder's first tiling (default: --first)")
    parser.add_argument("--small", action="store_true",
                        help="n = 4, 2 seeds, 5,000 training games, tilings 4 16, "
                             "challengers 2,000 and 8,000 games")
    args = parser.parse_args()
    if args.small:
        args.cards, args.seeds, args.train_games = 4, 2, 5_000
        args.tilings, args.games = [4, 16], [2_000, 8_000]
    n, games = args.cards, sorted(args.games)
    exact = n <= EXACT_CARDS
    points = n * (n + 1) / 2
    table: dict[tuple[int, int], list[float]] = {}
    worst: list[float] = []
    start = time.time()
    for seed in range(args.seeds):
        rng = np.random.default_rng([seed, 1])
        coder = goofspiel_coder(n, seed=seed, first=args.first)
        config = goofspiel_config(coder.table_size, Variant(args.variant))
        one, two = GraWoLF(config), GraWoLF(config)
        for _ in range(args.train_games):
            play_agents(n, one, two, coder, rng)
        frozen = one.frozen()
        if exact:
            worst.append(best_response(n, agent_bidder(frozen, coder)).value)
        for tilings in args.tilings:
            ch_coder = goofspiel_coder(n, seed=seed, tilings=tilings,
                                       first=args.challenger_first or args.first)
            ch_rng = np.random.default_rng([seed, 2, tilings])
            challenger, done = None, 0
            for count in games:
                challenger = train_goofspiel_challenger(n, frozen, coder, count - done, ch_rng,
                                                        ch_coder, challenger)
                done = count
                fixed = challenger.frozen()
                if exact:
                    value = exact_value(n, agent_bidder(frozen, coder),
                                        agent_bidder(fixed, ch_coder))
                else:
                    value = np.mean([play_agents(n, frozen, fixed, coder, ch_rng, ch_coder)
                                     for _ in range(args.eval_games)]) / points
                table.setdefault((tilings, count), []).append(float(value))
                print(f"seed {seed}, {tilings} tilings, {count} games: {value:+.4f}"
                      + (f" (exact best response {worst[-1]:+.4f})" if exact else ""),
                      flush=True)
        print(f"seed {seed} done ({time.time() - start:.0f} s)", flush=True)
    kind = "exact" if exact else f"{args.eval_games} games"
    print(f"\ngoofspiel n = {n}, {args.variant} trained {args.train_games} games, seeds "
          f"0..{args.seeds - 1}, first tiling {args.first} (challenger's "
          f"{args.challenger_first or args.first}); challenger value ({kind}), "
          "mean ± sd over seeds" + ("; share of the exact exploitability" if exact else ""))
    if exact:
        print(f"exact best response: {np.mean(worst):+.4f} ± {np.std(worst):.4f}")
    print("| tilings | challenger games | value | share of exact |")
    print("|---|---|---|---|")
    for (tilings, count), values in sorted(table.items()):
        share = (f"{100 * np.mean(np.array(values) / np.array(worst)):.0f}%" if exact
                 else "")
        print(f"| {tilings} | {count} | {np.mean(values):+.4f} ± {np.std(values):.4f} | "
              f"{share} |")


if __name__ == "__main__":
    main()
