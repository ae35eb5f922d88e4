"""Physical behaviour of the world: drive limits, strafing, latency, noise, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.sim import World, WorldConfig
from keepout.sim.robots import world_to_body

QUIET = WorldConfig(
    position_noise=0.0, angle_noise=0.0, observation_latency=0.0, command_latency=0.0
)


def solo(kind: str, config: WorldConfig = QUIET, pose=(0.0, 0.0, 0.0)) -> World:
    return World([("robot", kind)], config=config, ball=False, poses={"robot": pose})


def run(world: World, wheels: np.ndarray, seconds: float) -> list[np.ndarray]:
    """Hold one wheel command; return the true [x, y, theta, vx, vy, omega] each frame."""
    states = []
    for _ in range(round(seconds / world.frame_dt)):
        world.step_frame({"robot": wheels})
        states.append(np.concatenate([world.true_pose("robot"), world.true_velocity("robot")]))
    return states


def test_diff_robot_cannot_strafe_under_any_wheel_command():
    world = solo("diff")
    kind = world.kind("robot")
    rng = np.random.default_rng(1)
    worst_lateral = 0.0
    for _ in range(8):
        wheels = rng.uniform(-kind.max_wheel_speed, kind.max_wheel_speed, size=kind.n_wheels)
        for state in run(world, wheels, 0.5):
            lateral = world_to_body(state[3:5], state[2])[1]
            worst_lateral = max(worst_lateral, abs(lateral))
    assert worst_lateral < 0.02  # m/s, while turning and accelerating hard


def test_diff_tyres_hold_a_sideways_push_up_to_their_friction_limit():
    """The grip holds any push below the tyres' friction (its force limit, 0.8 m g = 19.6 N)
    (creeping only at the damper's F / kv) and gives way to any push above it: tested at 5%
    either side."""
    limit = 19.6
    world = solo("diff")
    grip = world.model.actuator("robot/grip")
    assert grip.forcerange[1] == pytest.approx(limit)
    drift = {}
    for push in (0.95 * limit, 1.05 * limit):  # N sideways
        world = solo("diff")
        world.data.xfrc_applied[world.model.body("robot/chassis").id, 1] = push
        run(world, np.zeros(2), 0.5)
        drift[push] = world.true_pose("robot")[1]
    held, slid = drift[0.95 * limit], drift[1.05 * limit]
    creep = 0.95 * limit / float(grip.gainprm[0]) * 0.5  # the grip is a damper: F / kv for 0.5 s
    assert 0 < held <= 1.1 * creep
    # past the limit it slides: 5% of the push left over accelerates 2.5 kg for 0.5 s
    assert slid > 0.5 * 0.5 * (0.05 * limit / 2.5) * 0.5**2


def test_omni_robot_strafes_while_turning():
    world = solo("omni")
    kind = world.kind("robot")
    states = run(world, kind.body_to_wheels([0.0, 1.0, 2.0]), 1.5)
    final = states[-1]
    lateral = world_to_body(final[3:5], final[2])
    assert lateral[1] == pytest.approx(1.0, abs=0.05)  # sideways in its own frame
    assert abs(lateral[0]) < 0.05
    assert final[5] == pytest.approx(2.0, abs=0.1)  # and turning at 2 rad/s


@pytest.mark.parametrize("kind_name, axis", [("omni", 1), ("diff", 0)])
def test_acceleration_and_speed_are_bounded_by_the_motors(kind_name, axis):
    """A step to a set-point far beyond the motors: torque limits bound the acceleration,
    speed limits the top speed. (The omni is driven along its body y axis, where the wheel
    loads are symmetric, so saturated motors do not also spin it.)"""
    world = solo(kind_name, pose=(0.0, -1.0, 0.0) if axis else (-1.2, 0.0, 0.0))
    kind = world.kind("robot")
    command = np.zeros(3)
    command[axis] = 10.0  # m/s
    states = np.array(run(world, kind.saturate(kind.body_to_wheels(command)), 1.2))
    speed = states[:, 3 + axis]
    accel = np.diff(speed) / world.frame_dt
    peak_force = kind.n_wheels * kind.max_wheel_torque / kind.wheel_radius
    assert accel.max() <= peak_force / kind.mass * 1.02
    assert accel.max() >= kind.rated_acceleration  # the rated acceleration is reachable
    direction = np.eye(2)[axis]
    busiest_wheel = np.max(np.abs(kind.wheel_directions @ direction))
    speed_limit = kind.max_wheel_speed * kind.wheel_radius / busiest_wheel
    assert speed.max() <= speed_limit * 1.01
    assert speed.max() >= kind.rated_speed * 0.95


@pytest.mark.parametrize(
    "observation_latency, command_latency",
    [(0.0, 0.0), (0.2 / 3, 0.1 / 3), (0.05, 0.05), (0.0, 0.1), (0.1, 0.0), (0.15, 0.05)],
)
def test_a_command_change_shows_in_observations_after_the_configured_latency(
    observation_latency, command_latency
):
    config = WorldConfig(
        position_noise=0.0,
        angle_noise=0.0,
        observation_latency=observation_latency,
        command_latency=command_latency,
    )
    world = solo("omni", config)
    kind = world.kind("robot")
    for _ in range(10):
        world.step_frame({"robot": np.zeros(3)})
    sent_at = world.time
    wheels = kind.body_to_wheels([1.0, 0.0, 0.0])
    first_seen = None
    for _ in range(30):
        for obs in world.step_frame({"robot": wheels}):
            if first_seen is None and obs.pose("robot")[0] > 1e-6:
                first_seen = world.time
    assert first_seen is not None
    delay = first_seen - sent_at
    latency = observation_latency + command_latency
    assert latency - 1e-9 <= delay <= latency + world.frame_dt + 1e-9


def test_observations_carry_their_capture_time():
    config = WorldConfig(observation_latency=0.1, command_latency=0.0)
    world = solo("omni", config)
    arrivals = []
    for _ in range(12):
        for obs in world.step_frame():
            arrivals.append((world.time, obs.time))
    assert arrivals, "observations should arrive after the latency"
    for now, captured in arrivals:
        assert now - captured == pytest.approx(0.1, abs=1e-9)


def test_camera_noise_has_the_configured_spread():
    config = WorldConfig(position_noise=0.004, angle_noise=0.02, observation_latency=0.0)
    world = solo("omni", config, pose=(0.3, -0.2, 0.5))
    errors = []
    for _ in range(600):
        for obs in world.step_frame():
            errors.append(obs.pose("robot") - world.true_pose("robot"))
    errors = np.array(errors)
    assert errors[:, 0].std() == pytest.approx(0.004, rel=0.1)
    assert errors[:, 1].std() == pytest.approx(0.004, rel=0.1)
    assert errors[:, 2].std() == pytest.approx(0.02, rel=0.1)
    assert abs(errors[:, 0].mean()) < 0.0005


def test_dropped_frames_follow_the_drop_probability():
    config = WorldConfig(drop_probability=0.3, observation_latency=0.0)
    world = solo("omni", config)
    arrived = sum(len(world.step_frame()) for _ in range(1000))
    assert 0.65 < arrived / 1000 < 0.75


def random_run(seed: int, frames: int = 300, world: World | None = None) -> list[np.ndarray]:
    """Observations and states of a run long enough for the camera to draw several blocks
    of random numbers."""
    world = world or World([("a", "omni"), ("b", "diff")], seed=seed, ball=True,
                           config=WorldConfig(drop_probability=0.1))
    rng = np.random.default_rng(99)  # same commands for every seed
    record = []
    for frame in range(frames):
        commands = {}
        if frame % 10 == 0:
            commands = {n: rng.uniform(-40, 40, size=world.kind(n).n_wheels) for n in ("a", "b")}
        for obs in world.step_frame(commands):
            record.append(np.concatenate([[obs.time], obs.poses.ravel(), obs.ball]))
        record.append(world.data.qpos.copy())
    return record


def test_same_seed_gives_a_bit_identical_run_and_another_seed_does_not():
    first, second, other = random_run(3), random_run(3), random_run(4)
    assert len(first) == len(second)
    assert all(np.array_equal(a, b) for a, b in zip(first, second, strict=True))
    assert not all(
        a.shape == b.shape and np.array_equal(a, b) for a, b in zip(first, other, strict=False)
    )


def test_reset_with_a_seed_replays_the_camera_from_its_start():
    """A world reset with a seed mid-block sees the same noise and drops as a new world."""
    world = World([("a", "omni"), ("b", "diff")], seed=0, ball=True,
                  config=WorldConfig(drop_probability=0.1))
    random_run(0, frames=77, world=world)
    world.reset(seed=3)
    replayed = random_run(3, world=world)
    fresh = random_run(3)
    assert len(replayed) == len(fresh)
    assert all(np.array_equal(a, b) for a, b in zip(replayed, fresh, strict=True))


def test_contacts_report_robots_walls_and_ball():
    world = World(
        [("a", "omni"), ("b", "omni")],
        config=QUIET,
        ball=True,
        poses={"a": (0.0, -0.6, 0.0), "b": (0.0, 0.6, 0.0)},
        ball_position=(1.0, 0.9),
    )
    kind = world.kind("a")
    toward = {"a": kind.body_to_wheels([0, 0.8, 0]), "b": kind.body_to_wheels([0, -0.8, 0])}
    seen: set[frozenset[str]] = set()
    for _ in range(60):
        world.step_frame(toward)
        seen |= world.contacts()
    assert seen == {frozenset({"a", "b"})}
    world.reset({"a": (0.0, -0.6, 0.0), "b": (0.0, 0.6, 0.0)}, ball_position=(0.0, -0.3))
    seen = set()
    for _ in range(30):
        world.step_frame({"a": kind.body_to_wheels([0, 0.8, 0])})
        seen |= world.contacts()
    assert frozenset({"a", "ball"}) in seen
    world.reset({"a": (0.0, 0.8, 0.0), "b": (0.0, -0.8, 0.0)}, ball_position=(0.5, 0.0))
    for _ in range(30):
        world.step_frame({"a": kind.body_to_wheels([0, 0.8, 0])})
        seen = world.contacts()
        if frozenset({"a", "wall"}) in seen:
            break
    assert frozenset({"a", "wall"}) in seen



def test_touch_sensor_counts_exactly_the_contacts_between_its_pair():
    """The compiled frames read a pair's contact sensor where Python reads contacts()."""
    world = World([("a", "omni"), ("b", "diff"), ("c", "omni")], config=QUIET, ball=False,
                  poses={"a": (0.0, -0.5, 0.0), "b": (0.0, 0.5, 0.0), "c": (0.9, 0.0, 0.0)},
                  touch_pairs=[("a", "b")])
    sensor = world.touch_sensors[frozenset({"a", "b"})]
    kind = world.kind("a")
    toward = {"a": kind.body_to_wheels([0, 1.0, 0]), "c": kind.body_to_wheels([1.0, 0, 0])}
    touching = []
    for _ in range(60):
        world.send(toward)
        for _ in range(world.steps_per_frame):
            world.advance(1)
            touching.append(frozenset({"a", "b"}) in world.contacts())
            assert (world.sensordata[sensor] > 0) == touching[-1]
    assert any(touching) and not all(touching)
    with pytest.raises(ValueError, match="touch pair"):
        World([("a", "omni")], ball=False, touch_pairs=[("a", "a")])


def test_ball_bounces_off_a_wall():
    world = World([("a", "omni")], config=QUIET, poses={"a": (-1.0, -0.8, 0.0)},
                  ball_position=(1.0, 0.0))
    world.data.qvel[world._ball_qvel] = 2.0  # roll it at the east wall, m/s
    velocities = []
    for _ in range(30):
        world.step_frame()
        velocities.append(world.true_ball_velocity()[0])
    assert max(velocities) > 1.0 and min(velocities) < -0.3
    assert abs(world.true_ball()[0]) < world.field.half_length


def test_five_a_side_world_is_name_scoped():
    robots = [(f"blue{i}", "omni") for i in range(5)] + [(f"yellow{i}", "diff") for i in range(5)]
    world = World(robots, ball=True)
    bodies = {world.model.body(i).name for i in range(world.model.nbody)}
    for name, _ in robots:
        assert f"{name}/chassis" in bodies
    obs = []
    for _ in range(5):
        obs += world.step_frame()
    assert obs[0].poses.shape == (10, 3)
    assert np.all(np.isfinite(obs[0].poses))


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: World([("a", "tank")]), "unknown robot kind 'tank'"),
        (lambda: World([("a", "omni"), ("a", "diff")]), "duplicate robot names: a"),
        (lambda: World([("a", "omni")], poses={"a": (1.5, 0, 0)}), "outside the field"),
        (lambda: World([("a", "omni"), ("b", "omni")],
                       poses={"a": (0, 0, 0), "b": (0.1, 0, 0)}), "overlap"),
        (lambda: World([("a", "omni")], poses={"c": (0, 0, 0)}), "unknown robots: c"),
        (lambda: World([]), "1 to 12 robots"),
        (lambda: WorldConfig(command_latency=-0.01), "command_latency"),
        (lambda: WorldConfig(position_noise=-1.0), "position_noise"),
        (lambda: WorldConfig(camera_rate=30.0, physics_dt=0.001), "does not divide"),
        (lambda: WorldConfig(drop_probability=1.0), "drop_probability"),
        (lambda: World([("a", "omni")]).step_frame({"a": np.zeros(2)}), "3 finite wheel speeds"),
        (lambda: World([("a", "omni")]).step_frame({"z": np.zeros(3)}), "no robot named 'z'"),
        (lambda: World([("a", "omni")]).step_frame({"a": [np.nan, 0, 0]}), "finite"),
    ],
)
def test_bad_input_is_a_value_error_that_names_the_problem(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def test_reset_returns_to_the_poses_the_world_was_built_with():
    world = World([("a", "omni")], config=QUIET, poses={"a": (0.4, -0.3, 1.0)},
                  ball_position=(-0.2, 0.1))
    for _ in range(20):
        world.step_frame({"a": world.kind("a").body_to_wheels([0.5, 0.0, 1.0])})
    world.reset()
    assert np.allclose(world.true_pose("a"), [0.4, -0.3, 1.0])
    assert np.allclose(world.true_ball(), [-0.2, 0.1])
    assert world.time == 0.0 and np.allclose(world.wheel_commands("a"), 0.0)


def test_compiled_camera_and_pose_kernels_match_numpy():
    """The camera's frame (noise, wrap, drop, ball) and the world's pose gather agree with
    plain numpy."""
    from keepout.sim.camera import capture_frame, wrap_angle
    from keepout.sim.world import gather_poses

    rng = np.random.default_rng(2)
    qpos = rng.uniform(-7, 7, 12)
    index = np.array([[0, 1, 2], [7, 8, 9]])
    gathered = qpos[index]
    gathered[:, 2] = wrap_angle(gathered[:, 2])
    np.testing.assert_allclose(gather_poses(qpos, index), gathered, atol=1e-12)
    noise, drops = rng.normal(size=(4, 3, 3)), np.array([0.5, 0.05, 0.5, 0.5])
    sigma, cursor, out = np.array([0.002, 0.002, 0.02]), np.zeros(1, dtype=np.int64), np.empty(9)
    for k, kept in enumerate([1, 0, 1]):
        assert capture_frame(qpos, index, 4, noise, drops, cursor, sigma, 0.003, 0.1, 0.25 * k,
                             out, np.zeros((0, 4)), np.zeros((4, 3, 1))) == kept
        assert cursor[0] == k + 1
        if kept:
            expected = gathered + noise[k, :2] * sigma
            expected[:, 2] = wrap_angle(expected[:, 2])
            ball = qpos[4:6] + noise[k, 2, :2] * 0.003
            np.testing.assert_allclose(out, [0.25 * k, *expected.ravel(), *ball], atol=1e-12)


def test_delay_line_keeps_order_across_wrap_and_growth():
    """Each row comes out at exactly the step it entered plus the delay: not a step early
    (it is not due) and not a step late (it was due), across a wrap and two growths."""
    from keepout.sim.latency import DelayLine

    delay = 3
    line = DelayLine(delay_steps=delay, width=2, capacity=4)
    released = []  # (step popped, row)
    for step in range(40):
        for _ in range(1 + step // 10):  # ever more rows a step: the ring wraps, then grows
            line.push(step, np.array([step, len(released) + len(line)]))
        released += [(step, row.tolist()) for row in line.pop_due(step)]
        assert line.next_due() is None or line.next_due() > step
    assert len(line.due) > 4
    final = 10**6
    released += [(final, row.tolist()) for row in line.pop_due(final)]
    assert [row[1] for _, row in released] == list(range(len(released)))
    for popped, (entered, _) in released:
        if popped != final:
            assert popped == entered + delay, (popped, entered)
    assert all(popped == final for popped, (entered, _) in released if entered > 39 - delay)
    assert len(line) == 0
    with pytest.raises(ValueError, match="non-negative"):
        DelayLine(-1, 2)
