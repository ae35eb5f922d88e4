"""Plain-float 2-vector arithmetic for the tactics, bit for bit what their numpy did.

A tactic's geometry is a handful of operations on 2-vectors each decision; on 2-element
numpy arrays each operation costs about a microsecond (a numpy scalar's ufunc, such as
``np.hypot(*v)``, several), on Python floats a few tens of nanoseconds. Python's float
arithmetic is the same IEEE double arithmetic as numpy's elementwise operations and a
2-element dot product (``a @ b`` is ``a[0] * b[0] + a[1] * b[1]``), so the tactics written
in floats give the same numbers to the bit, with one exception: :func:`math.hypot` is not
the C library's ``hypot`` that ``np.hypot`` calls (they differ in the last bit for some
0.6 % of arguments). :func:`hypot` here is that C function (glibc's, since 2.35) in Python,
so a distance the old code took with ``np.hypot`` is still the same double.
"""

from __future__ import annotations

import math

import numpy as np

_TINY = float.fromhex("0x1p-511")  # glibc's bounds for its unscaled kernel
_LARGE = float.fromhex("0x1p+510")
_EPS = float.fromhex("0x1p-54")
_sqrt = math.sqrt


def hypot(x: float, y: float) -> float:
    """``float(np.hypot(x, y))``, in floats: glibc's correction of ``sqrt(x*x + y*y)`` (no
    FMA), and numpy itself outside its unscaled range (NaN, inf, huge or tiny arguments)."""
    ax, ay = abs(x), abs(y)
    if ax < ay:
        ax, ay = ay, ax
    if ay == 0.0 and ax <= _LARGE:  # glibc: ax + ay
        return ax
    if not (ay >= _TINY and ax <= _LARGE and ay > ax * _EPS):
        return float(np.hypot(x, y))
    h = _sqrt(ax * ax + ay * ay)
    if h <= 2.0 * ay:
        delta = h - ay
        t1 = ax * (2.0 * delta - ax)
        t2 = (delta - 2.0 * (ax - ay)) * delta
    else:
        delta = h - ax
        t1 = 2.0 * delta * (ax - 2.0 * ay)
        t2 = (4.0 * delta - ay) * ay + delta * delta
    return h - (t1 + t2) / (2.0 * h)


def xy(v: object) -> tuple[float, float]:
    """The first two entries of an array, tuple or list, as Python floats."""
    if isinstance(v, np.ndarray):
        x, y = v[:2].tolist()
        return x, y
    return float(v[0]), float(v[1])  # type: ignore[index]


def unit(x: float, y: float) -> tuple[float, float]:
    """(x, y) scaled to length 1 (by :func:`math.hypot`, as the tactics' ``_unit`` always
    was); (1, 0) for a vector shorter than 1e-9."""
    n = math.hypot(x, y)
    return (1.0, 0.0) if n < 1e-9 else (x / n, y / n)


def sign_or_one(v: float) -> float:
    """``float(np.sign(v) or 1.0)``: -1 or +1, +1 for zero, NaN for NaN."""
    if v > 0.0:
        return 1.0
    if v < 0.0:
        return -1.0
    return v if v != v else 1.0


__all__ = ["hypot", "sign_or_one", "unit", "xy"]
