"""A short hash of one training trial, written on its line of ``trials.jsonl``.

Two logs of the same run agree line for line exactly while the two machines (or versions)
compute the same bits; the first line whose hash differs is the first trial that did not
(``scripts/compare_logs.py`` prints it). The hash covers what the trial did (outcome, exact
duration, discounted reward, decisions, mean entropies), where the robots ended (MuJoCo's
true poses, to the bit) and each learner's :meth:`~keepout.learning.GraWoLF.fingerprint`:
a few microseconds a trial, where hashing the learners' tables would take milliseconds.
"""

from __future__ import annotations

import hashlib

import numpy as np

from keepout.learning.policy import Learner as Player
from keepout.task.trial import SIDES, TrialResult

HASH_CHARS = 16  # hex characters: 64 bits


def trial_hash(result: TrialResult, poses: np.ndarray, players: dict[str, Player]) -> str:
    """Hex digest of ``result``, the final true ``poses`` and each learning player's state."""
    digest = hashlib.blake2b(digest_size=HASH_CHARS // 2)
    digest.update(result.outcome.value.encode())
    digest.update(np.array([result.duration, result.attacker_return]
                           + [result.mean_entropy[side] for side in SIDES]).tobytes())
    digest.update(np.array([result.decisions[side] for side in SIDES], np.int64).tobytes())
    digest.update(np.ascontiguousarray(poses, dtype=np.float64).tobytes())
    for side in SIDES:
        fingerprint = getattr(players[side], "fingerprint", None)
        if fingerprint is not None:
            digest.update(side.encode())
            digest.update(fingerprint())
    return digest.hexdigest()
