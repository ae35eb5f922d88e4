"""The response model against the world it models (issue 13, item 6).

The tracker predicts its own robot through the latency with this model; the old one (one
first-order lag, separate caps on linear and angular acceleration) let a robot that brakes
while it turns brake harder than the wheels allow, so the prediction turned round 33-67 ms
before the robot did.
"""

from __future__ import annotations

import numpy as np
import pytest

from keepout.control.agent import Agent
from keepout.control.response import ResponseModel
from keepout.sim import World, WorldConfig
from keepout.sim.robots import ROBOT_KINDS

QUIET = WorldConfig(
    position_noise=0.0, angle_noise=0.0, observation_latency=0.0, command_latency=0.0
)


def true_state(world: World) -> np.ndarray:
    return np.concatenate([world.true_pose("r"), world.true_velocity("r")])


@pytest.mark.parametrize("kind_name", ROBOT_KINDS)
def test_the_model_follows_the_world_through_steps_from_motion(kind_name):
    """From a moving, turning state, a step to each of a spread of commands (braking,
    reversing, turning harder, a gentle change): the model's velocity 0.1 s later is the
    world's, within 1 cm/s and 0.05 rad/s."""
    world = World([("r", kind_name)], QUIET, ball=False)
    kind = world.kind("r")
    model = ResponseModel.of(kind)
    rng = np.random.default_rng(3)
    lateral = 1.0 if kind.holonomic else 0.0
    worst = np.zeros(2)
    for heading in np.deg2rad([0.0, 35.0, 90.0, 160.0, 250.0]):
        start = kind.wheels_to_body(kind.saturate(kind.body_to_wheels(
            [0.8, 0.3 * lateral, 1.5])))
        for step in ([0.0, 0.0, 0.0], [-0.8, 0.0, -2.0], [0.2, -0.5 * lateral, 4.0],
                     rng.uniform(-1, 1, 3) * [1.0, lateral, 3.0]):
            step = kind.wheels_to_body(kind.saturate(kind.body_to_wheels(step)))
            world.reset(poses={"r": (-0.3, -0.2, heading)})
            world.send({"r": kind.body_to_wheels(start)})
            world.advance(300)  # 0.5 s: moving and turning steadily
            state, t0 = true_state(world), world.time
            world.send({"r": kind.body_to_wheels(step)})
            world.advance(60)
            predicted = model.replay(state, t0, world.time, np.array([t0]), step[None])
            truth = true_state(world)
            worst = np.maximum(worst, [np.hypot(*(predicted[3:5] - truth[3:5])),
                                       abs(predicted[5] - truth[5])])
    assert worst[0] < 0.01, worst
    assert worst[1] < 0.05, worst


def crossing(times: np.ndarray, speeds: np.ndarray, after: float) -> float:
    """First time after ``after`` the speed goes from positive to non-positive
    (interpolated)."""
    for i in range(len(times) - 1):
        if times[i] >= after and speeds[i] > 0 >= speeds[i + 1]:
            return float(times[i] + (times[i + 1] - times[i]) * speeds[i]
                         / (speeds[i] - speeds[i + 1]))
    raise AssertionError("the speed never turned round")


@pytest.mark.parametrize("kind_name", ROBOT_KINDS)
def test_the_own_prediction_turns_round_with_the_robot_within_a_frame(kind_name):
    """A robot driven by the whole stack (noise, 100 ms latency) towards a target is sent
    back the way it came: the velocity its tracker predicts for when each command lands
    turns round when the true velocity does, within one camera frame."""
    config = WorldConfig()
    frame = config.frame_dt
    for heading in (0.0, 0.8, 2.4):
        world = World([("r", kind_name)], config, ball=False, seed=5,
                      poses={"r": (-1.0, 0.0, heading)})
        observations = world.reset()
        agent = Agent("r", world.kind("r"), config, world.field, 0)
        agent.set_target((1.0, 0.0))
        predicted, truth = {}, {}
        for f in range(120):
            if f == 45:
                agent.set_target((-1.0, 0.0))
            wheels = agent.step(observations, world.time)
            if agent.predicted is not None:
                predicted[world.step_count + world.commands.delay_steps] = agent.predicted[3]
            observations = world.step_frame({"r": wheels})
            truth[world.step_count] = world.true_velocity("r")[0]
        steps = sorted(set(predicted) & set(truth))
        times = np.array(steps) * config.physics_dt
        turned = 45 * frame
        true_turn = crossing(times, np.array([truth[s] for s in steps]), turned)
        predicted_turn = crossing(times, np.array([predicted[s] for s in steps]), turned)
        assert abs(predicted_turn - true_turn) < frame, (heading, predicted_turn, true_turn)


def test_the_model_reads_its_numbers_from_the_world_model():
    """Gain, inertia and damping are the MJCF's, as MuJoCo compiles them."""
    world = World([(name, name) for name in ROBOT_KINDS], QUIET, ball=False,
                  poses={"omni": (0.5, 0.0, 0.0), "diff": (-0.5, 0.0, 0.0)})
    for name in ROBOT_KINDS:
        kind = world.kind(name)
        body = world.model.body(f"{name}/chassis")
        assert kind.yaw_inertia == pytest.approx(body.inertia[2])
        assert kind.mass == pytest.approx(body.mass[0])
        wheel = world.model.actuator(f"{name}/wheel0")
        assert kind.servo_gain == pytest.approx(wheel.gainprm[0])
        assert kind.linear_damping == pytest.approx(world.model.joint(f"{name}/x").damping[0])
        model = ResponseModel.of(kind)
        assert model.effort_limit == pytest.approx(kind.max_wheel_torque / kind.servo_gain)
    assert world.kind("omni").grip_gain == 0.0
    assert world.kind("diff").grip_gain == pytest.approx(
        world.model.actuator("diff/grip").gainprm[0])
