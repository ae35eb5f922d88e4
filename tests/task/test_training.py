"""Training runs: the log, atomic checkpoints, and resuming a killed run exactly."""

import json

import numpy as np
import pytest

from keepout.learning import GraWoLF
from keepout.task.evaluate import evaluate
from keepout.task.players import make_player
from keepout.task.training import Run, TrainConfig, read_log
from keepout.task.trial import KeepoutMatch


class Killed(Exception):
    pass


def config(trials: int) -> TrainConfig:
    return TrainConfig(trials=trials, checkpoint_every=3, seed=11)


def test_a_killed_run_resumes_to_the_same_result(tmp_path):
    whole = Run(config(9), tmp_path / "whole").train()

    def kill_after_trial_7(k, record):
        if k == 7:
            raise Killed  # after the checkpoint at 6, with trials 6 and 7 in the log

    with pytest.raises(Killed):
        Run(config(9), tmp_path / "killed").train(kill_after_trial_7)
    assert len(read_log(tmp_path / "killed" / "trials.jsonl")) == 8
    with (tmp_path / "killed" / "trials.jsonl").open("a") as log:
        log.write('{"trial": 8, "outc')  # a line cut off by the kill
    resumed = Run(config(9), tmp_path / "killed", resume=True).train()

    assert read_log(tmp_path / "whole" / "trials.jsonl") == read_log(
        tmp_path / "killed" / "trials.jsonl"
    )
    for side in ("attacker", "defender"):
        a, b = GraWoLF.load(whole.policies[side]), GraWoLF.load(resumed.policies[side])
        assert np.array_equal(a.w, b.w) and np.array_equal(a.theta, b.theta)
        assert (a.updates, a.winning_updates) == (b.updates, b.winning_updates)


def test_a_log_written_before_the_hash_still_resumes(tmp_path):
    """Lines without the per-trial hash (older logs) are read and kept; the trials after
    the checkpoint get theirs, the same as a fresh run's."""
    Run(config(3), tmp_path / "old").train()
    Run(config(4), tmp_path / "new").train()
    log = tmp_path / "old" / "trials.jsonl"
    old = read_log(log)
    log.write_text("".join(json.dumps({k: v for k, v in r.items() if k != "hash"}) + "\n"
                           for r in old))
    Run(config(4), tmp_path / "old", resume=True).train()
    resumed, fresh = read_log(log), read_log(tmp_path / "new" / "trials.jsonl")
    assert [r.get("hash") for r in resumed[:3]] == [None] * 3
    assert resumed[3] == fresh[3]


def test_log_has_one_record_per_trial_with_learning_statistics(tmp_path):
    Run(TrainConfig(trials=4, checkpoint_every=2), tmp_path).train()
    records = read_log(tmp_path / "trials.jsonl")
    assert [r["trial"] for r in records] == [0, 1, 2, 3]
    for r in records:
        assert r["outcome"] in ("scored", "timeout", "collision")
        assert 0 < r["time"] <= 10.0
        assert 0.0 <= r["attacker_return"] <= 1.0
        assert 0.0 <= r["attacker_entropy"] <= np.log(7) + 1e-9
        assert r["defender_winning_fraction"] is None or 0 <= r["defender_winning_fraction"] <= 1
        assert len(r["hash"]) == 16 and int(r["hash"], 16) >= 0
    assert len({r["hash"] for r in records}) == 4
    stored = json.loads((tmp_path / "config.json").read_text())
    assert TrainConfig.from_dict(stored) == TrainConfig(trials=4, checkpoint_every=2)
    assert sorted(p.name for p in (tmp_path / "checkpoint").iterdir()) == [
        "attacker-0000004.npz", "defender-0000004.npz", "state.json"]


def test_refuses_to_overwrite_or_resume_the_wrong_run(tmp_path):
    Run(TrainConfig(trials=1), tmp_path).train()
    with pytest.raises(ValueError, match="already holds a run"):
        Run(TrainConfig(trials=1), tmp_path)
    with pytest.raises(ValueError, match="differs from the settings given"):
        Run(TrainConfig(trials=2, seed=5), tmp_path, resume=True)
    with pytest.raises(ValueError, match="nothing to resume"):
        Run(TrainConfig(trials=1), tmp_path / "empty", resume=True)
    (tmp_path / "checkpoint" / "state.json").write_text("{not json")
    with pytest.raises(ValueError, match="corrupt checkpoint state"):
        Run(TrainConfig(trials=2), tmp_path, resume=True)


def test_saved_policies_play_frozen_and_only_their_own_side(tmp_path):
    summary = Run(TrainConfig(trials=2), tmp_path).train()
    config = TrainConfig().keepout
    frozen = make_player(str(summary.policies["defender"]), "defender", config)
    # a frozen policy does not learn: after trials its preferences are as saved, and the
    # same trials play the same again; the saved learner, loaded to learn, changes
    saved = GraWoLF.load(summary.policies["defender"])
    match, random_attacker = KeepoutMatch(config), make_player("random", "attacker", config)
    played = [evaluate(match, {"attacker": random_attacker, "defender": player}, 3, seed=4)
              for player in (frozen, frozen, saved)]
    assert not np.array_equal(frozen.theta, saved.theta)  # the learner moved on ...
    assert np.array_equal(frozen.theta, GraWoLF.load(summary.policies["defender"]).theta)
    assert played[0].results == played[1].results  # ... the frozen one did not
    with pytest.raises(ValueError, match="a defender policy cannot play attacker"):
        make_player(str(summary.policies["defender"]), "attacker", config)
    corrupt = tmp_path / "corrupt.npz"
    corrupt.write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="unreadable checkpoint"):
        make_player(str(corrupt), "attacker", config)
    with pytest.raises(ValueError, match="no saved policy"):
        make_player(str(tmp_path / "missing.npz"), "attacker", config)
