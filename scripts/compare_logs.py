#!/usr/bin/env python3
"""Name the first trial at which two training logs (``trials.jsonl``) differ, by their
per-trial hashes (lines written before the hash existed are compared whole).

Usage: ``python scripts/compare_logs.py runs/a/trials.jsonl runs/b/trials.jsonl``.
Exit status 0 when they agree over the trials both hold, 1 when they differ.
"""

from __future__ import annotations

import argparse
import sys

from keepout.task.golden import first_difference
from keepout.task.training import read_log


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first")
    parser.add_argument("second")
    args = parser.parse_args()
    a, b = read_log(args.first), read_log(args.second)
    n = min(len(a), len(b))
    difference = first_difference(a[:n], b[:n])
    if difference is None:
        print(f"the first {n} trials agree ({len(a)} and {len(b)} in the logs)")
        return 0
    print(difference)
    return 1


if __name__ == "__main__":
    sys.exit(main())
