"""Checkpoints: exact round trip, atomic writes, clear errors for bad files."""

from __future__ import annotations

import json

import numpy as np
import pytest

from keepout.learning.grawolf import GraWoLF, keepout_config
from keepout.learning.persistence import load_checkpoint, save_checkpoint
from keepout.learning.tiles import TileCoder, TilingGroup


def trained(seed: int = 0) -> GraWoLF:
    learner = GraWoLF(keepout_config(512))
    rng = np.random.default_rng(seed)
    for _ in range(20):
        learner.begin_episode()
        for step in range(5):
            learner.act(rng.integers(0, 512, size=(7, 16)), rng)
            learner.observe(float(rng.normal()), 0.1, done=step == 4)
    return learner


def test_round_trip_then_identical_learning(tmp_path):
    learner = trained()
    coder = TileCoder([TilingGroup((0, 1), (0.8, 0.8), 16)], 512)
    path = tmp_path / "attacker.npz"
    learner.save(path, extra={"tiles": coder.to_dict()})
    loaded = GraWoLF.load(path, table_size=512)
    assert loaded.config == learner.config
    assert (loaded.updates, loaded.winning_updates) == (learner.updates, learner.winning_updates)
    assert np.array_equal(loaded.w, learner.w) and np.array_equal(loaded.theta, learner.theta)
    idx = np.arange(512)
    assert np.array_equal(loaded.average_theta(idx), learner.average_theta(idx))
    assert TileCoder.from_dict(loaded.extra["tiles"]).to_dict() == coder.to_dict()
    # Both continue identically from the same generator state.
    for agent in (learner, loaded):
        rng = np.random.default_rng(42)
        agent.begin_episode()
        for step in range(4):
            agent.act(rng.integers(0, 512, size=(7, 16)), rng)
            agent.observe(1.0, 0.1, done=step == 3)
    # bit for bit, average parameters included: a resumed run is the uninterrupted run
    assert np.array_equal(loaded.theta, learner.theta)
    assert np.array_equal(loaded.w, learner.w)
    assert np.array_equal(loaded.average_theta(idx), learner.average_theta(idx))
    assert [p.name for p in tmp_path.iterdir()] == ["attacker.npz"]  # no temp files left


def test_corrupt_file_raises_value_error(tmp_path):
    path = tmp_path / "bad.npz"
    path.write_bytes(b"not a zip at all" * 10)
    with pytest.raises(ValueError, match="unreadable"):
        GraWoLF.load(path)
    good = tmp_path / "good.npz"
    trained().save(good)
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[:200])
    with pytest.raises(ValueError):
        GraWoLF.load(truncated)


def test_missing_file_raises_value_error(tmp_path):
    with pytest.raises(ValueError):
        GraWoLF.load(tmp_path / "absent.npz")


def test_mismatched_checkpoints_raise_value_error(tmp_path):
    path = tmp_path / "a.npz"
    trained().save(path)
    with pytest.raises(ValueError, match="table size"):
        GraWoLF.load(path, table_size=1024)
    other = tmp_path / "other.npz"
    save_checkpoint(other, "keepout.phc", {}, {"q": np.zeros(3)})
    with pytest.raises(ValueError, match="format"):
        GraWoLF.load(other)
    np.savez(tmp_path / "plain.npz", w=np.zeros(3))
    with pytest.raises(ValueError, match="no header"):
        GraWoLF.load(tmp_path / "plain.npz")
    header = {"format": "keepout.grawolf", "version": 99}
    np.savez(tmp_path / "future.npz", __header__=np.array(json.dumps(header)))
    with pytest.raises(ValueError, match="version"):
        GraWoLF.load(tmp_path / "future.npz")
    header, arrays = load_checkpoint(path, "keepout.grawolf")
    arrays["theta"] = arrays["theta"][:10]
    save_checkpoint(tmp_path / "short.npz", "keepout.grawolf",
                    {k: v for k, v in header.items() if k not in ("format", "version")}, arrays)
    with pytest.raises(ValueError, match="shape"):
        GraWoLF.load(tmp_path / "short.npz")


def test_no_pickle_in_checkpoints(tmp_path):
    path = tmp_path / "a.npz"
    trained().save(path)
    with np.load(path, allow_pickle=False) as data:
        assert all(data[name].dtype != object for name in data.files)
