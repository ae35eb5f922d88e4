"""``keepout world``: builds, runs and reports what the simulation did, in numbers; bad
input is a clean error."""

import re

import numpy as np

from keepout.cli import main
from keepout.sim import World, WorldConfig

LINE = re.compile(r"(\w+) \((\w+)\): top speed ([\d.]+) m/s, final pose x=([-+\d.]+) m "
                  r"y=([-+\d.]+) m θ=([-+\d.]+)°")


def test_world_command_reports_bodies_speeds_and_final_poses(capsys):
    """Robot a's three wheels held at 20 rad/s: an omni robot spins on the spot, so it
    reports no speed, the start position and the heading that the same command gives in a
    world of its own; b, under random commands, moves within its rated speed."""
    assert main(["world", "--seconds", "1", "--robot", "a:omni", "--robot", "b:diff",
                 "--wheels", "a=20,20,20"]) == 0
    out = capsys.readouterr().out
    assert "bodies: a/, a/chassis, b/, b/chassis, ball/" in out
    assert re.search(r"ran 1\.00 simulated s in [\d.]+ wall s \([\d.]+ simulated s per wall s\)",
                     out)
    received, frames = map(int, re.search(r"observations received: (\d+) of (\d+)", out).groups())
    assert frames == 30 and frames - 3 <= received < frames  # the first ones still in flight
    report = {m[0]: (m[1], *map(float, m[2:])) for m in LINE.findall(out)}
    assert set(report) == {"a", "b"} and report["a"][0] == "omni" and report["b"][0] == "diff"

    config = WorldConfig(observation_latency=0.1 * 2 / 3, command_latency=0.1 / 3)
    start = World([("a", "omni"), ("b", "diff")], config=config).true_pose("a")
    alone = World([("a", "omni")], config=config, ball=False, poses={"a": tuple(start)})
    for _ in range(frames):
        alone.step_frame({"a": np.array([20.0, 20.0, 20.0])} if alone.time == 0 else {})
    _, speed, x, y, heading = report["a"]
    assert speed < 0.05
    assert abs(x - start[0]) < 0.005 and abs(y - start[1]) < 0.005
    turned = np.degrees(alone.true_pose("a")[2] - start[2])
    assert abs(turned) > 10  # it did spin
    assert abs((heading - np.degrees(alone.true_pose("a")[2]) + 180) % 360 - 180) < 0.5
    b_speed = report["b"][1]
    assert 0.05 < b_speed <= 1.5 * 1.05  # moving, within the diff robot's rated 1.5 m/s


def test_world_command_names_bad_input(capsys):
    assert main(["world", "--robot", "a:tank"]) == 2
    assert "unknown robot kind 'tank'" in capsys.readouterr().err
    assert main(["world", "--robot", "a:omni", "--wheels", "a=1,2"]) == 2
    assert "3 finite wheel speeds" in capsys.readouterr().err
