"""Hashed tile coding: generalisation, determinism across processes, golden indices."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles.tiles import numpy_tiles

from keepout.learning.tiles import TileCoder, TilingGroup

SNIPPET = """
import json, numpy as np
from keepout.learning.tiles import TileCoder, TilingGroup
coder = TileCoder([TilingGroup((0, 1, 2), (0.8, 0.8, 1.6), 16), TilingGroup((2, 3), (1.0, 2.0), 4)],
                  table_size=1_000_003, seed=7)
pts = np.array([[0.1, -2.3, 0.7, 5.0], [10.0, 3.3, -0.2, 1.1]])
print(json.dumps(coder.tiles(pts).tolist()))
"""


def keepout_like() -> TileCoder:
    widths = (0.8,) * 4 + (1.6,) * 3 + (3.0,)
    return TileCoder([TilingGroup(tuple(range(8)), widths, 16)], table_size=2**20)


def test_shape_range_and_count():
    coder = keepout_like()
    x = np.random.default_rng(0).normal(size=(7, 8))
    tiles = coder.tiles(x)
    assert tiles.shape == (7, 16) and tiles.dtype == np.int64
    assert tiles.min() >= 0 and tiles.max() < 2**20
    assert coder.n_active == 16


def test_nearby_points_share_most_tiles_and_far_points_none():
    coder = keepout_like()
    rng = np.random.default_rng(1)
    for _ in range(20):
        x = rng.normal(size=8)
        near = x + 0.01
        far = x + 50.0
        shared_near = len(set(coder.tiles(x)) & set(coder.tiles(near)))
        shared_far = len(set(coder.tiles(x)) & set(coder.tiles(far)))
        assert shared_near >= 12
        assert shared_far == 0


def shared(coder: TileCoder, x: np.ndarray, y: np.ndarray) -> int:
    return len(set(coder.tiles(x)) & set(coder.tiles(y)))


def test_sharing_falls_off_with_distance_along_each_axis_as_the_offsets_say():
    """Along any one axis the 16 tilings are offset by m/16 tile (m = 0..15, Miller and
    Glanz's odd displacements hit every m once as 16 is a power of two). From a point on a
    tile corner (the origin), a move of +s tiles leaves tiling m's tile when m/16 >= 1 - s,
    so ceil(16 (1 - s)) tiles are shared; a move of -s keeps those with m/16 >= s, that is
    16 - ceil(16 s)."""
    coder = keepout_like()
    x = np.zeros(8)
    moves = (0.1, 0.3, 0.55, 0.8, 1.5)
    ahead, behind = (15, 12, 8, 4, 0), (14, 11, 7, 3, 0)
    for axis in range(8):
        width = coder.groups[0].widths[axis]
        for s, want_ahead, want_behind in zip(moves, ahead, behind, strict=True):
            step = np.eye(8)[axis] * s * width
            assert shared(coder, x, x + step) == want_ahead, (axis, s)
            assert shared(coder, x, x - step) == want_behind, (axis, s)


def test_a_diagonal_move_shares_what_both_axes_offsets_allow():
    """Half a tile along axes 0 and 1 at once: tiling k is kept when both its offsets,
    k/16 and 3k/16 mod 1, lie below 1/2, which holds for k = 0, 1, 2, 6, 7 alone (five
    tiles; offsets all along the diagonal would keep eight)."""
    coder = keepout_like()
    x = np.zeros(8)
    y = x.copy()
    y[:2] = 0.5 * np.array(coder.groups[0].widths[:2])
    assert shared(coder, x, y) == 5


def test_offsets_are_not_all_along_the_diagonal():
    # A uniform (diagonal) offset gives every dimension the same offset per tiling.
    offsets = keepout_like().plans[0][2]
    assert not np.allclose(offsets[:, 0], offsets[:, 1])
    assert len({tuple(np.round(row, 9)) for row in offsets}) == 16


def test_groups_are_tiled_separately():
    coder = TileCoder([TilingGroup((0,), (1.0,), 4), TilingGroup((1,), (1.0,), 4)], 10_007)
    a, b = coder.tiles([0.0, 0.0]), coder.tiles([0.0, 9.0])
    assert list(a[:4]) == list(b[:4])  # first group unchanged
    assert not set(a[4:]) & set(b[4:])


def test_integer_inputs_are_all_distinguished_when_tilings_exceed_width():
    # Goofspiel-style: width 4 cards, 8 tilings -> every integer value its own tile set.
    coder = TileCoder([TilingGroup((0,), (4.0,), 8)], 1_000_000)
    sets = [tuple(coder.tiles([v])) for v in range(1, 14)]
    assert len(set(sets)) == 13


def test_same_tiles_in_two_processes_with_different_hash_seeds():
    outputs = []
    for hash_seed in ("0", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        result = subprocess.run([sys.executable, "-c", SNIPPET], capture_output=True,
                                text=True, env=env, check=True)
        outputs.append(json.loads(result.stdout))
    assert outputs[0] == outputs[1]
    local = {}
    exec(SNIPPET.replace("print(json.dumps(coder.tiles(pts).tolist()))",
                         "out = coder.tiles(pts).tolist()"), local)
    assert local["out"] == outputs[0]


def test_golden_indices():
    # Regenerate only if the hash is changed on purpose (it invalidates every checkpoint).
    coder = TileCoder([TilingGroup((0, 1), (1.0, 0.5), 4)], table_size=1000, seed=3)
    assert coder.tiles([0.3, -1.2]).tolist() == [459, 568, 617, 628]
    assert numpy_tiles(coder, [0.3, -1.2]).tolist() == [459, 568, 617, 628]


def test_round_trip_through_dict():
    coder = TileCoder([TilingGroup((0, 2), (0.5, 2.0), 3), TilingGroup((1,), (1.0,), 2)], 999, 5)
    again = TileCoder.from_dict(json.loads(json.dumps(coder.to_dict())))
    x = np.random.default_rng(2).normal(size=(5, 3))
    assert np.array_equal(coder.tiles(x), again.tiles(x))


def test_bad_input_raises():
    coder = keepout_like()
    with pytest.raises(ValueError):
        coder.tiles(np.zeros(7))
    with pytest.raises(ValueError):
        coder.tiles(np.zeros((7, 9)))
    with pytest.raises(ValueError):
        TilingGroup((0, 1), (1.0,), 4)


@st.composite
def coders(draw) -> TileCoder:
    n_dims = draw(st.integers(1, 6))
    groups = []
    for _ in range(draw(st.integers(1, 3))):
        dims = draw(st.lists(st.integers(0, n_dims - 1), min_size=1, max_size=4, unique=True))
        widths = draw(st.lists(st.floats(0.05, 20.0), min_size=len(dims), max_size=len(dims)))
        groups.append(TilingGroup(tuple(dims), tuple(widths), draw(st.integers(1, 17))))
    table = draw(st.one_of(st.integers(1, 2**40), st.integers(0, 40).map(lambda k: 2**k)))
    return TileCoder(groups, table, draw(st.integers(0, 2**64 - 1)))


@settings(max_examples=150, deadline=None)
@given(coder=coders(), data=st.data())
def test_kernel_matches_the_numpy_reference(coder, data):
    # Negative and large coordinates (tile coordinates up to ~4e13, well inside int64).
    values = st.one_of(st.floats(-5.0, 5.0), st.floats(-2e12, 2e12), st.integers(-50, 50))
    n = data.draw(st.integers(0, 6))
    x = np.array(data.draw(st.lists(values, min_size=n * coder.n_dims, max_size=n * coder.n_dims)),
                 dtype=float).reshape(n, coder.n_dims)
    assert np.array_equal(coder.tiles(x), numpy_tiles(coder, x))
    assert coder.tiles(x).dtype == np.int64 and coder.tiles(x).shape == (n, coder.n_active)


def test_kernel_takes_any_batch_shape_and_layout():
    coder = keepout_like()
    x = np.random.default_rng(4).normal(scale=30.0, size=(3, 5, 16))[..., ::2]  # strided
    for points in (x, x[0], x[0, 0], x[:, :0], x.tolist()):
        want = numpy_tiles(coder, points)
        assert np.array_equal(coder.tiles(points), want)
        assert coder.tiles(points).shape == want.shape
    assert coder.tiles([[1, 2, 3, 4, 5, 6, 7, 8]]).tolist() == numpy_tiles(coder,
        np.arange(1.0, 9.0)[None]).tolist()  # integer input is converted
