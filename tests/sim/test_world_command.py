"""``keepout world``: builds, runs and reports; bad input is a clean error."""

from keepout.cli import main


def test_world_command_reports_bodies_speeds_and_speed_ratio(capsys):
    assert main(["world", "--seconds", "1", "--robot", "a:omni", "--robot", "b:diff",
                 "--wheels", "a=20,20,20"]) == 0
    out = capsys.readouterr().out
    assert "bodies: a/, a/chassis, b/, b/chassis, ball/" in out
    assert "simulated s per wall s" in out
    assert "a (omni): top speed" in out and "b (diff): top speed" in out


def test_world_command_names_bad_input(capsys):
    assert main(["world", "--robot", "a:tank"]) == 2
    assert "unknown robot kind 'tank'" in capsys.readouterr().err
    assert main(["world", "--robot", "a:omni", "--wheels", "a=1,2"]) == 2
    assert "3 finite wheel speeds" in capsys.readouterr().err
