"""End-to-end latency: a step in the command shows in the observations at an exact physics
step, for splits of the latency that are not whole camera frames."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.sim import World, WorldConfig

# (observation, command) latency in physics steps (1/600 s; a frame is 20): none a
# multiple of a frame, small and large, either side larger
SPLITS = [(6, 54), (27, 33), (54, 6), (13, 7), (33, 40), (47, 21), (1, 1), (39, 61)]


def _world(observation_steps: int, command_steps: int) -> World:
    dt = WorldConfig().physics_dt
    config = WorldConfig(position_noise=0.0, angle_noise=0.0,
                         observation_latency=observation_steps * dt,
                         command_latency=command_steps * dt)
    return World([("robot", "omni")], config=config, ball=False, poses={"robot": (0, 0, 0)})


def _arrivals(world: World, frames: int, wheels: np.ndarray | None) -> list[tuple[int, float,
                                                                                   np.ndarray]]:
    """(step it arrived at, capture time, pose) of every observation over ``frames`` frames,
    sending ``wheels`` in the first."""
    seen = []
    for k in range(frames):
        command = {"robot": wheels} if wheels is not None and k == 0 else None
        for observation in world.step_frame(command):
            seen.append((world.step_count, observation.time, observation.pose("robot").copy()))
    return seen


@pytest.mark.parametrize("observation_steps, command_steps", SPLITS)
def test_a_command_step_is_seen_exactly_both_latencies_and_the_camera_sampling_later(
    observation_steps, command_steps
):
    """Sent at a frame's start (step ``s``), a command acts from step ``s + c``; the first
    camera frame that shows it is the first captured after that step, and it arrives exactly
    the observation latency after its capture, at the end of the frame the agent sees it in.
    Motion is told apart from rest by a twin world that is sent nothing."""
    moved, still = _world(observation_steps, command_steps), _world(observation_steps,
                                                                    command_steps)
    frame, dt = moved.steps_per_frame, moved.config.physics_dt
    for world in (moved, still):
        _arrivals(world, 4, None)
    sent = moved.step_count
    wheels = moved.kind("robot").body_to_wheels([1.0, 0.0, 0.0])
    frames = (observation_steps + command_steps) // frame + 4
    after, before = _arrivals(moved, frames, wheels), _arrivals(still, frames, None)
    assert [(s, t) for s, t, _ in after] == [(s, t) for s, t, _ in before]
    first = next(k for k, (a, b) in enumerate(zip(after, before, strict=True))
                 if not np.array_equal(a[2], b[2]))
    arrived, captured, _ = after[first]
    capture_step = round(captured / dt)
    # every frame arrives exactly its latency after capture, at a frame's end
    for step, time, _ in after:
        assert step - round(time / dt) == observation_steps
        assert step % frame == 0
    # the camera's frames come one a frame; the first to show the motion is the first
    # captured after the command acts (its state after at least one step of motion)
    acts = sent + command_steps
    captures = [round(t / dt) for _, t, _ in after]
    assert np.all(np.diff(captures) == frame)
    assert capture_step == min(c for c in captures if c > acts)
    assert 1 <= capture_step - acts <= frame
    assert arrived == capture_step + observation_steps
    assert arrived - sent <= observation_steps + command_steps + frame


@pytest.mark.parametrize("observation_steps, command_steps", SPLITS)
def test_a_command_acts_at_exactly_its_due_step(observation_steps, command_steps):
    """Stepped one physics step at a time, the robot is at rest through step ``s + c`` and
    moving after the next: the command delay is exact to the step, not to a camera frame."""
    world = _world(observation_steps, command_steps)
    world.advance(7)  # start off a frame boundary
    sent = world.step_count
    world.send({"robot": world.kind("robot").body_to_wheels([1.0, 0.0, 0.0])})
    speeds = []
    for _ in range(command_steps + 3):
        world.advance(1)
        speeds.append(float(np.hypot(*world.true_velocity("robot")[:2])))
    moving = [world_step for world_step, v in enumerate(speeds, start=sent + 1) if v > 1e-9]
    assert moving[0] == sent + command_steps + 1

