"""Pictures of the world through its overhead camera: headless (EGL, else OSMesa) for
``rgb_array``, or a MuJoCo viewer window where a display exists.

keepout imports MuJoCo with ``MUJOCO_GL=disable`` unless told otherwise (nothing else needs
OpenGL), so the renderer picks a headless backend itself: the one ``MUJOCO_GL`` named if it
named one, else the first of EGL and OSMesa that makes a context here. It draws from its
own copy of the positions (kinematics on a separate ``MjData``), so rendering never
touches the simulation's state: a rendered run is bit-identical to an unrendered one.
"""

from __future__ import annotations

import importlib
import os
import sys

import mujoco
import numpy as np

HEADLESS = ("egl", "osmesa")
#: The environments' render modes (besides None, no rendering).
RENDER_MODES = ("rgb_array", "human")
#: Frame size, pixels (the field model's offscreen buffer, ``<global offwidth offheight>``).
WIDTH, HEIGHT = 640, 480
CAMERA = "overhead"


def gl_context_class() -> type:
    """MuJoCo's GL context class for offscreen rendering, or a RuntimeError saying what
    each backend answered."""
    from mujoco.rendering.classic import gl_context

    chosen = getattr(gl_context, "GLContext", None)
    # MuJoCo picks GLFW when it is imported before keepout with MUJOCO_GL unset (``import
    # mujoco`` first); GLFW needs a display, so without one look for a headless backend
    if chosen is not None and (chosen.__module__ != "mujoco.glfw" or _has_display()):
        return chosen
    errors = []
    for name in HEADLESS:
        try:
            backend = importlib.import_module(f"mujoco.{name}").GLContext
            backend(8, 8).free()  # can it make a context here?
        except Exception as error:  # ImportError, OSError, OpenGL's own errors
            errors.append(f"{name}: {str(error).splitlines()[0] if str(error) else error!r}")
            continue
        gl_context.GLContext = backend  # what mujoco.Renderer reads when built
        return backend
    raise RuntimeError("no headless OpenGL for MuJoCo's renderer here (" + "; ".join(errors)
                       + "); install EGL (libegl1) or OSMesa (libosmesa6), or set "
                       "MUJOCO_GL before importing keepout")


def _has_display() -> bool:
    return not sys.platform.startswith("linux") or bool(
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_render_mode(mode: str | None) -> None:
    """A ValueError naming the modes unless ``mode`` is one of them or None."""
    if mode is not None and mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be one of {', '.join(RENDER_MODES)} or None, "
                         f"got {mode!r}")


class OverheadRenderer:
    """Frames of ``model`` through its overhead camera, drawn from copied positions."""

    def __init__(self, model: mujoco.MjModel, mode: str = "rgb_array") -> None:
        if mode not in RENDER_MODES:
            raise ValueError(f"render_mode must be 'rgb_array' or 'human', got {mode!r}")
        self.model, self.mode = model, mode
        self._data = mujoco.MjData(model)
        self._renderer = self._viewer = None
        if mode == "human":
            if not _has_display():
                raise RuntimeError("render_mode='human' needs a display (DISPLAY is unset); "
                                   "use render_mode='rgb_array' headless")
            from mujoco import viewer

            self._viewer = viewer.launch_passive(model, self._data)
        else:
            gl_context_class()
            self._renderer = mujoco.Renderer(model, HEIGHT, WIDTH)

    def render(self, data: mujoco.MjData) -> np.ndarray | None:
        """The current frame (``uint8``, height x width x 3) of ``data``'s positions; None
        in ``human`` mode, which updates the window instead."""
        self._data.qpos[:] = data.qpos
        self._data.time = data.time
        mujoco.mj_kinematics(self.model, self._data)  # bodies' poses
        mujoco.mj_comPos(self.model, self._data)
        mujoco.mj_camlight(self.model, self._data)  # the cameras' and lights' poses
        if self._viewer is not None:
            self._viewer.sync()
            return None
        self._renderer.update_scene(self._data, camera=CAMERA)
        return self._renderer.render()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
        if self._viewer is not None:
            self._viewer.close()
        self._renderer = self._viewer = None
