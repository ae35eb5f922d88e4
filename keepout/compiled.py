"""Many arrays as one argument of a compiled call.

numba unboxes every array argument at every call, about 60 ns each, so a frame kernel that
reads thirty arrays pays some 2 us a call before it starts. A bundle (a numba StructRef that
holds them) is unboxed once, in about 0.5 us, whatever it holds. Its fields are the very
arrays it was built from, not copies: compiled code that writes through it writes into the
objects' own arrays.

A bundle goes stale when its owner replaces one of the arrays (a buffer that grew, a pool
refilled), so each owner builds its bundle again when it sees that (an identity test).
An owner whose arrays take a few values in turn (a trial's first frames and its later ones,
trial after trial) keeps a bundle for each (:func:`held_bundle`, :func:`hold_bundle`).
Build bundles with a cached compiled constructor: the proxy's own Python constructor
compiles afresh in every process.

To define one: subclass :class:`BundleType` under ``numba.experimental.structref.register``,
then :func:`define_bundle` ``(Proxy, TheType, fields)``.

With ``NUMBA_DISABLE_JIT=1`` the kernels run as plain Python, where a StructRef cannot be
built; a bundle is then a plain object with the same named fields (:func:`define_bundle`),
so the same kernels read it the same way; and :func:`hypot` is the C library's there too.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from operator import is_

import numba
import numpy as np
from numba.core import types
from numba.experimental import structref


class BundleType(types.StructRef):
    """A StructRef type whose fields take the types of what they are built from (literal
    integers and floats as plain ones)."""

    def preprocess_fields(self, fields: tuple) -> tuple:
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


HELD_BUNDLES = 4  # bundles an owner keeps, the latest first


def held_bundle(held: list[tuple] | None, *sources: object) -> object | None:
    """The bundle of ``held`` (:func:`hold_bundle`'s list) built from these very
    ``sources`` (an identity test), or None."""
    for bundle, built in held or ():
        if all(map(is_, sources, built)):
            return bundle
    return None


def hold_bundle(held: list[tuple] | None, bundle: object, *sources: object) -> list[tuple]:
    """``held`` (a new list for None) with ``bundle``, built from ``sources``, first; the
    :data:`HELD_BUNDLES` latest are kept."""
    held = [] if held is None else held
    held.insert(0, (bundle, sources))
    del held[HELD_BUNDLES:]
    return held


def recurring_array(held: dict[tuple, np.ndarray], values: tuple, dtype: type) -> np.ndarray:
    """The array of ``values``, the same one each time they recur (``held`` keeps them; the
    array is never written to), so that a bundle holding it stays good."""
    array = held.get(values)
    if array is None:
        array = held[values] = np.array(values, dtype=dtype)
    return array


def define_bundle(proxy: type, struct_type: type, fields: Sequence[str]) -> None:
    """``structref.define_proxy(proxy, struct_type, fields)``; under ``NUMBA_DISABLE_JIT``
    instead make ``proxy(*values)`` a plain object holding ``fields`` as attributes (a
    StructRef needs the compiler), for the kernels run as Python."""
    if not numba.config.DISABLE_JIT:
        structref.define_proxy(proxy, struct_type, fields)
        return
    names = tuple(fields)

    def plain(cls: type, *values: object) -> object:
        if len(values) != len(names):
            raise TypeError(f"{cls.__name__} takes {len(names)} fields {names}, "
                            f"got {len(values)}")
        instance = object.__new__(cls)
        for name, value in zip(names, values, strict=True):
            setattr(instance, name, value)
        return instance

    proxy.__new__ = plain


def _c_hypot(x: float, y: float) -> float:
    """The C library's ``hypot`` (numpy's), as compiled ``math.hypot`` computes it."""
    return float(np.hypot(x, y))


#: ``math.hypot`` for kernels: compiled, numba's (the C library's); run as plain Python
#: (``NUMBA_DISABLE_JIT``), the C library's again, since Python's own ``math.hypot`` rounds
#: differently in the last bit
hypot = _c_hypot if numba.config.DISABLE_JIT else math.hypot


def entry_point(dispatcher: Callable, *args: object) -> Callable:
    """``dispatcher``'s compiled function for exactly the types of ``args``, to call without
    numba's per-call typing: a call through the dispatcher first types every argument, some
    15 us for the engine's frames (a named tuple and a bundle are typed in Python), the
    entry point only unboxes them. Call it only with arguments of those same types: resolve
    it again whenever one may have changed type (a bundle built again, say). Compiles (or
    loads from the cache) if need be; with ``NUMBA_DISABLE_JIT`` it is ``dispatcher``, the
    Python function."""
    if numba.config.DISABLE_JIT:
        return dispatcher
    return dispatcher.compile(tuple(dispatcher.typeof_pyval(a) for a in args))


def numba_type(bundle: object) -> object:
    """A bundle's numba type (interned: ``is`` compares two), read without numba's typing
    machinery; under ``NUMBA_DISABLE_JIT`` (plain objects) its class."""
    return getattr(bundle, "_type", type(bundle))
