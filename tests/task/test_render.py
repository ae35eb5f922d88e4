"""Rendering through MuJoCo's overhead camera, headless: robots show where they stand, and
rendering leaves the simulation untouched."""

import math

import numpy as np
import pytest

from keepout.task.env import KeepoutParallelEnv

ACTIONS = {"attacker": 2, "defender": 4}


def pixel(world, x, y, height, width):
    """Where the overhead camera (4 m up, looking down, fovy 40°) sees ground point (x, y)."""
    cam = world.model.camera("overhead")
    fovy = math.radians(float(world.model.cam_fovy[cam.id]))
    focal = (height / 2) / math.tan(fovy / 2)
    z = float(world.model.cam_pos0[cam.id][2]) - 0.1  # the robots' top is ~0.1 m high
    return int(round(height / 2 - focal * y / z)), int(round(width / 2 + focal * x / z))


@pytest.fixture(scope="module")
def frames():
    """Two trials with the robots in different places, rendered after one step."""
    out = []
    for seed in (0, 3):
        env = KeepoutParallelEnv(render_mode="rgb_array")
        env.reset(seed=seed)
        env.step(ACTIONS)
        out.append((env.render(), env.trial.world.true_poses()[:, :2].copy(), env))
    return out


def test_a_frame_shows_the_robots_where_they_stand(frames):
    (first, poses, env), (second, other_poses, _) = frames
    assert first.shape == (480, 640, 3) and first.dtype == np.uint8
    assert env.metadata["render_fps"] == 10 and "rgb_array" in env.metadata["render_modes"]
    height, width = first.shape[:2]
    checked = 0
    for x, y in poses:  # where a robot stands in the first trial and in neither in the second
        if np.min(np.hypot(*(other_poses - (x, y)).T)) < 0.3:
            continue
        row, col = pixel(env.trial.world, x, y, height, width)
        patch = (slice(row - 3, row + 4), slice(col - 3, col + 4))
        assert np.abs(first[patch].astype(int) - second[patch].astype(int)).mean() > 20
        checked += 1
    assert checked >= 1
    # a corner of the field, where no robot is in either trial, looks the same
    corner = (slice(40, 50), slice(40, 50))
    np.testing.assert_array_equal(first[corner], second[corner])


def test_rendering_leaves_the_simulation_as_it_was():
    plain, rendered = KeepoutParallelEnv(), KeepoutParallelEnv(render_mode="rgb_array")
    a, b = plain.reset(seed=7)[0], rendered.reset(seed=7)[0]
    for _ in range(5):
        rendered.render()
        a, b = plain.step(ACTIONS)[0], rendered.step(ACTIONS)[0]
        for side in a:
            np.testing.assert_array_equal(a[side], b[side])
    rendered.close()


def test_unknown_render_modes_are_refused():
    with pytest.raises(ValueError, match="render_mode must be one of"):
        KeepoutParallelEnv(render_mode="ascii")


def test_glfw_picked_by_an_earlier_mujoco_import_is_passed_over_without_a_display(monkeypatch):
    """``import mujoco`` before keepout, with MUJOCO_GL unset, leaves MuJoCo on GLFW, which
    cannot open a context headless: the renderer looks for EGL or OSMesa instead."""
    import mujoco.glfw
    from mujoco.rendering.classic import gl_context

    from keepout.sim import render

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(gl_context, "GLContext", mujoco.glfw.GLContext, raising=False)
    try:
        chosen = render.gl_context_class()
    except RuntimeError as error:  # no headless backend on this machine either
        pytest.skip(str(error))
    assert chosen.__module__ in ("mujoco.egl", "mujoco.osmesa")
    chosen(8, 8).free()
