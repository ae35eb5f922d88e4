"""The same kernels as plain Python: a short keepout run and a short 1 v 1 soccer match
with the ball, their states saved to an ``.npz``. ``tests/engine/test_plain_python.py``
runs it with ``NUMBA_DISABLE_JIT=1`` in a subprocess (every kernel, the bundles, MuJoCo's
step, ruckig's bridge and the referee as Python: :mod:`keepout.compiled`) and compares it
with the same runs compiled.

Usage: ``python tests/oracles/plain_python.py OUT.npz [TRIALS] [SOCCER_DECISIONS]``.
"""

from __future__ import annotations

import sys
import warnings

import numpy as np


def keepout_run(trials: int) -> dict[str, np.ndarray]:
    """``trials`` WoLF v. WoLF keepout trials (learning): each trial's outcome and length,
    and after each the true poses, velocities, both trackers' means and the learners'
    weights."""
    from keepout.task.config import KeepoutConfig
    from keepout.task.players import make_player
    from keepout.task.trial import SIDES, KeepoutMatch

    config = KeepoutConfig()
    match = KeepoutMatch(config)
    players = {side: make_player("wolf", side, config) for side in SIDES}
    out: dict[str, list] = {"outcomes": [], "durations": [], "qpos": [], "qvel": [],
                            "means": [], "weights": []}
    for seed in range(trials):
        result = match.run_trial(players, seed)
        out["outcomes"].append(result.outcome.value)
        out["durations"].append(result.duration)
        out["qpos"].append(match.world.qpos.copy())
        out["qvel"].append(match.world.data.qvel.copy())
        out["means"].append(np.concatenate([match.agents[s].tracker.means[:2].ravel()
                                            for s in SIDES]))
        out["weights"].append(np.concatenate([np.concatenate([players[s].w, players[s].theta])
                                            for s in SIDES]))
    return {f"keepout_{k}": np.array(v) for k, v in out.items()}


def soccer_run(decisions: int) -> dict[str, np.ndarray]:
    """A 1 v 1 match with the ball (an attacker against a goalie) for ``decisions`` frames:
    the true poses and ball, every robot's tracker means and ball view, after each."""
    from keepout.soccer.match import Match

    match = Match(["shoot Aim"], ["goalie"], seed=4, seconds=60.0)
    qpos, means, balls = [], [], []
    for _ in range(decisions):
        match.step()
        qpos.append(match.world.qpos.copy())
        means.append(np.concatenate([c.tracker.means[:2].ravel() for c in match.controllers]))
        balls.append(match.engine.ball_means.copy())
    return {"soccer_qpos": np.array(qpos), "soccer_means": np.array(means),
            "soccer_balls": np.array(balls), "soccer_kicks": match.world.kicks.copy()}


def runs(trials: int, decisions: int) -> dict[str, np.ndarray]:
    """Both runs' arrays, by name."""
    return {**keepout_run(trials), **(soccer_run(decisions) if decisions else {})}


def main(argv: list[str]) -> None:
    import numba

    warnings.simplefilter("ignore", RuntimeWarning)  # the tile hash's uint64 wrap, as Python
    trials = int(argv[2]) if len(argv) > 2 else 3
    decisions = int(argv[3]) if len(argv) > 3 else 60
    np.savez(argv[1], plain=numba.config.DISABLE_JIT, **runs(trials, decisions))


if __name__ == "__main__":
    main(sys.argv)
