"""``keepout record``: the .rrd file is read back and checked for what it must hold."""

from __future__ import annotations

import os
import subprocess
from collections import defaultdict
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from keepout.cli import main
from keepout.learning import UniformPolicy
from keepout.learning.policy import GibbsPolicy
from keepout.sim import World
from keepout.task.recording import (
    BALL,
    DECISION_SCALARS,
    FIELD_OUTLINE,
    KEEPOUT_CIRCLE,
    OUTCOME,
    Trails,
    check_output_path,
    outcome_text,
    plan_path,
    record,
    scalar_path,
    trail_path,
    tree_segments,
    true_path,
    view_path,
)
from keepout.task.trial import SIDES, KeepoutMatch

TRIALS = 2


def read_entities(path) -> dict[str, pa.Table]:
    """Every entity's rows in the first recording of ``path``, as one table each (rows of
    other archetypes, a static style or a clear, hold nulls in the columns they lack)."""
    batches = defaultdict(list)
    for chunk in RrdReader(path).stream():
        batches[chunk.entity_path.lstrip("/")].append(chunk.to_record_batch())
    return {entity: pa.concat_tables([pa.Table.from_batches([b]) for b in batch],
                                     promote_options="default")
            for entity, batch in batches.items()}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    match = KeepoutMatch()
    path = tmp_path_factory.mktemp("rec") / "trials.rrd"
    # the defender a frozen Gibbs policy of random preferences: probabilities not all equal
    theta = np.random.default_rng(0).normal(scale=0.2, size=match.config.table_size)
    players = {"attacker": UniformPolicy(), "defender": GibbsPolicy(theta)}
    results = record(match, players, TRIALS, seed=0, path=path)
    return match, path, results, read_entities(path)


def test_recording_holds_every_layer(recorded):
    _, _, _, entities = recorded
    expected = {FIELD_OUTLINE, KEEPOUT_CIRCLE, OUTCOME}
    for side in SIDES:
        expected |= {true_path(side), f"{true_path(side)}/heading"}
        expected |= {f"{view_path(side)}/{leaf}" for leaf in (
            "own_predicted", "opponent_latent", "opponent_extrapolated", "action_points",
            "chosen", "target", "probabilities", "action")}
        expected |= {f"{plan_path(side)}/path", f"{plan_path(side)}/tree"}
    assert expected <= set(entities)


def test_one_row_per_frame_and_trials_in_sequence(recorded):
    match, _, results, entities = recorded
    frames = [round(r.duration / match.world.frame_dt) for r in results]
    poses = entities[true_path("attacker")]
    assert poses.num_rows == sum(frames)
    trial = np.array(poses.column("trial").to_pylist())
    assert [int(np.sum(trial == k)) for k in range(TRIALS)] == frames
    time = np.array(poses.column("sim_time").cast(pa.int64()).to_pylist())
    assert time[trial == 0].max() < time[trial == 1].min()  # trials never overlap


def test_outcome_logged_at_each_trial_end(recorded):
    _, _, results, entities = recorded
    texts = [t[0] for t in entities[OUTCOME].column("TextLog:text").to_pylist()]
    ends = [t for t in texts if " begins" not in t]
    assert ends == [outcome_text(k, r) for k, r in enumerate(results)]
    assert ends[0].startswith(f"trial 0: {results[0].outcome.value} after")


def test_views_hold_seven_points_and_probabilities(recorded):
    """Every frame once a side has decided: its seven action points and its policy's seven
    probabilities, which sum to one (the defender's, of random preferences, unequal)."""
    match, _, results, entities = recorded
    n = match.config.n_actions
    for side in SIDES:
        points = entities[f"{view_path(side)}/action_points"].column("Points2D:positions")
        assert {len(row) for row in points.to_pylist()} == {n}
        bars = entities[f"{view_path(side)}/probabilities"].column("BarChart:values")
        rows = [row[0] for row in bars.to_pylist()]
        assert len(rows) > sum(r.decisions[side] for r in results)  # a row every frame
        for row in rows:
            assert row["shape"] == [n]
            values = np.asarray(row["buffer"])
            assert values.shape == (n,) and np.all(values >= 0)
            assert values.sum() == pytest.approx(1.0, abs=1e-9)
        spread = max(np.ptp(row["buffer"]) for row in rows)
        assert (spread > 0.01) == (side == "defender")


def rerun_cli() -> Path:
    """The ``rerun`` command line that the rerun-sdk package installs beside itself (its
    ``rerun_cli`` module), found through the package rather than PATH, so that a missing
    one is a failure with its reason, never a silent skip."""
    try:
        import rerun_cli as package
    except ImportError as error:
        pytest.fail(f"rerun-sdk installs no rerun_cli module ({error}); reinstall rerun-sdk")
    binary = Path(package.__file__).parent / ("rerun.exe" if os.name == "nt" else "rerun")
    assert binary.is_file(), f"rerun-sdk's command line {binary} is missing; reinstall rerun-sdk"
    return binary


def _rows(table: pa.Table, column: str) -> list[tuple[int, int, object]]:
    """(trial, sim_time in ns, value) of the rows that hold ``column``."""
    trial, time = table.column("trial").to_pylist(), table.column("sim_time").cast(pa.int64())
    return [(k, t, v) for k, t, v in zip(trial, time.to_pylist(),
                                         table.column(column).to_pylist(), strict=True)
            if v is not None]


def test_trails_follow_each_robots_true_path(recorded):
    match, _, results, entities = recorded
    frames = [round(r.duration / match.world.frame_dt) for r in results]
    for side in SIDES:
        centres = {t: c[0] for _, t, c in _rows(entities[true_path(side)], "Ellipses2D:centers")}
        strips = _rows(entities[trail_path(side)], "LineStrips2D:strips")
        # a strip from a trial's second frame on, each ending where the robot is
        assert [sum(k == trial for k, _, _ in strips) for trial in range(TRIALS)] == [
            f - 1 for f in frames]
        for _, time, (strip,) in strips:
            np.testing.assert_allclose(strip[-1], centres[time], atol=1e-6)
        lengths = [len(strip[0]) for _, _, strip in strips]
        assert lengths[: frames[0] - 1] == list(range(2, frames[0] + 1))
        assert lengths[frames[0] - 1] == 2  # the next trial starts a new trail
        cleared = _rows(entities[trail_path(side)], "Clear:is_recursive")
        assert [k for k, _, _ in cleared] == list(range(TRIALS))


def test_ball_trail(tmp_path):
    world = World([("attacker", "omni")], ball=True, ball_position=(0.0, 0.0))
    path = tmp_path / "ball.rrd"
    recording = rr.RecordingStream("keepout-test")
    recording.save(path)
    trails = Trails(recording, world, seconds=0.1)
    world.data.qvel[world._ball_qvel] = 1.0  # rolling along +x, m/s
    for frame in range(8):
        recording.set_time("frame", sequence=frame)
        world.step_frame()
        trails.log(world)
    recording.flush()
    recording.disconnect()
    strips = [s[0] for s in read_entities(path)[trail_path(BALL)]
              .column("LineStrips2D:strips").to_pylist()]
    assert [len(s) for s in strips] == [2, 3, 4, 4, 4, 4, 4]  # 0.1 s: four frames
    xs = [point[0] for point in strips[-1]]
    assert all(b > a for a, b in zip(xs, xs[1:], strict=False))  # the trail follows the ball


def test_blueprint_plots_the_decision_scalars(recorded):
    match, path, _, entities = recorded
    reader = RrdReader(path)
    (store,) = reader.blueprints()
    views: dict[str, dict] = defaultdict(dict)
    for chunk in reader.stream(store=store):
        batch = chunk.to_record_batch()
        view = chunk.entity_path.removesuffix("/ViewContents")
        for name in ("ViewBlueprint:class_identifier", "ViewContents:query"):
            if name in batch.schema.names:
                views[view][name] = batch.column(name).to_pylist()[0]
    plotted = {query for v in views.values()
               if v.get("ViewBlueprint:class_identifier") == ["TimeSeries"]
               for query in v["ViewContents:query"]}
    expected = {f"/{scalar_path(s, leaf)}" for s in SIDES for leaf, _, _ in DECISION_SCALARS}
    assert plotted == expected
    n = match.config.n_actions
    for side in SIDES:
        values = {leaf: np.array([v[0] for _, _, v in _rows(entities[scalar_path(side, leaf)],
                                                             "Scalars:scalars")])
                  for leaf, _, _ in DECISION_SCALARS}
        assert values["action"].size and set(values["action"]) <= set(range(n))
        if side == "attacker":  # uniform: every action has probability 1/n, entropy ln n
            np.testing.assert_allclose(values["chosen_probability"], 1 / n)
            np.testing.assert_allclose(values["entropy"], np.log(n))
        else:  # the fixture's Gibbs defender: a policy of unequal probabilities
            assert np.all((values["chosen_probability"] > 0) & (values["chosen_probability"] < 1))
            assert np.ptp(values["chosen_probability"]) > 0.01
            assert np.all((values["entropy"] > 0) & (values["entropy"] < np.log(n) - 1e-6))


def test_file_verifies_with_rerun_cli(recorded, tmp_path):
    """``rerun rrd verify`` accepts the file (and, to show it can refuse one, not a copy cut
    short; it counts a file that is no recording at all as none, hence the count)."""
    _, path, _, _ = recorded

    def verify(file: Path) -> subprocess.CompletedProcess:
        return subprocess.run([str(rerun_cli()), "rrd", "verify", str(file)],
                              capture_output=True, text=True, timeout=60)

    done = verify(path)
    assert done.returncode == 0 and "1 file verified" in done.stdout + done.stderr, done
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    assert verify(cut).returncode != 0


def test_tree_segments_by_hand():
    nodes = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    segments = tree_segments(nodes, np.array([-1, 0, 1]))
    np.testing.assert_array_equal(segments, [[[1, 0], [0, 0]], [[1, 1], [1, 0]]])
    assert tree_segments(nodes[:1], np.array([-1])).shape == (0, 2, 2)


def test_bad_paths_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match=r"\.rrd"):
        check_output_path(tmp_path / "trials.txt")
    with pytest.raises(ValueError, match="does not exist"):
        check_output_path(tmp_path / "missing" / "trials.rrd")
    (tmp_path / "dir.rrd").mkdir()
    with pytest.raises(ValueError, match="is a folder"):
        check_output_path(tmp_path / "dir.rrd")


def test_record_command(tmp_path, capsys):
    """``--out`` is a folder (made if missing) holding recording.rrd; ``--file`` names the
    file itself; a progress bar counts the trials (not with --quiet)."""
    out = tmp_path / "new" / "recording.rrd"
    code = main(["record", "--attacker", "random", "--defender", "random", "--trials", "2",
                 "--seed", "0", "--out", str(out.parent)])
    assert code == 0 and out.is_file()
    captured = capsys.readouterr()
    assert "recording written to" in captured.out
    assert "2/2" in captured.err  # the progress bar
    other = tmp_path / "cli.rrd"
    assert main(["record", "--trials", "1", "--file", str(other), "--quiet"]) == 0
    assert other.is_file() and "2/2" not in capsys.readouterr().err
    texts = [t[0] for t in read_entities(out)[OUTCOME].column("TextLog:text").to_pylist()]
    assert any(t.startswith("trial 0: ") for t in texts) and texts[-1].startswith("trial 1: ")


def test_record_command_rejects_unknown_policy(tmp_path, capsys):
    code = main(["record", "--attacker", "nobody", "--file", str(tmp_path / "x.rrd")])
    assert code == 2
    assert "unknown player" in capsys.readouterr().err
