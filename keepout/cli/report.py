"""How ``train``, ``eval`` and ``challenge`` print their result: one success line in one
form, and the same facts as one JSON object with ``--json``.

The attacker's success rate is a proportion, so its interval is Wilson's score interval,
which stays inside [0, 1] (a normal interval around 0% or 100% leaves it).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

Z95 = 1.959963984540054


def add_json_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true",
                        help="print the result as one JSON object (no progress bar)")


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson's 95% score interval of a proportion ``successes / n``, within [0, 1]."""
    if n < 1:
        raise ValueError("a rate needs at least one trial")
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    # The interval holds p; rounding can leave p = 0 or 1 a hair outside it.
    return min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half))


def success(scored: int, trials: int) -> dict:
    """The attacker's success rate as ``--json`` gives it."""
    low, high = wilson(scored, trials)
    return {"rate": scored / trials, "low": low, "high": high, "scored": scored,
            "trials": trials}


def success_line(scored: int, trials: int) -> str:
    """``attacker success rate: 41.0% [36.3%, 45.9%] (95% Wilson interval; 123 of 300
    trials)``: the line every command prints."""
    s = success(scored, trials)
    return (f"attacker success rate: {s['rate']:.1%} [{s['low']:.1%}, {s['high']:.1%}] "
            f"(95% Wilson interval; {scored} of {trials} trials)")


def estimate(value) -> dict:
    """An ``Estimate`` (mean ± 95% half-width) as ``--json`` gives it."""
    return {"mean": value.mean, "half_width": value.half_width, "n": value.n}


def emit(args: argparse.Namespace, lines: list[str], data: dict) -> None:
    """``lines`` for people, or ``data`` as one JSON object with ``--json``."""
    if getattr(args, "json", False):
        print(json.dumps(data, default=lambda v: str(v) if isinstance(v, Path) else v.__dict__,
                         sort_keys=True))
    else:
        print("\n".join(lines))
