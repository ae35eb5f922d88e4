"""ruckig, callable from numba kernels.

:class:`~keepout.control.motion.MotionController` calls ruckig through its Python binding,
which costs several times ruckig's own work per call; the compiled agent frame instead calls
the same library through ``keepout_ruckig_trapezoid`` (``_ruckig.cpp``, linked from the
ruckig wheel). Both solve a fresh time-optimal trapezoid and sample it one control cycle
along; the tests hold them equal.
"""

from __future__ import annotations

import llvmlite.binding as llvm
import numba
import numpy as np
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

try:
    from keepout.control import _ruckig
except ImportError as error:  # a source tree that was never installed, or a failed build
    raise ImportError(
        "keepout's compiled ruckig bridge (keepout/control/_ruckig.cpp) is not built; "
        "install keepout with `pip install -e .`, which needs a C++17 compiler"
    ) from error

llvm.load_library_permanently(_ruckig.__file__)  # the JIT resolves the symbol by name

#: ruckig's results that carry a usable velocity (``Result.Working``, ``Result.Finished``)
WORKING, FINISHED = 0, 1
#: the bridge's own result when ``inputs`` holds fewer than six numbers per axis
SHORT_INPUT = -202

_trapezoid = types.ExternalFunction(
    "keepout_ruckig_trapezoid",
    types.intc(types.long_, types.float64, types.long_, types.CPointer(types.float64),
               types.CPointer(types.float64)),
)


@intrinsic
def _data(typingctx, array):
    """The data pointer of a contiguous float64 array."""
    if not (isinstance(array, types.Array) and array.dtype == types.float64
            and array.layout == "C"):
        return None  # not typeable: the caller's array must be C-contiguous float64

    def codegen(context, builder, signature, args):
        return cgutils.create_struct_proxy(signature.args[0])(context, builder,
                                                              value=args[0]).data

    return types.CPointer(types.float64)(array), codegen


@numba.njit(cache=True)
def trapezoid(inputs: np.ndarray, cycle: float, phase: bool, velocity: np.ndarray) -> int:
    """ruckig's result for ``len(velocity)`` (1 or 2) axes, writing the velocity ``cycle``
    (s) along into ``velocity``. ``inputs`` holds, an entry per axis each: current position,
    current velocity, target position, target velocity, maximum speed, maximum acceleration
    (SI units); accelerations start and end at zero and jerk is unbounded. ``phase``: the
    axes' profiles are phase-synchronised (a straight line), as ``Synchronization.Phase``."""
    dofs = velocity.shape[0]
    if inputs.shape[0] < 6 * dofs:
        return SHORT_INPUT
    return _trapezoid(dofs, cycle, 1 if phase else 0, _data(inputs), _data(velocity))
