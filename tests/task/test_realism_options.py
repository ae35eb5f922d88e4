"""``--realism NAME|FILE`` on every command that builds a world, ``realism=`` on the
environments, and a saved policy's realism in the mismatch check (issue 20 item 7)."""

from __future__ import annotations

import argparse
import dataclasses
import json

import pytest

from keepout.cli import main
from keepout.realism import PRESETS_DIR, load_realism
from keepout.sim import WorldConfig
from keepout.task.saved_policy import read_settings

MODERN = load_realism("modern").world


@pytest.fixture(scope="module")
def policy(tmp_path_factory):
    """An attacker trained (two trials) under the modern preset."""
    out = tmp_path_factory.mktemp("modern") / "run"
    assert main(["train", "--trials", "2", "--out", str(out), "--record", "0", "--quiet",
                 "--realism", "modern"]) == 0
    return out / "attacker.npz"


def run(capsys, *args):
    code = main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err.strip()


def test_a_policy_records_its_realism(policy):
    settings = read_settings(policy)
    assert settings.realism == "modern" and settings.sensing == MODERN
    assert settings.world_config() == MODERN  # latency and noise the preset's too
    config = json.loads((policy.parent / "config.json").read_text())
    assert config["realism"] == "modern" and config["sensing"]["cameras"] == 2


def test_eval_plays_the_policys_realism_and_refuses_another_naming_it(policy, capsys):
    code, out, _ = run(capsys, "eval", "--attacker", policy, "--trials", "1", "--json")
    assert code == 0
    settings = json.loads(out)["settings"]
    assert settings["realism"] == "modern" and settings["sensing"]["camera_rate"] == 73.0
    code, _, err = run(capsys, "eval", "--attacker", policy, "--trials", "1",
                       "--realism", "thesis")
    assert code == 2 and "\n" not in err
    assert "realism (--realism): policy 'modern', given 'thesis'" in err
    assert "world.camera_rate (--realism): policy 73.0, given 30.0" in err
    assert "latency (--latency): policy 0.04" in err
    code, out, err = run(capsys, "eval", "--attacker", policy, "--trials", "1", "--json",
                         "--realism", "thesis", "--allow-mismatch")
    assert code == 0 and err.startswith("keepout eval: note:")
    assert json.loads(out)["settings"]["sensing"]["camera_rate"] == 30.0


def test_record_and_challenge_refuse_a_realism_the_policy_was_not_trained_in(policy, tmp_path,
                                                                            capsys):
    out = tmp_path / "recording"
    code, _, err = run(capsys, "record", "--attacker", policy, "--trials", "1", "--out", out,
                       "--realism", "ideal", "--quiet")
    assert code == 2 and "realism (--realism): policy 'modern', given 'ideal'" in err
    assert not out.exists()
    folder = tmp_path / "challenger"
    code, _, err = run(capsys, "challenge", policy, "--side", "attacker", "--trials", "1",
                       "--eval-trials", "1", "--out", folder, "--realism", "ideal", "--quiet")
    assert code == 2 and "world.camera_rate (--realism)" in err and "\n" not in err
    assert not folder.exists()


def test_a_realism_file_is_read_and_named(tmp_path, capsys):
    path = tmp_path / "mine.toml"
    path.write_text((PRESETS_DIR / "modern.toml").read_text()
                    .replace('name = "modern"', 'name = "mine"')
                    .replace("disagreement = 0.02", "disagreement = 0.03"))
    out = tmp_path / "run"
    code, text, _ = run(capsys, "train", "--trials", "1", "--out", out, "--record", "0",
                        "--quiet", "--json", "--realism", path)
    assert code == 0
    settings = json.loads(text)["settings"]
    assert settings["realism"] == "mine" and settings["sensing"]["disagreement"] == 0.03


OUT = ["--out", "out"]
BAD = [["train", "--trials", "1", "--record", "0", *OUT], ["eval", "--trials", "1"],
       ["record", "--trials", "1", *OUT], ["challenge", "x.npz", "--side", "attacker", *OUT],
       ["experiment", "challengers", "--preset", "smoke", *OUT],
       ["soccer", "match", "--seconds", "1", "--record", "out.rrd"],
       ["soccer", "plays", "--trials", "1", *OUT], ["world", "--seconds", "0.1"],
       ["drive", "--seconds", "0.1"]]


@pytest.mark.parametrize("command", BAD, ids=lambda c: " ".join(c[:2]))
@pytest.mark.parametrize("realism, message", [
    ("hollywood", "no realism preset or file 'hollywood'; presets: thesis, ideal, modern"),
    ("broken.toml", "broken.toml: cameras must be at least 1, got 0"),
    ("missing.toml", "no realism preset or file 'missing.toml'"),
])
def test_a_bad_realism_is_one_line_before_anything_is_written(command, realism, message,
                                                              tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "broken.toml").write_text("[cameras]\ncount = 0\n")
    code, _, err = run(capsys, *command, "--realism", realism)
    assert code == 2 and "\n" not in err and message in err, err
    assert [p.name for p in tmp_path.iterdir()] == ["broken.toml"]  # nothing written


def test_world_and_drive_take_a_realism_and_their_options_over_it(capsys):
    code, out, _ = run(capsys, "world", "--teams", "1", "--seconds", "0.2", "--quiet",
                       "--realism", "modern")
    assert code == 0 and "camera 73 Hz, latency 25 + 15 ms" in out
    code, out, _ = run(capsys, "world", "--teams", "1", "--seconds", "0.2", "--quiet",
                       "--realism", "modern", "--latency", "0.06")
    assert code == 0 and "camera 73 Hz, latency 40 + 20 ms" in out
    code, out, _ = run(capsys, "world", "--teams", "1", "--seconds", "0.2", "--quiet")
    assert code == 0 and "camera 30 Hz, latency 67 + 33 ms" in out


def test_the_keepout_environments_take_a_realism():
    from keepout.task.env import KeepoutParallelEnv
    from keepout.task.gym_env import KeepoutGymEnv

    env = KeepoutParallelEnv(realism="modern")
    assert env.realism == "modern" and env.match.world.config == MODERN
    assert KeepoutParallelEnv().realism == "thesis"
    assert KeepoutParallelEnv(world_config=WorldConfig(position_noise=0.0)).realism == "thesis"
    gym = KeepoutGymEnv(realism="ideal")
    assert gym.parallel.match.world.config == load_realism("ideal").world
    with pytest.raises(ValueError, match="realism= or world_config=, not both"):
        KeepoutParallelEnv(WorldConfig(), WorldConfig(), realism="modern")
    with pytest.raises(ValueError, match="no realism preset or file 'hollywood'"):
        KeepoutGymEnv(realism="hollywood")


def test_an_environment_for_a_policy_refuses_another_realism(policy):
    from keepout.task.env import KeepoutParallelEnv
    from keepout.task.gym_env import KeepoutGymEnv

    assert KeepoutParallelEnv.for_policies(str(policy)).match.world.config == MODERN
    with pytest.raises(ValueError, match="realism \\(--realism\\): policy 'modern', given "
                                         "'thesis'"):
        KeepoutParallelEnv.for_policies(str(policy), realism="thesis")
    with pytest.raises(ValueError, match="world.cameras"):
        KeepoutGymEnv("defender", str(policy), realism="ideal")


def test_the_soccer_environment_and_match_take_a_realism():
    from keepout.soccer.env import SoccerParallelEnv
    from keepout.soccer.match import Match

    env = SoccerParallelEnv(1, 1, realism="modern")
    assert env.realism == "modern"
    env.reset(seed=0)
    assert env.match.world.config == MODERN
    assert Match(["shoot Aim"], ["goalie"], realism="ideal").world.config.position_noise == 0
    with pytest.raises(ValueError, match="not both"):
        SoccerParallelEnv(config=WorldConfig(), realism="thesis")


def test_experiment_takes_a_realism_into_every_runs_config():
    from keepout.cli.experiment import settings
    from keepout.experiments import keepout_experiments as ke

    args = argparse.Namespace(game="keepout", preset="smoke", config=None, set=[], runs=None,
                              seed=None, algorithms=None, realism="modern")
    config = ke.KeepoutExperimentConfig.from_dict(settings(args))
    assert config.task.world_config() == MODERN
    task = ke.experiments(config)["challengers"].tasks[0]
    assert task.params["train"]["sensing"] == dataclasses.asdict(MODERN)
    default = ke.experiments(ke.KeepoutExperimentConfig.from_dict(
        settings(argparse.Namespace(**{**vars(args), "realism": None}))))
    assert "sensing" not in default["challengers"].tasks[0].params["train"]  # as before
    with pytest.raises(ValueError, match="goofspiel builds no world"):
        settings(argparse.Namespace(**{**vars(args), "game": "goofspiel"}))


def test_soccer_plays_hands_the_realism_to_the_match_trial(monkeypatch):
    """A real trial (0.2 s of a match) of a chunk's params is played in the preset's world
    (a spy on the match's constructor records the world it built)."""
    from keepout.soccer import evaluation, match_plays

    config = evaluation.EvaluationConfig(trials=1, chunk=1, realism="modern", time_limit=0.2)
    task = evaluation.evaluation_tasks(config)[0]
    assert task.params["world"] == dataclasses.asdict(MODERN)
    assert "world" not in evaluation.evaluation_tasks(evaluation.EvaluationConfig(
        trials=1, chunk=1))[0].params
    seen, built = [], match_plays.PlayMatch.__init__

    def spy(self, *args, **kwargs):
        built(self, *args, **kwargs)
        seen.append(self.world.config)

    monkeypatch.setattr(match_plays.PlayMatch, "__init__", spy)
    result = evaluation.pairing_chunk(task.params, None, lambda _: None, {})
    assert seen == [MODERN] and len(result["outcomes"]) == 1
    with pytest.raises(ValueError, match="only the match's trial"):
        evaluation.EvaluationConfig(trial=evaluation.STAND_IN_TRIAL, realism="modern")
