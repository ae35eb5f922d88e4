"""Tile coding in numpy alone: the oracle for :func:`keepout.learning.tiles.tiles_kernel`
(what :meth:`TileCoder.tiles` runs), index for index, from the coder's public plans."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from keepout.learning.tiles import TileCoder

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)


def finalize(h: np.ndarray) -> np.ndarray:
    """splitmix64 finalizer on a uint64 array (wrapping arithmetic)."""
    h = (h ^ (h >> np.uint64(30))) * _M1
    h = (h ^ (h >> np.uint64(27))) * _M2
    return h ^ (h >> np.uint64(31))


def numpy_tiles(coder: TileCoder, x: np.ndarray | Sequence[float]) -> np.ndarray:
    """:meth:`TileCoder.tiles` in numpy alone: the definition the kernel is tested against."""
    x = np.asarray(x, dtype=np.float64)
    if x.shape[-1:] != (coder.n_dims,):
        raise ValueError(f"expected points with {coder.n_dims} dimensions, got {x.shape}")
    parts = []
    for dims, inv_widths, offsets, multipliers, bases in coder.plans:
        scaled = x[..., dims] * inv_widths  # (..., d)
        coords = np.floor(scaled[..., None, :] + offsets)  # (..., T, d)
        mixed = (coords.astype(np.int64).view(np.uint64) * multipliers).sum(
            axis=-1, dtype=np.uint64
        )
        parts.append(finalize(mixed + bases))
    hashed = np.concatenate(parts, axis=-1)
    return (hashed % np.uint64(coder.table_size)).astype(np.int64)
