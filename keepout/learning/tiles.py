"""Hashed tile coding (§6.2.4): continuous or integer inputs to a few active table indices.

Each group of input dimensions is covered by ``tilings`` offset grids; a point lies in one
tile of each grid, and each tile is hashed into a table of fixed size. Tilings are offset
by the asymmetric displacement (1, 3, 5, ...) of Miller and Glanz, so the offsets are not
all along the diagonal. The hash is a multiply-add over the integer tile coordinates with
constants drawn from splitmix64 of a seed, followed by the splitmix64 finalizer: pure
integer arithmetic, so the same point gives the same tiles in every process, whatever
Python's per-process hash seed.

:meth:`TileCoder.tiles` runs at every decision of every robot, so it is a numba kernel;
The numpy original, which the tests hold the kernel to index for index, is
``tests/oracles/tiles.py``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np

_MASK64 = (1 << 64) - 1
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)


def _splitmix64_stream(seed: int, count: int) -> list[int]:
    """``count`` 64-bit values of the splitmix64 generator, in pure Python (version-proof)."""
    out = []
    state = seed & _MASK64
    for _ in range(count):
        state = (state + 0x9E3779B97F4A7C15) & _MASK64
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
        out.append(z ^ (z >> 31))
    return out


@numba.njit(cache=True)
def tiles_kernel(x: np.ndarray, ints: np.ndarray, floats: np.ndarray, words: np.ndarray,
                  table_size: np.uint64) -> np.ndarray:
    """:meth:`TileCoder.tiles` for ``(n_points, n_dims)`` input, point by point.

    Every group's plan is concatenated into one array per dtype (fewer arguments: each costs
    time at every call): ``ints`` is ``[n_groups, dim_start, tiling_start, dims]``, group
    ``g`` owning dimension entries ``dim_start[g]:dim_start[g + 1]`` and tilings
    ``tiling_start[g]:tiling_start[g + 1]``; ``floats`` is ``[inv_widths, offsets]``, the
    offsets of a group stored dimension-major so the loop over tilings runs along memory;
    ``words`` is ``[multipliers, bases]``. The float operations and the wrapping uint64
    arithmetic are the numpy oracle's (``tests/oracles/tiles.py``), element by element, so
    the indices are identical.
    """
    n_groups = ints[0]
    dim_start, tiling_start = ints[1:n_groups + 2], ints[n_groups + 2:2 * n_groups + 3]
    dims = ints[2 * n_groups + 3:]
    inv_widths, offsets = floats[:dims.size], floats[dims.size:]
    multipliers, bases = words[:dims.size], words[dims.size:]
    power_of_two = table_size & (table_size - np.uint64(1)) == 0  # then % is a mask
    out = np.empty((x.shape[0], bases.size), dtype=np.int64)
    h = np.empty(bases.size, dtype=np.uint64)
    for p in range(x.shape[0]):
        o = 0
        for g in range(n_groups):
            hg = h[tiling_start[g]:tiling_start[g + 1]]  # views from 0, so the loop vectorizes
            hg[:] = bases[tiling_start[g]:tiling_start[g + 1]]
            for j in range(dim_start[g], dim_start[g + 1]):
                scaled = x[p, dims[j]] * inv_widths[j]
                multiplier = multipliers[j]
                row = offsets[o:o + hg.size]
                for k in range(hg.size):
                    hg[k] += np.uint64(np.int64(np.floor(scaled + row[k]))) * multiplier
                o += hg.size
        for k in range(bases.size):  # the splitmix64 finalizer of _finalize
            z = (h[k] ^ (h[k] >> np.uint64(30))) * _M1
            z = (z ^ (z >> np.uint64(27))) * _M2
            z ^= z >> np.uint64(31)
            out[p, k] = z & (table_size - np.uint64(1)) if power_of_two else z % table_size
    return out


@dataclass(frozen=True)
class TilingGroup:
    """Dimensions tiled together.

    Attributes:
        dims: indices into the input vector that this group tiles jointly.
        widths: tile width per dimension, in the units of that input (m, m/s, cards...).
        tilings: number of offset grids; each contributes one active tile.
    """

    dims: tuple[int, ...]
    widths: tuple[float, ...]
    tilings: int

    def __post_init__(self) -> None:
        if len(self.dims) == 0 or len(self.dims) != len(self.widths):
            raise ValueError("a tiling group needs one width per dimension, and at least one")
        if self.tilings < 1:
            raise ValueError("a tiling group needs at least one tiling")
        if any(w <= 0 for w in self.widths):
            raise ValueError("tile widths must be positive")


class TileCoder:
    """Maps points to the indices of their active tiles in a hashed table.

    ``tiles(x)`` accepts any leading batch shape, e.g. ``(n_actions, n_dims)`` for the
    features of every action of one state, and returns ``(..., n_active)`` int64 indices in
    ``[0, table_size)``. Every point has exactly ``n_active`` (= total tilings) indices.
    ``plans`` holds each group's tiling plan ``(dims, inv_widths, offsets (tilings, dims),
    multipliers, bases)``; ``kernel_plan`` the same packed for :func:`tiles_kernel`.
    """

    def __init__(self, groups: Sequence[TilingGroup], table_size: int, seed: int = 0) -> None:
        if table_size < 1:
            raise ValueError("table_size must be positive")
        self.groups = tuple(groups)
        if not self.groups:
            raise ValueError("a tile coder needs at least one tiling group")
        self.table_size = int(table_size)
        self.seed = int(seed)
        self.n_dims = 1 + max(d for g in self.groups for d in g.dims)
        self.n_active = sum(g.tilings for g in self.groups)
        stream = iter(_splitmix64_stream(self.seed, sum(len(g.dims) + g.tilings for g in groups)))
        self.plans = []
        for group in self.groups:
            t = group.tilings
            k = np.arange(t, dtype=np.float64)[:, None]
            odd = 2.0 * np.arange(len(group.dims), dtype=np.float64)[None, :] + 1.0
            # Offset of tiling k along dimension j, in tile units: frac(k (2j + 1) / T).
            offsets = np.mod(k * odd / t, 1.0)
            multipliers = np.array([next(stream) | 1 for _ in group.dims], dtype=np.uint64)
            bases = np.array([next(stream) for _ in range(t)], dtype=np.uint64)
            inv_widths = 1.0 / np.asarray(group.widths, dtype=np.float64)
            self.plans.append((np.asarray(group.dims), inv_widths, offsets, multipliers, bases))
        # The same plans packed for the kernel (see tiles_kernel for the layout; ``.T`` puts
        # the offsets dimension-major and leaves the 1-D arrays as they are): compiled
        # callers pass ``tiles_kernel(points, *coder.kernel_plan)``.
        dims, inv_widths, offsets, multipliers, bases = (
            np.concatenate([np.ravel(plan[i].T) for plan in self.plans]) for i in range(5))
        dim_start = np.cumsum([0] + [len(g.dims) for g in self.groups])
        tiling_start = np.cumsum([0] + [g.tilings for g in self.groups])
        self.kernel_plan = (
            np.concatenate([[len(self.groups)], dim_start, tiling_start, dims]).astype(np.int64),
            np.concatenate([inv_widths, offsets]), np.concatenate([multipliers, bases]),
            np.uint64(self.table_size),
        )

    def tiles(self, x: np.ndarray | Sequence[float]) -> np.ndarray:
        """Active tile indices of the point(s) ``x`` (shape ``(..., n_dims)``)."""
        x = self._points(x)
        if x.ndim == 2:
            return tiles_kernel(x, *self.kernel_plan)
        flat = tiles_kernel(x.reshape(-1, self.n_dims), *self.kernel_plan)
        return flat.reshape(x.shape[:-1] + (self.n_active,))

    def _points(self, x: np.ndarray | Sequence[float]) -> np.ndarray:
        """``x`` as float64 points, or ``ValueError`` if their dimension is not ``n_dims``."""
        x = np.asarray(x, dtype=np.float64)
        if x.shape[-1:] != (self.n_dims,):
            raise ValueError(f"expected points with {self.n_dims} dimensions, got {x.shape}")
        return x

    def to_dict(self) -> dict:
        """JSON-ready description, to store beside a learner's checkpoint."""
        return {
            "table_size": self.table_size,
            "seed": self.seed,
            "groups": [
                {"dims": list(g.dims), "widths": list(g.widths), "tilings": g.tilings}
                for g in self.groups
            ],
        }

    @classmethod
    def from_dict(cls, spec: dict) -> TileCoder:
        """Inverse of :meth:`to_dict`."""
        groups = [
            TilingGroup(tuple(int(d) for d in g["dims"]), tuple(float(w) for w in g["widths"]),
                        int(g["tilings"]))
            for g in spec["groups"]
        ]
        return cls(groups, int(spec["table_size"]), int(spec["seed"]))
