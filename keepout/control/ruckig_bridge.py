"""ruckig, callable from numba kernels.

:class:`~keepout.control.motion.MotionController` calls ruckig through its Python binding,
which costs several times ruckig's own work per call; the compiled agent frame instead calls
the same library through ``keepout_ruckig_trapezoid`` (``_ruckig.cpp``, linked from the
ruckig wheel). Both solve a fresh time-optimal trapezoid and sample it one control cycle
along; the tests hold them equal (the binding is this kernel's reference).

Kernels that call :func:`trapezoid` cache to disk as usual: the function is found by name
when they load. After changing ``_ruckig.cpp``, rebuild (``pip install -e .``); the cache
folder is keyed on this file and the built library (:mod:`keepout.kernel_cache`), so the
callers then compile afresh with the new calling convention. With ``NUMBA_DISABLE_JIT=1``
(the kernels as plain Python) :func:`trapezoid` calls the same C++ function through
``ctypes``.
"""

from __future__ import annotations

import ctypes

import llvmlite.binding as llvm
import numba
import numpy as np
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from ruckig import Result

try:
    from keepout.control import _ruckig
except ImportError as error:  # a source tree that was never installed, or a failed build
    raise ImportError(
        "keepout's compiled ruckig bridge (keepout/control/_ruckig.cpp) is not built; "
        "install keepout with `pip install -e .`, which needs a C++17 compiler"
    ) from error

_SYMBOL = "keepout_ruckig_trapezoid"
_BRIDGE = getattr(ctypes.CDLL(_ruckig.__file__), _SYMBOL)
# Only this one address is given to numba's JIT: the library's own copy of ruckig stays
# local to it, so nothing else in the process (ruckig's binding, say) binds to it.
llvm.add_symbol(_SYMBOL, ctypes.cast(_BRIDGE, ctypes.c_void_p).value)

#: ruckig's results that carry a usable velocity (``Result.Working``, ``Result.Finished``)
WORKING, FINISHED = 0, 1
#: the bridge's own results: an axis count other than 1 or 2; a C++ exception (a bug);
#: ``inputs`` shorter than six numbers per axis
BAD_AXES, EXCEPTION, SHORT_INPUT = -200, -201, -202
BRIDGE_RESULTS = {BAD_AXES: "BridgeBadAxes", EXCEPTION: "BridgeException",
                  SHORT_INPUT: "BridgeShortInput"}

_trapezoid = types.ExternalFunction(
    _SYMBOL,
    types.intc(types.long_, types.float64, types.long_, types.CPointer(types.float64),
               types.CPointer(types.float64)),
)


def _is_vector(array: types.Type, writable: bool) -> bool:
    return (isinstance(array, types.Array) and array.ndim == 1 and array.layout == "C"
            and array.dtype == types.float64 and (array.mutable or not writable))


def _pointer_intrinsic(writable: bool):
    """An intrinsic giving the data pointer of a 1-D C-contiguous float64 array (writable
    when asked); anything else fails to type, so the C side never sees a wrong buffer."""

    def typer(typingctx, array):
        if not _is_vector(array, writable):
            return None

        def codegen(context, builder, signature, args):
            return cgutils.create_struct_proxy(signature.args[0])(context, builder,
                                                                  value=args[0]).data

        return types.CPointer(types.float64)(array), codegen

    return intrinsic(typer)


_read_pointer = _pointer_intrinsic(writable=False)
_write_pointer = _pointer_intrinsic(writable=True)

_DOUBLE_POINTER = ctypes.POINTER(ctypes.c_double)


def _python_pointer(writable: bool):
    """The intrinsic's check and pointer for the kernels run as plain Python."""

    def pointer(array: np.ndarray) -> ctypes._Pointer:
        if not (array.ndim == 1 and array.flags.c_contiguous and array.dtype == np.float64
                and (array.flags.writeable or not writable)):
            raise TypeError(f"ruckig's bridge needs a 1-D C-contiguous{' writable' * writable}"
                            f" float64 array, got {array.dtype} {array.shape}")
        return array.ctypes.data_as(_DOUBLE_POINTER)

    return pointer


if numba.config.DISABLE_JIT:
    # the kernels as plain Python: the same C++ function through ctypes
    _BRIDGE.argtypes = (ctypes.c_long, ctypes.c_double, ctypes.c_long, _DOUBLE_POINTER,
                        _DOUBLE_POINTER)
    _BRIDGE.restype = ctypes.c_int
    _trapezoid = _BRIDGE
    _read_pointer = _python_pointer(writable=False)
    _write_pointer = _python_pointer(writable=True)


@numba.njit(cache=True)
def trapezoid(inputs: np.ndarray, cycle: float, phase: bool, velocity: np.ndarray) -> int:
    """ruckig's result for ``len(velocity)`` (1 or 2) axes, writing the velocity ``cycle``
    (s) along into ``velocity``. ``inputs`` holds, an entry per axis each: current position,
    current velocity, target position, target velocity, maximum speed, maximum acceleration
    (SI units); accelerations start and end at zero and jerk is unbounded. ``phase``: the
    axes' profiles are phase-synchronised (a straight line), as ``Synchronization.Phase``.
    Both arrays must be 1-D, C-contiguous float64, ``velocity`` writable."""
    dofs = velocity.shape[0]
    if dofs != 1 and dofs != 2:
        return BAD_AXES
    if inputs.shape[0] < 6 * dofs:
        return SHORT_INPUT
    return _trapezoid(dofs, cycle, 1 if phase else 0, _read_pointer(inputs),
                      _write_pointer(velocity))


def result_name(result: int) -> str:
    """ruckig's name for a result code, or the bridge's own."""
    try:
        return Result(result).name
    except ValueError:
        return BRIDGE_RESULTS.get(result, f"unknown result {result}")
