"""The tactics' plain-float 2-vector helpers against the numpy they replaced, to the bit."""

from __future__ import annotations

import math

import numpy as np

from keepout.soccer.play import Coordinate, YAxis
from keepout.soccer.vec2 import hypot, sign_or_one, unit, xy


def test_hypot_is_numpys_to_the_bit():
    """Seeded arguments over many scales, zeros, signs and the edge cases numpy handles
    itself: the same double as ``np.hypot`` (which :func:`math.hypot` is not, for some)."""
    rng = np.random.default_rng(0)
    pairs = rng.normal(size=(50_000, 2)) * 10.0 ** rng.uniform(-6, 3, size=(50_000, 1))
    pairs[:500, 1] = 0.0
    pairs[500:1000, 0] = -0.0
    pairs[1000:1100] *= 1e-160  # tiny: numpy's own scaling
    special = [(math.inf, 1.0), (math.nan, 1.0), (1e300, 1e300), (0.0, 0.0), (3.0, 4.0)]
    expected = np.hypot(pairs[:, 0], pairs[:, 1]).tolist()
    got = [hypot(x, y) for x, y in pairs.tolist()]
    assert got == expected
    for x, y in special:
        want = float(np.hypot(x, y))
        assert hypot(x, y) == want or (math.isnan(want) and math.isnan(hypot(x, y)))
    assert any(math.hypot(x, y) != e for (x, y), e in zip(pairs.tolist(), expected,
                                                           strict=True))


def test_sign_unit_and_xy_match_the_array_forms():
    for v in (2.5, -0.3, 0.0, -0.0):
        assert sign_or_one(v) == float(np.sign(v) or 1.0)
    assert math.isnan(sign_or_one(math.nan))
    assert unit(3.0, -4.0) == (0.6, -0.8)
    assert unit(0.0, 1e-12) == (1.0, 0.0)
    assert xy(np.array([1.5, -2.0, 3.0])) == (1.5, -2.0)
    assert xy((1, 2)) == (1.0, 2.0)


def test_a_coordinate_resolves_the_same_as_floats():
    rng = np.random.default_rng(1)
    for _ in range(200):
        c = Coordinate(*rng.normal(size=2).tolist(), ball_relative=bool(rng.integers(2)),
                       y_axis=YAxis.FIXED if rng.integers(2) else YAxis.BALL_SIDE)
        ball, sign = rng.normal(size=2), float(rng.choice([-1.0, 1.0]))
        assert c.resolve_xy(*ball.tolist(), sign) == tuple(c.resolve(ball, sign).tolist())
