"""The golden training run: 200 default trials and the final policies, bit for bit as
stored (``keepout.task.golden``). A change that alters any trial fails here; regenerate on
purpose with ``python scripts/regenerate_golden.py`` and commit the new files."""

from __future__ import annotations

import json

from keepout.task.golden import (
    GOLDEN_LOG,
    GOLDEN_SUMMARY,
    REGENERATE,
    first_difference,
    golden_config,
    run_golden,
)
from keepout.task.training import read_log


def test_the_golden_run_is_unchanged_to_the_bit(tmp_path):
    stored = json.loads(GOLDEN_SUMMARY.read_text())
    assert stored["config"] == golden_config().to_dict(), (
        f"the golden run's settings changed; if on purpose, run {REGENERATE}")
    records, digests = run_golden(tmp_path)
    difference = first_difference(records, read_log(GOLDEN_LOG))
    made = stored["made_with"]
    assert difference is None, (
        f"the golden trials changed: {difference}. Stored with {made}. If the change is "
        f"meant (physics, learning, the trial loop), run {REGENERATE} and commit tests/golden/")
    assert digests == stored["policies"], (
        f"the trials match but the final policies differ; if meant, run {REGENERATE}")
