"""Benchmark the learning core: GraWoLF step cost, tile coding, acting, goofspiel games/s.

    python scripts/bench_learning.py [--steps 20000] [--games 500]

One "step" is one decision of the keepout learner: ``act`` on 7 actions x 16 active tiles
(which learns from the previous step) plus the ``observe`` that reports its reward and
duration — the whole per-decision cost in the robot loop, excluding tile coding, which is
timed separately. The step and the tile coder are timed twice: compiled (the default) and
with the numpy reference they are tested against. Reports the best of five repeats, in
microseconds; on a machine shared with other work, expect run-to-run spread.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

import numpy as np

from keepout.learning import (
    GibbsPolicy,
    GraWoLF,
    TileCoder,
    TilingGroup,
    UniformPolicy,
    goofspiel_config,
    keepout_config,
)
from keepout.learning.games.goofspiel import goofspiel_coder, play_agents

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))  # the numpy oracle
from oracles.grawolf import NumpyGraWoLF  # noqa: E402
from oracles.tiles import numpy_tiles  # noqa: E402


def best_of(repeats: int, fn: Callable[[], object]) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def bench_step(steps: int, table_size: int, fast: bool) -> float:
    learner = (GraWoLF if fast else NumpyGraWoLF)(keepout_config(table_size))
    rng = np.random.default_rng(0)
    features = [rng.integers(0, table_size, size=(7, 16)) for _ in range(256)]

    def run() -> None:
        learner.begin_episode()
        for i in range(steps):
            learner.act(features[i % 256], rng)
            done = i % 100 == 99  # 10 s trials of 0.1 s decisions
            learner.observe(0.0, 0.1, done=done)
            if done:
                learner.begin_episode()

    run()  # warm up
    return best_of(5, run) / steps * 1e6


def bench_tiles(calls: int, fast: bool) -> float:
    coder = TileCoder([TilingGroup(tuple(range(8)), (0.8,) * 4 + (1.6,) * 3 + (3.0,), 16)],
                      2**20)
    points = np.random.default_rng(0).normal(size=(7, 8))
    tiles = coder.tiles if fast else partial(numpy_tiles, coder)
    tiles(points)  # warm up
    return best_of(5, lambda: [tiles(points) for _ in range(calls)]) / calls * 1e6


def bench_act(calls: int, table_size: int, policy: GibbsPolicy | UniformPolicy) -> float:
    rng = np.random.default_rng(0)
    features = [rng.integers(0, table_size, size=(7, 16)) for _ in range(256)]

    def run() -> None:
        for i in range(calls):
            policy.act(features[i % 256], rng)

    run()  # warm up
    return best_of(5, run) / calls * 1e6


def bench_goofspiel(n: int, games: int) -> float:
    coder = goofspiel_coder(n)
    one, two = GraWoLF(goofspiel_config(coder.table_size)), GraWoLF(
        goofspiel_config(coder.table_size))
    rng = np.random.default_rng(0)
    seconds = best_of(3, lambda: [play_agents(n, one, two, coder, rng) for _ in range(games)])
    return games / seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--games", type=int, default=500)
    parser.add_argument("--table-size", type=int, default=2**20)
    args = parser.parse_args()
    steps, table = args.steps, args.table_size
    print(f"GraWoLF step (7 actions x 16 tiles, lambda 0.5): "
          f"{bench_step(steps, table, True):.1f} us compiled, "
          f"{bench_step(steps // 4, table, False):.1f} us numpy reference")
    print(f"tile coding (7 points x 8 dims, 16 tilings): "
          f"{bench_tiles(steps, True):.1f} us compiled, "
          f"{bench_tiles(steps // 4, False):.1f} us numpy reference")
    theta = np.random.default_rng(1).normal(size=table)
    print(f"act, 7 actions x 16 tiles: "
          f"{bench_act(steps, table, GibbsPolicy(theta, 0.05)):.1f} us frozen Gibbs policy, "
          f"{bench_act(steps, table, UniformPolicy()):.1f} us uniform policy")
    for n in (4, 8, 13):
        print(f"goofspiel n={n:2d} self-play (both learning, tiles included): "
              f"{bench_goofspiel(n, args.games):.0f} games/s")


if __name__ == "__main__":
    main()
