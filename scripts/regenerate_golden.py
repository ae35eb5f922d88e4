#!/usr/bin/env python3
"""Rewrite the golden training run under ``tests/golden/`` (run on purpose, after a change
meant to alter the trials; then commit the two files with that change).

Usage: ``python scripts/regenerate_golden.py`` (from the repository root; a few seconds,
plus numba's first compilation).
"""

from __future__ import annotations

import json
import tempfile

from keepout.task.golden import (
    GOLDEN_DIR,
    GOLDEN_LOG,
    GOLDEN_SUMMARY,
    golden_config,
    run_golden,
    where_made,
)


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        records, digests = run_golden(folder)
    GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
    GOLDEN_LOG.write_text("".join(json.dumps(record) + "\n" for record in records))
    summary = {"config": golden_config().to_dict(), "policies": digests,
               "made_with": where_made()}
    GOLDEN_SUMMARY.write_text(json.dumps(summary, indent=2) + "\n")
    scored = sum(r["outcome"] == "scored" for r in records)
    print(f"{len(records)} trials ({scored} scored) written to {GOLDEN_LOG}; "
          f"policies {', '.join(f'{s} {d[:12]}' for s, d in digests.items())}")


if __name__ == "__main__":
    main()
