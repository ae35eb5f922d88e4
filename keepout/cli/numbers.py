"""Numeric option types for the commands: finite, in range, or a one-line error naming the
option (argparse adds ``argument --seconds:``), before anything is built or written.

``float("nan")`` and ``float("inf")`` parse, and a NaN compares false with everything, so
a bare ``type=float`` lets them through to code that fails far from the option.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable


def _number(kind: type, test: Callable[[float], bool], expected: str) -> Callable[[str], float]:
    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {expected}, got {text!r}") from None
        if not math.isfinite(value) or not test(value):
            raise argparse.ArgumentTypeError(f"must be {expected}, got {text!r}")
        return value

    parse.__name__ = expected
    return parse


#: Any finite real number.
finite = _number(float, lambda x: True, "a finite number")
#: Finite and > 0 (durations, radii, ratios).
positive = _number(float, lambda x: x > 0, "a positive finite number")
#: Finite and >= 0 (noise, latency).
non_negative = _number(float, lambda x: x >= 0, "a non-negative finite number")
#: A probability of something failing, in [0, 1).
probability = _number(float, lambda x: 0 <= x < 1, "a probability in [0, 1)")
#: A count of at least 1 (trials, steps, runs).
count = _number(int, lambda n: n >= 1, "a whole number, at least 1")
#: A count that may be 0 (recordings, retries).
count0 = _number(int, lambda n: n >= 0, "a whole number, at least 0")
#: A random seed (numpy's SeedSequence takes non-negative integers).
seed = _number(int, lambda n: n >= 0, "a non-negative whole number (a seed)")


def at_least(low: int) -> Callable[[str], float]:
    """A whole number of at least ``low`` (cards per suit)."""
    return _number(int, lambda n: n >= low, f"a whole number, at least {low}")
