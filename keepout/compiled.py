"""Many arrays as one argument of a compiled call.

numba unboxes every array argument at every call, about 60 ns each, so a frame kernel that
reads thirty arrays pays some 2 us a call before it starts. A bundle (a numba StructRef that
holds them) is unboxed once, in about 0.5 us, whatever it holds. Its fields are the very
arrays it was built from, not copies: compiled code that writes through it writes into the
objects' own arrays.

A bundle goes stale when its owner replaces one of the arrays (a buffer that grew, a pool
refilled), so each owner builds its bundle again when it sees that (an identity test).
Build bundles with a cached compiled constructor: the proxy's own Python constructor
compiles afresh in every process.

To define one: subclass :class:`BundleType` under ``numba.experimental.structref.register``,
then ``structref.define_proxy(Proxy, TheType, fields)``.
"""

from __future__ import annotations

from numba.core import types


class BundleType(types.StructRef):
    """A StructRef type whose fields take the types of what they are built from (literal
    integers and floats as plain ones)."""

    def preprocess_fields(self, fields: tuple) -> tuple:
        return tuple((name, types.unliteral(typ)) for name, typ in fields)
