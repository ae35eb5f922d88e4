"""A policy's entropy in numpy: the oracle for the entropy that
:func:`keepout.learning.policy.gibbs` computes with its probabilities."""

from __future__ import annotations

import numpy as np


def entropy(probabilities: np.ndarray) -> float:
    """Shannon entropy in nats (log(n) for the uniform policy over n actions)."""
    p = probabilities[probabilities > 0]
    return float(-(p * np.log(p)).sum())
