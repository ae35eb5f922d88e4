"""MuJoCo's ``mj_step`` as a C function that compiled code can call.

The Python binding's ``mujoco.mj_step`` costs a Python call per chunk of steps; a frame
that switches commands mid-frame makes several. Called through ``ctypes`` from a numba
kernel instead, the same C function steps the same ``mjModel``/``mjData`` (their addresses:
``model._address``, ``data._address``) to the same bits. Pass :data:`MJ_STEP` to the kernel
as an argument (numba types it from its ``argtypes``), so that the kernel stays cacheable.

MuJoCo's fatal errors (``mju_error``) cannot cross a compiled frame as Python exceptions;
the worlds here never raise them (their arena is sized for every robot), and MuJoCo's
warnings (an unstable step, say) are not errors.
"""

from __future__ import annotations

import ctypes
import glob
import os

import mujoco


def _library() -> ctypes.CDLL:
    folder = os.path.dirname(mujoco.__file__)
    found = sorted(glob.glob(os.path.join(folder, "libmujoco.so*"))
                   + glob.glob(os.path.join(folder, "libmujoco*.dylib"))
                   + glob.glob(os.path.join(folder, "mujoco.dll")))
    if not found:
        raise ImportError(f"MuJoCo's shared library is not in {folder}: cannot step from "
                          "compiled code")
    return ctypes.CDLL(found[0])


MJ_STEP = _library().mj_step  #: ``mj_step(model address, data address)``
MJ_STEP.argtypes = [ctypes.c_uint64, ctypes.c_uint64]
MJ_STEP.restype = None
