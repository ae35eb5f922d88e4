"""Fields, referee, realism presets and bad input (issue 20, items 2, 7 and 9)."""

import math
import warnings

import numpy as np
import pytest

from keepout.realism import load_realism
from keepout.sim.config import WorldConfig
from keepout.soccer.field import FIELDS, field_preset, mirror
from keepout.soccer.referee import Call
from keepout.soccer.tactics import MISSING, TACTIC_CLASSES, make_tactic
from keepout.soccer.world import SoccerWorld


def test_goal_sensors_see_the_ball_in_either_goal_and_nowhere_else():
    world = SoccerWorld(["omni"], ["omni"])
    for ball, call in (((-1.45, 0.1), Call.GOAL_WEST), ((1.45, -0.1), Call.GOAL_EAST),
                       ((1.3, 0.0), Call.NONE), ((-1.3, 0.5), Call.NONE)):
        world.place(ball=ball, time=0.0)
        assert world.referee(1.0) == call, ball


def test_a_ball_rolled_into_the_goal_scores_and_one_wide_of_it_rebounds():
    world = SoccerWorld(["omni"], poses={"home0": (-1.0, 1.0, 0.0)}, ball_position=(1.0, 0.0))
    world.data.qvel[world._ball_qvel] = 2.0
    calls = []
    for _ in range(30):
        world.step_frame()
        calls.append(world.referee(world.time))
    assert Call.GOAL_EAST in calls
    wide = SoccerWorld(["omni"], poses={"home0": (-1.0, 1.0, 0.0)}, ball_position=(1.0, 0.6))
    wide.data.qvel[wide._ball_qvel] = 2.0
    calls = []
    for _ in range(30):
        wide.step_frame()
        calls.append(wide.referee(wide.time))
    assert Call.GOAL_EAST not in calls
    assert wide.true_ball()[0] < 1.4  # the end wall beside the goal sent it back


def test_out_of_play_only_where_there_are_no_walls():
    open_field = SoccerWorld(["omni"], field="division_b", poses={"home0": (0, 0, 0)},
                             ball_position=(1.0, 0.0))
    open_field.place(ball=(1.0, 3.1), time=0.0)
    assert open_field.referee(0.1) == Call.OUT
    open_field.place(ball=(1.0, 2.9), time=0.0)
    assert open_field.referee(0.1) == Call.NONE


def test_stuck_ball_and_time_limit():
    world = SoccerWorld(["omni"], poses={"home0": (-1.0, 1.0, 0.0)}, ball_position=(0.5, 0.5),
                        time_limit=30.0)
    world.place(ball=(0.5, 0.5), time=0.0)
    assert world.referee(5.0) == Call.NONE
    assert world.referee(10.0) == Call.STUCK
    assert world.referee(12.0) == Call.NONE  # the clock starts again after the call
    assert world.referee(30.0) == Call.TIME_UP


@pytest.mark.parametrize("name", list(FIELDS))
def test_kickoff_positions_are_on_the_field_in_own_halves(name):
    preset = field_preset(name)
    n = preset.robots_per_side
    for kicking_home in (True, False):
        world = SoccerWorld(["omni"] * n, ["omni"] * n, field=name)
        poses = world.kickoff_poses(kicking_home)
        world.reset(poses=poses)  # checks overlaps and the field
        for robot, (x, _, theta) in poses.items():
            home = robot.startswith("home")
            assert (x < 0) if home else (x > 0), robot
            assert math.isclose(abs(theta), 0.0 if home else math.pi, abs_tol=1e-9)
        kicker = f"{'home' if kicking_home else 'away'}{n - 1}"
        assert math.hypot(*poses[kicker][:2]) < 0.15  # at the ball
        others = [p for r, p in poses.items() if r != kicker]
        assert min(math.hypot(x, y) for x, y, _ in others) > preset.centre_circle_radius


def test_mirror_is_its_own_inverse():
    pose = np.array([0.3, -0.7, 2.5])
    assert np.allclose(mirror(mirror(pose)), pose)
    assert np.allclose(mirror(pose)[:2], -pose[:2])


def test_realism_presets():
    assert load_realism("thesis").world == WorldConfig()
    ideal = load_realism("ideal").world
    assert ideal.position_noise == ideal.angle_noise == ideal.total_latency == 0.0
    modern = load_realism("modern")
    assert modern.world.camera_rate == 73.0 and modern.disagreement == 0.02
    assert modern.world.cameras == 2 and modern.world.camera_effects
    assert modern.world.total_latency < 0.1 and modern.world.position_noise < 0.001


def test_a_realism_file_can_be_copied_and_edited(tmp_path):
    from keepout.realism import PRESETS_DIR

    text = (PRESETS_DIR / "thesis.toml").read_text().replace("position_noise = 0.002",
                                                             "position_noise = 0.005")
    path = tmp_path / "mine.toml"
    path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert load_realism(path).world.position_noise == 0.005
    path.write_text(text.replace("camera_rate = 30.0", "camera_rate = \"fast\""))
    with pytest.raises(ValueError, match="camera_rate"):
        load_realism(path)


@pytest.mark.parametrize("call, message", [
    (lambda: field_preset("division_c"), "no field preset 'division_c'; presets: 2002"),
    (lambda: load_realism("hollywood"), "no realism preset or file 'hollywood'"),
    (lambda: make_tactic("dance"), "unknown tactic 'dance'"),
    (lambda: make_tactic("block 300"), "block"),
    (lambda: make_tactic("shoot Sideways"), "shoot's <mode>"),
    (lambda: make_tactic("defend_point {0 0} 900 300"), "exceeds <max_dist>"),
    (lambda: make_tactic("charge_ball 300"), "charge_ball"),
    (lambda: SoccerWorld(["omni"] * 6), "at most 5 robots a side"),
])
def test_bad_input_is_a_clear_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_the_tactics_of_the_issue_are_all_implemented():
    wanted = {"shoot", "pass", "receive_pass", "dribble_to_shoot", "position_for_pass",
              "position_for_rebound", "mark", "block", "defend_point", "defend_line",
              "defend_lane", "steal", "clear", "active_def", "goalie", "stop", "position",
              "velocity", "none"}
    assert wanted <= set(TACTIC_CLASSES)
    assert MISSING == ()  # the whole of Table 7.1
