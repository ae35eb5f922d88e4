"""A seed's spawned generators, ``default_rng`` of each child of numpy's
``SeedSequence(seed).spawn(n)``, bit for bit, with the children's hash in one compiled call.

A keepout trial draws from six such generators. numpy builds each child as a
``SeedSequence`` and hashes its state in Python-facing code, some 80 us a generator: half a
millisecond of every trial, more than a frame's physics. A child's state is a fixed hash of
the seed's 32-bit words and the child's index (numpy's ``SeedSequence``, after Melissa
O'Neill's ``seed_seq``: a pool of four words), so :func:`spawned_words` hashes every child in
one call and :func:`spawned_generators` seeds each PCG64 with its words. The tests hold the
generators to numpy's own for many seeds, compiled and as plain Python.
"""

from __future__ import annotations

from collections.abc import Sequence

import numba
import numpy as np
from numpy.random.bit_generator import ISeedSequence

_MASK = 0xFFFFFFFF
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875  # the pool's mixing
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED  # the state's words
_MIX_L, _MIX_R = 0xCA01F9DD, 0x4973F715
_POOL = 4  # numpy's default pool size, in 32-bit words
_STATE_WORDS = 8  # PCG64 takes four 64-bit words: eight 32-bit ones


@numba.njit(cache=True)
def _hashmix(value: int, constant: int) -> tuple[int, int]:
    """numpy's ``hashmix``: the value hashed and the running constant after it. Every
    product is masked to 32 bits at once (compiled, in int64, whose wrap the mask drops)."""
    value ^= constant
    constant = (constant * _MULT_A) & _MASK
    value = (value * constant) & _MASK
    return value ^ (value >> 16), constant


@numba.njit(cache=True)
def _mix(x: int, y: int) -> int:
    result = (_MIX_L * x - _MIX_R * y) & _MASK
    return result ^ (result >> 16)


@numba.njit(cache=True)
def spawned_words(words: np.ndarray, first: int, n: int) -> np.ndarray:
    """``(n, 8)`` uint32: ``generate_state(8)`` of children ``first .. first + n - 1`` of a
    ``SeedSequence`` whose entropy is ``words`` (uint32, as numpy coerces the seed):
    each child's entropy is the words, padded with zeros to the pool, then its index."""
    m = words.shape[0]
    run = max(m, _POOL)
    entropy = np.zeros(run + 1, dtype=np.int64)
    for i in range(m):
        entropy[i] = words[i]
    out = np.empty((n, _STATE_WORDS), dtype=np.uint32)
    pool = np.empty(_POOL, dtype=np.int64)
    for c in range(n):
        entropy[run] = first + c
        constant = _INIT_A
        for i in range(_POOL):  # run + 1 > _POOL: every pool word takes an entropy word
            pool[i], constant = _hashmix(int(entropy[i]), constant)
        for i_src in range(_POOL):
            for i_dst in range(_POOL):
                if i_src != i_dst:
                    hashed, constant = _hashmix(int(pool[i_src]), constant)
                    pool[i_dst] = _mix(int(pool[i_dst]), hashed)
        for i_src in range(_POOL, run + 1):
            for i_dst in range(_POOL):
                hashed, constant = _hashmix(int(entropy[i_src]), constant)
                pool[i_dst] = _mix(int(pool[i_dst]), hashed)
        constant = _INIT_B
        for i in range(_STATE_WORDS):
            value = int(pool[i % _POOL]) ^ constant
            constant = (constant * _MULT_B) & _MASK
            value = (value * constant) & _MASK
            out[c, i] = value ^ (value >> 16)
    return out


class _Words:
    """A child's state words, handed to ``PCG64`` as its seed sequence (numpy's
    ``ISeedSequence``: PCG64 asks it for four 64-bit words once)."""

    def __init__(self, state: np.ndarray) -> None:
        self.state = state

    def generate_state(self, n_words: int, dtype: object = np.uint32) -> np.ndarray:
        if n_words != len(self.state) or np.dtype(dtype) != np.uint64:
            raise ValueError(f"these words seed a PCG64 only (4 uint64), not {n_words} {dtype}")
        return self.state.copy()


ISeedSequence.register(_Words)


def _seed_words(seed: object) -> np.ndarray | None:
    """A non-negative int, or a list or tuple of them, as numpy coerces it to uint32 words
    (each int lowest word first); None for any other seed."""
    values = seed if isinstance(seed, (list, tuple)) else [seed]
    words: list[int] = []
    for value in values:
        if type(value) is not int or value < 0:
            return None
        words.append(value & _MASK)
        value >>= 32
        while value:
            words.append(value & _MASK)
            value >>= 32
    return np.array(words, dtype=np.uint32)


def spawned_generators(seed: int | Sequence[int], n: int) -> list[np.random.Generator]:
    """``[np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n)]``, the
    same generators bit for bit, for a non-negative int seed or a list of them (any other
    seed goes through numpy's own spawn, which also names a bad one)."""
    words = _seed_words(seed)
    if words is None or len(words) == 0:
        return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n)]
    states = spawned_words(words, 0, n).astype("<u4").view("<u8").astype(np.uint64)
    return [np.random.Generator(np.random.PCG64(_Words(row))) for row in states]
