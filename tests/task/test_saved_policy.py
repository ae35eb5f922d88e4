"""A saved policy carries the task it was trained in: eval, challenge, record and the
environments play it under that task by default and refuse a given setting that differs."""

import json

import pytest

from keepout.cli import main
from keepout.learning import GraWoLF
from keepout.task.config import KeepoutConfig
from keepout.task.saved_policy import PolicyNote, TaskSettings, read_settings

TASK = ["--attacker-kind", "diff", "--radius", "0.3", "--latency", "0"]


@pytest.fixture(scope="module")
def policy(tmp_path_factory):
    out = tmp_path_factory.mktemp("trained") / "run"
    assert main(["train", "--trials", "2", "--out", str(out), "--record", "0", "--quiet",
                 *TASK]) == 0
    return out / "attacker.npz"


def run(capsys, *args):
    code = main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err.strip()


def test_the_policy_file_records_trains_settings(policy):
    settings = read_settings(policy)
    assert settings.keepout.attacker_kind == "diff"
    assert settings.keepout.circle_radius == 0.3 and settings.latency == 0.0
    assert settings == TaskSettings(KeepoutConfig(attacker_kind="diff", circle_radius=0.3),
                                    latency=0.0)


def test_eval_plays_the_policys_task_by_default(policy, capsys):
    code, out, _ = run(capsys, "eval", "--attacker", policy, "--defender", "midpoint",
                       "--trials", "1", "--json")
    assert code == 0
    settings = json.loads(out)["settings"]
    assert settings["keepout"]["attacker_kind"] == "diff"
    assert settings["keepout"]["circle_radius"] == 0.3 and settings["latency"] == 0.0


def test_a_differing_setting_is_refused_naming_it_or_warned_with_the_flag(policy, capsys):
    code, _, err = run(capsys, "eval", "--attacker", policy, "--trials", "1",
                       "--radius", "0.35", "--latency", "0.1")
    assert code == 2 and "\n" not in err
    assert "circle_radius (--radius): policy 0.3, given 0.35" in err
    assert "latency (--latency): policy 0.0, given 0.1" in err
    assert "attacker_kind" not in err  # the settings not given come from the policy
    code, out, err = run(capsys, "eval", "--attacker", policy, "--trials", "1", "--quiet",
                         "--radius", "0.35", "--allow-mismatch")
    assert code == 0 and "circle radius 0.35 m" in out
    assert err.startswith("keepout eval: note:") and "circle_radius (--radius)" in err


def test_record_takes_the_task_options_and_refuses_a_mismatch(policy, tmp_path, capsys):
    code, _, err = run(capsys, "record", "--attacker", policy, "--trials", "1",
                       "--out", tmp_path / "r", "--attacker-kind", "omni")
    assert code == 2 and "attacker_kind (--attacker-kind): policy 'diff', given 'omni'" in err
    assert not (tmp_path / "r").exists()
    code, out, _ = run(capsys, "record", "--attacker", policy, "--trials", "1",
                       "--out", tmp_path / "r", "--quiet")
    assert code == 0 and (tmp_path / "r" / "recording.rrd").is_file()


def test_challenge_trains_its_challenger_in_the_policys_task(policy, tmp_path, capsys):
    code, _, err = run(capsys, "challenge", policy, "--side", "attacker", "--trials", "1",
                       "--eval-trials", "1", "--out", tmp_path / "c", "--latency", "0.1")
    assert code == 2 and "latency (--latency)" in err and not (tmp_path / "c").exists()
    code, out, _ = run(capsys, "challenge", policy, "--side", "attacker", "--trials", "1",
                       "--eval-trials", "1", "--out", tmp_path / "c", "--json")
    assert code == 0
    config = json.loads((tmp_path / "c" / "config.json").read_text())
    assert config["keepout"]["attacker_kind"] == "diff" and config["latency"] == 0.0
    assert json.loads(out)["settings"]["keepout"]["circle_radius"] == 0.3


def test_the_environments_take_the_policys_task(policy):
    from keepout.task.env import KeepoutParallelEnv
    from keepout.task.gym_env import KeepoutGymEnv

    env = KeepoutGymEnv("defender", opponent=str(policy))
    assert env.config.attacker_kind == "diff" and env.config.circle_radius == 0.3
    assert env.parallel.match.world.config.total_latency == 0.0
    with pytest.raises(ValueError, match=r"circle_radius \(--radius\): policy 0.3, given 0.35"):
        KeepoutGymEnv("defender", opponent=str(policy), config=KeepoutConfig())
    with pytest.warns(PolicyNote, match="attacker_kind"):
        KeepoutGymEnv("defender", opponent=str(policy), config=KeepoutConfig(),
                      allow_mismatch=True)
    parallel = KeepoutParallelEnv.for_policies(str(policy))
    assert parallel.config == env.config


def _rewrite_header(source, target, edit):
    learner = GraWoLF.load(source)
    extra = dict(learner.extra)
    edit(extra)
    learner.save(target, extra)


def test_an_old_policy_file_loads_with_a_note_and_a_newer_one_names_its_format(
        policy, tmp_path, capsys):
    old = tmp_path / "old.npz"
    _rewrite_header(policy, old, lambda extra: [extra.pop(k) for k in ("format", "settings")])
    # format 1 recorded no task: the given settings (here the defaults) are used, with a note
    code, out, err = run(capsys, "eval", "--attacker", old, "--trials", "1", "--quiet")
    assert code == 0 and "circle radius 0.35 m" in out
    assert "note:" in err and "policy format 1" in err and "cannot be checked" in err
    newer = tmp_path / "newer.npz"
    _rewrite_header(policy, newer, lambda extra: extra.update(format=3))
    code, _, err = run(capsys, "eval", "--attacker", newer, "--trials", "1")
    assert code == 2 and "policy format 3" in err and "formats 1 and 2" in err
