"""How much of a policy's exact exploitability does the deep (PPO) challenger recover?

Goofspiel (``--game goofspiel``, n = ``--cards`` <= 6): a learner (``--variant``) trains
``--train-games`` in self-play on the learners' coder and is frozen in seat one; PPO trains
in seat two through ``keepout/Goofspiel-v0`` and is scored exactly (the tree enumerated
against both) after each count of ``--steps`` (one challenger trained on), set beside the
exact best response: share = value / exact value. Grid soccer (``--game gridsoccer``):
WoLF-PHC trains ``--train-steps`` in self-play from each of ``--seeds`` seeds, A is frozen
(its ε-projected behaviour) and ``--ppo-seeds`` PPO runs each train as B through
``keepout/GridSoccer-v0`` (its games stepped together, ``gridsoccer_batch``), scored exactly
on the induced MDP at each checkpoint of ``--steps``; share = (50 - A's percent won) /
(50 - A's percent against the exact best response). Every policy's first PPO seed runs
before any policy's second (``--first-ppo-seed`` adds seeds to an earlier run); the best
of the PPO seeds per policy is summarised too (a challenger searching for the worst case;
``deep.gridsoccer_challenger(tries=k)``); ``--spread`` starts that share of training games
from a random state. Shares are summarised with 95% intervals over the runs.

    python scripts/deep_challenger_calibration.py --game goofspiel --steps 25000 50000 100000
    python scripts/deep_challenger_calibration.py --game gridsoccer --seeds 4 --ppo-seeds 2 \
        --steps 100000 150000 200000
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from functools import cache

import numpy as np

from keepout.experiments.stats import sample
from keepout.learning import deep


def goofspiel(args: argparse.Namespace, seed: int) -> list[tuple[int, float, float]]:
    from keepout.learning.games.goofspiel import goofspiel_coder, play_agents
    from keepout.learning.games.goofspiel_exact import agent_bidder, best_response, exact_value
    from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config

    n = args.cards
    coder = goofspiel_coder(n, seed=seed)
    config = goofspiel_config(coder.table_size, Variant(args.variant))
    one, two = GraWoLF(config), GraWoLF(config)
    rng = np.random.default_rng([seed, 1])
    for _ in range(args.train_games):
        play_agents(n, one, two, coder, rng)
    bidder = agent_bidder(one.frozen(), coder)
    exact = best_response(n, bidder).value
    print(f"seed {seed}: {args.variant} after {args.train_games} games, exact best response "
          f"{exact:+.4f}", flush=True)
    model, done, out = None, 0, []
    for steps in sorted(args.steps):
        if model is None:
            model = deep.goofspiel_model(n, bidder, steps, seed)
        else:
            deep.train_more(model, steps - done)
        done = steps
        value = exact_value(n, bidder, deep.goofspiel_bidder(model, n))
        out.append((steps, value, value / exact))
    return out


@cache
def _frozen_a(policy: int, train_steps: int) -> np.ndarray:
    """A's behaviour table after WoLF self-play from seed ``policy`` (once per policy)."""
    from keepout.learning.games.gridsoccer import GridSoccer, behaviour_table, soccer_config, train
    from keepout.learning.phc import PHCVariant, PolicyHillClimber

    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(np.random.default_rng(policy)), a, b, train_steps)
    return behaviour_table(a)


def gridsoccer(args: argparse.Namespace, seed: int) -> list[tuple[int, float, float]]:
    """Policy ``seed % --seeds`` (WoLF self-play from that seed), PPO seed
    ``--first-ppo-seed + seed // --seeds`` (every policy's first PPO seed, then every
    policy's second, ...): A's exact percent won at each checkpoint of one PPO run."""
    from keepout.learning.games.gridsoccer_exact import best_response, induced_model, percent_won

    ppo_seed, policy = divmod(seed, args.policies)
    ppo_seed += args.first_ppo_seed
    table = _frozen_a(policy, args.train_steps)
    model_a = induced_model(table)
    exact = best_response(table).percent_won
    print(f"policy {policy}: WoLF after {args.train_steps} steps, exact best response leaves "
          f"A {exact:.2f}%; PPO seed {ppo_seed}", flush=True)
    out = []

    def report(model) -> None:
        won = percent_won(model_a, deep.gridsoccer_table(model, args.encoding))
        out.append((model.num_timesteps, won, (50.0 - won) / max(50.0 - exact, 1e-12)))

    settings = replace(deep.GRIDSOCCER, **({"gamma": args.gamma} if args.gamma else {}))
    deep.gridsoccer_model(table, max(args.steps), ppo_seed, settings, args.steps, report,
                          args.encoding, args.spread)
    return out


def discount_bound(args: argparse.Namespace, seed: int) -> list[tuple[float, float, float]]:
    """What a discount alone costs: for WoLF after ``--train-steps`` from ``seed``, A's
    exact percent won against the optimum of B's gamma-discounted +1/-1 return, for each
    gamma of ``--gammas`` (the best any challenger maximising that return can do)."""
    from keepout.learning.games.gridsoccer import GridSoccer, behaviour_table, soccer_config, train
    from keepout.learning.games.gridsoccer_exact import (
        best_response,
        discounted_best_response,
        induced_model,
        percent_won,
    )
    from keepout.learning.phc import PHCVariant, PolicyHillClimber

    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(np.random.default_rng(seed)), a, b, args.train_steps)
    table = behaviour_table(a)
    model, exact = induced_model(table), best_response(table).percent_won
    print(f"policy {seed}: exact best response leaves A {exact:.2f}%", flush=True)
    out = []
    for gamma in args.gammas:
        won = percent_won(model, discounted_best_response(table, gamma))
        out.append((gamma, won, (50.0 - won) / max(50.0 - exact, 1e-12)))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--game", choices=("goofspiel", "gridsoccer", "gridsoccer-discount"),
                        default="goofspiel",
                        help="gridsoccer-discount: no PPO; the exact optimum of the "
                             "discounted return for each of --gammas")
    parser.add_argument("--gammas", type=float, nargs="+",
                        default=[0.9, 0.95, 0.99, 0.995, 0.999, 0.9999])
    parser.add_argument("--cards", type=int, default=4)
    parser.add_argument("--variant", default="fast", choices=("wolf", "fast", "slow"))
    parser.add_argument("--seeds", type=int, default=1,
                        help="runs (grid soccer: policies x --ppo-seeds)")
    parser.add_argument("--ppo-seeds", type=int, default=1,
                        help="grid soccer: PPO seeds per frozen policy")
    parser.add_argument("--first-ppo-seed", type=int, default=0,
                        help="grid soccer: PPO seeds run from this one (add seeds to a run)")
    parser.add_argument("--spread", type=float, default=deep.GRIDSOCCER_SPREAD,
                        help="grid soccer: share of training games from a random state")
    parser.add_argument("--gamma", type=float, default=None,
                        help="grid soccer: PPO's discount (default deep.GRIDSOCCER's)")
    parser.add_argument("--encoding", choices=("state", "cells"),
                        default=deep.GRIDSOCCER_ENCODING,
                        help="grid soccer: PPO's observation (joint state or cells one-hot)")
    parser.add_argument("--train-games", type=int, default=20_000)
    parser.add_argument("--train-steps", type=int, default=200_000)
    parser.add_argument("--steps", type=int, nargs="+", default=[25_000, 50_000, 100_000])
    args = parser.parse_args()
    start = time.time()
    rows: dict[int, list[float]] = {}
    best: dict[int, dict[int, float]] = {}  # grid soccer: steps -> policy -> best share
    args.policies = args.seeds
    if args.game == "gridsoccer":
        args.seeds *= args.ppo_seeds
    for seed in range(args.seeds):
        run = {"goofspiel": goofspiel, "gridsoccer": gridsoccer,
               "gridsoccer-discount": discount_bound}[args.game]
        for steps, value, share in run(args, seed):
            rows.setdefault(steps, []).append(share)
            if args.game == "gridsoccer":
                kept = best.setdefault(steps, {})
                policy = seed % args.policies
                kept[policy] = max(kept.get(policy, -np.inf), share)
            print(f"seed {seed}, {'gamma' if args.game.endswith('discount') else 'PPO'} "
                  f"{steps}: value {value:+.4f}, share of exact "
                  f"{100 * share:.1f}% ({time.time() - start:.0f} s)", flush=True)
    for steps, shares in rows.items():
        print(f"{steps}: share of exact {sample(100 * np.array(shares))}, min "
              f"{100 * min(shares):.1f}%")
    for steps, by in best.items():  # a challenger searches: the best of its PPO seeds
        shares = np.array(list(by.values()))
        print(f"{steps}: best of {args.ppo_seeds} PPO seeds per policy, share of exact "
              f"{sample(100 * shares)}, min {100 * shares.min():.1f}%")


if __name__ == "__main__":
    main()
