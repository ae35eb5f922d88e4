"""A seeded 5 v 5 match's fingerprint: to hold a change that should not alter play to the bit.

Runs the default line-up for ``--seconds`` simulated seconds per seed and hashes every
decision's orders and statuses and the final MuJoCo state; run it on two versions (from
each one's worktree root) and compare the lines.

    PYTHONPATH=. python scripts/match_fingerprint.py [--seconds 8] [--decision-frames 1]
"""

from __future__ import annotations

import argparse
import hashlib

from keepout.cli.soccer import team_tactics
from keepout.soccer.match import Match

_ORDER_FIELDS = ("x", "y", "heading", "vx", "vy", "omega", "kick_speed", "dribble")


def fingerprint(seed: int, seconds: float, decision_frames: int) -> str:
    """The hash of one seeded match's decisions and final state (16 hex digits)."""
    match = Match(team_tactics("5"), team_tactics("5"), seed=seed, seconds=seconds + 5,
                  decision_frames=decision_frames)
    h = hashlib.sha256()
    while match.world.time < seconds:
        match.step()
        for order in match.orders:
            values = [getattr(order, name) for name in _ORDER_FIELDS]
            h.update(repr((order.mode, *[None if v is None else float(v)
                                         for v in values])).encode())
        h.update(repr([status.value for status in match.statuses]).encode())
    h.update(match.world.data.qpos.tobytes())
    h.update(match.world.data.qvel.tobytes())
    return h.hexdigest()[:16]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=8.0)
    parser.add_argument("--decision-frames", type=int, default=1)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    args = parser.parse_args()
    if args.seconds <= 0:
        parser.error(f"--seconds must be > 0, got {args.seconds}")
    for seed in args.seeds:
        print(f"seed {seed}, decisions every {args.decision_frames} frame(s), "
              f"{args.seconds:g} s: {fingerprint(seed, args.seconds, args.decision_frames)}")


if __name__ == "__main__":
    main()
