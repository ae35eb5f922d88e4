"""A task's referee, called by the engine's compiled frame after every frame's physics.

A referee rules on the true state: the robots' poses, the ball and the world's MuJoCo
sensors (touches, goals). It is compiled C-callable code (``numba.cfunc`` with
:data:`REFEREE_SIGNATURE`), so that the engine's frame, one compiled call for many frames,
can call any task's referee through its address (:func:`call_referee`) and still cache to
disk (a jitted function passed as an argument would not). It returns 0 while play goes on,
else the task's own ruling code, which ends the engine's call.

A task declares its referee with :func:`compiled_referee` (``numba.cfunc`` of
:data:`REFEREE_SIGNATURE`, cached) and reads its arguments with ``numba.carray``::

    @compiled_referee
    def my_referee(time, poses, n_robots, ball, sensordata, n_sensors, params, n_params):
        p = numba.carray(poses, (n_robots, 3))  # true [x, y, theta] per robot, world order
        ...

With ``NUMBA_DISABLE_JIT=1`` (the kernels as plain Python) a referee cannot be compiled:
:func:`compiled_referee` then keeps the Python function under a stand-in address, and
:func:`call_referee` calls that same function on ``ctypes`` pointers to the same arrays.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

_DOUBLES = types.CPointer(types.float64)
#: ``int64 referee(time s, poses (n, 3), n, ball [x, y] (NaN without one), sensordata,
#: n_sensors, params, n_params)``
REFEREE_SIGNATURE = types.int64(types.float64, _DOUBLES, types.int64, _DOUBLES, _DOUBLES,
                                types.int64, _DOUBLES, types.int64)


class PythonReferee:
    """A referee kept as its Python function (under ``NUMBA_DISABLE_JIT``): ``address``
    names it for :func:`call_referee`, as a compiled referee's address does."""

    def __init__(self, function: Callable[..., int]) -> None:
        self.function = function
        self.address = id(function)
        _PYTHON_REFEREES[self.address] = function

    def __call__(self, *args: object) -> int:
        return self.function(*args)


_PYTHON_REFEREES: dict[int, Callable[..., int]] = {}


def compiled_referee(function: Callable[..., int]) -> numba.core.ccallback.CFunc:
    """``function`` as a referee the engine calls by address: ``numba.cfunc`` of
    :data:`REFEREE_SIGNATURE` (cached to disk), or its :class:`PythonReferee` under
    ``NUMBA_DISABLE_JIT``."""
    if numba.config.DISABLE_JIT:
        return PythonReferee(function)
    return numba.cfunc(REFEREE_SIGNATURE, cache=True)(function)


@compiled_referee
def no_referee(time, poses, n_robots, ball, sensordata, n_sensors, params, n_params):  # noqa: ARG001
    """Play never ends (a task without rules, a benchmark)."""
    return 0


def _data_and_size(context, builder, array_type, value):  # noqa: ANN001, ANN202
    array = cgutils.create_struct_proxy(array_type)(context, builder, value=value)
    return array.data, array.nitems


@intrinsic
def call_referee(typingctx, address, time, poses, ball, sensordata, params):  # noqa: ARG001
    """The referee at ``address`` on these arrays (all C-contiguous float64: ``poses``
    (n, 3), ``ball`` (2,), ``sensordata``, ``params``): its ruling."""
    for array, ndim in ((poses, 2), (ball, 1), (sensordata, 1), (params, 1)):
        if not (isinstance(array, types.Array) and array.ndim == ndim and array.layout == "C"
                and array.dtype == types.float64):
            return None
    signature = types.int64(types.int64, types.float64, poses, ball, sensordata, params)

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        function, at, pose_array, ball_array, sensor_array, param_array = args
        doubles, integer = ir.DoubleType().as_pointer(), ir.IntType(64)
        function_type = ir.FunctionType(integer, [ir.DoubleType(), doubles, integer, doubles,
                                                  doubles, integer, doubles, integer])
        referee = builder.inttoptr(function, function_type.as_pointer())
        pose_proxy = cgutils.create_struct_proxy(sig.args[2])(context, builder, value=pose_array)
        n_robots = cgutils.unpack_tuple(builder, pose_proxy.shape)[0]
        ball_data, _ = _data_and_size(context, builder, sig.args[3], ball_array)
        sensor_data, n_sensors = _data_and_size(context, builder, sig.args[4], sensor_array)
        param_data, n_params = _data_and_size(context, builder, sig.args[5], param_array)
        return builder.call(referee, [at, pose_proxy.data, n_robots, ball_data, sensor_data,
                                      n_sensors, param_data, n_params])

    return signature, codegen


_DOUBLE_POINTER = ctypes.POINTER(ctypes.c_double)


def _call_referee_python(address: int, time: float, poses: np.ndarray, ball: np.ndarray,
                         sensordata: np.ndarray, params: np.ndarray) -> int:
    """:func:`call_referee` for the kernels run as plain Python: the same referee's Python
    function on pointers to the same arrays."""
    referee = _PYTHON_REFEREES.get(address)
    if referee is None:
        raise ValueError(f"no referee at address {address}: under NUMBA_DISABLE_JIT a referee "
                         "must be made with compiled_referee")
    arrays = [np.ascontiguousarray(a, dtype=np.float64) for a in (poses, ball, sensordata,
                                                                  params)]
    pointers = [a.ctypes.data_as(_DOUBLE_POINTER) for a in arrays]
    return int(referee(time, pointers[0], arrays[0].shape[0], pointers[1], pointers[2],
                       arrays[2].shape[0], pointers[3], arrays[3].shape[0]))


if numba.config.DISABLE_JIT:
    call_referee = _call_referee_python  # noqa: F811 (the intrinsic needs the compiler)
