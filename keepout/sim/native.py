"""MuJoCo's ``mj_step`` as a C function that compiled code can call.

The Python binding's ``mujoco.mj_step`` costs a Python call per chunk of steps; a frame
that switches commands mid-frame makes several. Called from a numba kernel instead (through
:func:`call_mj_step`, on the function's address :data:`MJ_STEP`), the same C function steps
the same ``mjModel``/``mjData`` (their addresses: ``model._address``, ``data._address``) to
the same bits. The address is an argument, not a constant, so that the kernels stay
cacheable; an int argument also costs numba nothing to type, where a ``ctypes`` function
object costs about 1 us a call.

MuJoCo's fatal errors (``mju_error``) cannot cross a compiled frame as Python exceptions;
the worlds here never raise them (their arena is sized for every robot), and MuJoCo's
warnings (an unstable step, say) are not errors.

With ``NUMBA_DISABLE_JIT=1`` (the kernels as plain Python) :func:`call_mj_step` calls the
same C function at the same address on the same ``mjModel``/``mjData`` through ``ctypes``.
"""

from __future__ import annotations

import ctypes
import glob
import os

import mujoco
import numba
from llvmlite import ir
from numba import types
from numba.extending import intrinsic


def _library() -> ctypes.CDLL:
    folder = os.path.dirname(mujoco.__file__)
    found = sorted(glob.glob(os.path.join(folder, "libmujoco.so*"))
                   + glob.glob(os.path.join(folder, "libmujoco*.dylib"))
                   + glob.glob(os.path.join(folder, "mujoco.dll")))
    if not found:
        raise ImportError(f"MuJoCo's shared library is not in {folder}: cannot step from "
                          "compiled code")
    return ctypes.CDLL(found[0])


_LIBRARY = _library()
#: the address of ``void mj_step(const mjModel*, mjData*)`` in the library the binding uses
MJ_STEP = ctypes.cast(_LIBRARY.mj_step, ctypes.c_void_p).value
#: the addresses of ``mj_step1`` and ``mj_step2`` (the two halves of ``mj_step``, to the same
#: bits: between them the motor firmware sets the torque ranges, :mod:`keepout.sim.motors`)
MJ_STEP1 = ctypes.cast(_LIBRARY.mj_step1, ctypes.c_void_p).value
MJ_STEP2 = ctypes.cast(_LIBRARY.mj_step2, ctypes.c_void_p).value


@intrinsic
def call_mj_step(typingctx, function, model, data):  # noqa: ARG001 (numba's signature)
    """``mj_step(model, data)`` (or ``mj_step1``, ``mj_step2``: any ``void f(const mjModel*,
    mjData*)``) through the function at address ``function`` (all three are addresses, as
    ints), inside compiled code."""
    signature = types.void(types.int64, types.int64, types.int64)

    def codegen(context, builder, sig, args):
        pointer = ir.IntType(8).as_pointer()
        step_type = ir.FunctionType(ir.VoidType(), [pointer, pointer])
        step = builder.inttoptr(args[0], step_type.as_pointer())
        builder.call(step, [builder.inttoptr(args[1], pointer),
                            builder.inttoptr(args[2], pointer)])
        return context.get_dummy_value()

    return signature, codegen


_STEP_TYPE = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
_PYTHON_STEPS: dict[int, ctypes._CFuncPtr] = {}


def _call_mj_step_python(function: int, model: int, data: int) -> None:
    """:func:`call_mj_step` for the kernels run as plain Python: the same C function at
    ``function`` on the same model and data, through ``ctypes``."""
    step = _PYTHON_STEPS.get(function)
    if step is None:
        step = _PYTHON_STEPS[function] = _STEP_TYPE(function)
    step(model, data)


if numba.config.DISABLE_JIT:
    call_mj_step = _call_mj_step_python  # noqa: F811 (the intrinsic needs the compiler)
