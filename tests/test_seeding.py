"""The spawned generators (:mod:`keepout.seeding`) are numpy's own, bit for bit:
``default_rng`` of each child of ``SeedSequence(seed).spawn(n)``, for single ints, small
and past 32 and 64 bits, and lists of them (the trainer's ``[seed, k]``), compiled and
as plain Python; any other seed goes through numpy, which names a bad one."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from keepout.seeding import spawned_generators

ROOT = Path(__file__).resolve().parents[1]
SEEDS = [0, 1, 7, 2**32 - 1, 2**32, 2**40 + 5, 2**70 + 3, [0, 0], [0, 7], (3, 1),
         [5, 123456], [2**33, 1, 2, 3], [1, 2, 3, 4, 5], [0, 2**64 - 1], [], np.int64(4)]


def numpy_generators(seed: object, n: int) -> list[np.random.Generator]:
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n)]


def states(generators: list[np.random.Generator]) -> list[dict]:
    return [g.bit_generator.state for g in generators]


def test_the_spawned_generators_are_numpys():
    rng = np.random.default_rng(1)
    seeds = SEEDS + [[int(a), int(b)] for a, b in rng.integers(0, 2**31, size=(100, 2))]
    for seed in seeds:
        for n in (1, 6):
            mine, theirs = spawned_generators(seed, n), numpy_generators(seed, n)
            assert states(mine) == states(theirs), seed
    a, b = spawned_generators([0, 7], 6)[3], numpy_generators([0, 7], 6)[3]
    assert np.array_equal(a.random(100), b.random(100))  # and they draw the same numbers
    assert np.array_equal(a.standard_normal(50), b.standard_normal(50))


@pytest.mark.parametrize("seed", [-1, [3, -2], 1.5])
def test_a_bad_seed_is_numpys_error(seed):
    with pytest.raises((ValueError, TypeError)):
        spawned_generators(seed, 6)


def test_as_plain_python_the_same_generators():
    code = ("import numpy as np, numba; from keepout.seeding import spawned_generators; "
            "assert numba.config.DISABLE_JIT; "
            "print([g.bit_generator.state['state'] for s in ([0, 7], 2**40 + 5, [9, 2**33]) "
            "for g in spawned_generators(s, 6)])")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-W", "error", "-c", code], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    expected = [g.bit_generator.state["state"] for s in ([0, 7], 2**40 + 5, [9, 2**33])
                for g in numpy_generators(s, 6)]
    assert done.stdout.strip() == str(expected)
