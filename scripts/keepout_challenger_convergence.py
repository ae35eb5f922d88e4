"""Whether keepout's two challengers have converged at the sizes Figure 6.8's sweep used:
one self-play policy (``--variant``, seed ``--seed``), each side challenged by the GraWoLF
challenger at each of ``--grawolf-trials`` and by PPO at each of ``--deep-steps``, every
challenger evaluated over ``--eval-trials`` trials. A challenger has converged when a
longer training no longer moves the value it holds the policy to (an attacker's is the
lowest, a defender's the highest). Each kind trains once, to its largest size, and is
evaluated at every size on the way (a GraWoLF run resumed from its checkpoint, a PPO
checkpoint at a whole number of rollouts: both what a run of that length ends with). Same
seeds as ``scripts/keepout_robustness.py``'s run ``--seed``, so its sizes there reproduce
that run's values; an empty ``--grawolf-trials`` or ``--deep-steps`` skips that kind.

    PYTHONPATH=. python scripts/keepout_challenger_convergence.py --side attacker \\
        --grawolf-trials 2000 6000 --deep-steps 32768 98304
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from keepout_robustness import SIDES, VARIANTS, grawolf_values  # noqa: E402


def positive_sizes(values: list[int], name: str) -> list[int]:
    if any(v < 1 for v in values):
        raise SystemExit(f"keepout_challenger_convergence: {name} must be at least 1, "
                         f"got {values}")
    return sorted(set(values))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--variant", choices=VARIANTS, default="wolf")
    parser.add_argument("--seed", type=int, default=0, help="the sweep's run number")
    parser.add_argument("--side", choices=(*SIDES, "both"), default="both")
    parser.add_argument("--train-trials", type=int, default=2000)
    parser.add_argument("--grawolf-trials", type=int, nargs="*", default=[2000, 6000])
    parser.add_argument("--deep-steps", type=int, nargs="*", default=[32768, 98304])
    parser.add_argument("--eval-trials", type=int, default=200)
    args = parser.parse_args(argv)
    grawolf_sizes = positive_sizes(args.grawolf_trials, "--grawolf-trials")
    deep_sizes = positive_sizes(args.deep_steps, "--deep-steps")
    positive_sizes([args.train_trials, args.eval_trials], "--train-trials/--eval-trials")

    from keepout.learning import deep
    from keepout.task.training import Run, TrainConfig

    start = time.time()
    sides = SIDES if args.side == "both" else (args.side,)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        summary = Run(TrainConfig(attacker=args.variant, defender=args.variant,
                                  trials=args.train_trials, seed=args.seed,
                                  checkpoint_every=args.train_trials),
                      folder / "selfplay").train()
        print(f"{args.variant} self-play {args.train_trials} trials, seed {args.seed} "
              f"({time.time() - start:.0f} s)", flush=True)
        for side in sides:
            policy = summary.policies[side].resolve()
            if grawolf_sizes:
                values = grawolf_values(policy, side, grawolf_sizes, args.eval_trials,
                                        1000 + args.seed, folder / f"grawolf-{side}")
                for trials, value in values.items():
                    print(f"{side}: GraWoLF challenger {trials} trials: {value:+.4f} "
                          f"({time.time() - start:.0f} s)", flush=True)
            if deep_sizes:
                verdicts = deep.keepout_challenger_checkpoints(
                    str(policy), side, deep_sizes, args.eval_trials, 1000 + args.seed)
                for steps, verdict in verdicts.items():
                    print(f"{side}: PPO challenger {steps} decisions: "
                          f"{verdict.returns.mean():+.4f} ({time.time() - start:.0f} s)",
                          flush=True)


if __name__ == "__main__":
    main()
