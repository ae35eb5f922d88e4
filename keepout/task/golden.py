"""The golden training run: a short default WoLF v. WoLF run whose every trial and final
policies are stored under ``tests/golden/`` and compared bit for bit by the tests, so that
a change to any layer that alters a trial (physics, camera, tracker, control, learning, the
trial loop) shows, even one that the compiled and the reference paths share.

``python scripts/regenerate_golden.py`` rewrites the stored files on purpose (after a change
meant to alter the trials); the test's failure message names the first trial that differs.
"""

from __future__ import annotations

import hashlib
import json
import platform
from pathlib import Path

from keepout.learning.grawolf import CHECKPOINT_FORMAT
from keepout.learning.persistence import load_checkpoint
from keepout.task.training import Run, TrainConfig, read_log

GOLDEN_DIR = Path(__file__).resolve().parents[2] / "tests" / "golden"
GOLDEN_LOG = GOLDEN_DIR / "trials.jsonl"
GOLDEN_SUMMARY = GOLDEN_DIR / "summary.json"
REGENERATE = "python scripts/regenerate_golden.py"


def golden_config() -> TrainConfig:
    """The default training run, cut to 200 trials (a few seconds)."""
    return TrainConfig(trials=200, seed=0, checkpoint_every=100)


def policy_digest(path: str | Path) -> str:
    """SHA-256 of a saved learner's arrays and counters (not of the file: zip headers vary)."""
    header, arrays = load_checkpoint(path, CHECKPOINT_FORMAT)
    digest = hashlib.sha256()
    for name in sorted(arrays):
        array = arrays[name]
        digest.update(f"{name}:{array.dtype.str}:{array.shape}".encode())
        digest.update(array.tobytes())
    counters = {key: header[key] for key in ("updates", "winning_updates", "log_keep")}
    digest.update(json.dumps(counters, sort_keys=True).encode())
    return digest.hexdigest()


def run_golden(folder: str | Path) -> tuple[list[dict], dict[str, str]]:
    """Train the golden run in ``folder`` (empty); returns its log records and the digests
    of its final policies."""
    summary = Run(golden_config(), folder).train()
    digests = {side: policy_digest(path) for side, path in sorted(summary.policies.items())}
    return read_log(Path(folder) / "trials.jsonl"), digests


def where_made() -> dict:
    """The software and processor a golden run was made with (for the reader, not compared)."""
    import mujoco
    import numba
    import numpy

    return {"python": platform.python_version(), "numpy": numpy.__version__,
            "numba": numba.__version__, "mujoco": mujoco.__version__,
            "machine": platform.machine(), "processor": _cpu_model()}


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def first_difference(got: list[dict], want: list[dict]) -> str | None:
    """A sentence naming the first trial whose record differs, or None when all agree."""
    for k, (a, b) in enumerate(zip(got, want, strict=False)):
        if a != b:
            fields = sorted(key for key in set(a) | set(b) if a.get(key) != b.get(key))
            return (f"trial {k} differs first (fields {', '.join(fields)}): got {a}, "
                    f"stored {b}")
    if len(got) != len(want):
        return f"{len(got)} trials, {len(want)} stored"
    return None
