"""A sweep folder can move (copied off a cluster, renamed): results name files relative to
their task's folder, so a moved half-finished sweep resumes and a moved finished one reports
and feeds new tasks. Results written with absolute paths are still read."""

import json
import shutil

import pytest

from keepout.experiments import goofspiel_experiments, keepout_experiments
from keepout.experiments.experiment import run_experiment
from keepout.experiments.files import write_json_atomic
from keepout.experiments.goofspiel_experiments import GoofspielExperimentConfig
from keepout.experiments.keepout_experiments import KeepoutExperimentConfig, challenger_task
from keepout.experiments.runner import execute, stored_path, task_folder

CFG = KeepoutExperimentConfig(algorithms=("wolf",), runs=1, train_trials=6, freeze_at=(6,),
                              challenger_trials=4, eval_trials=3, checkpoint_every=2, block=3)


class Stopped(Exception):
    """Stands for a worker killed part-way through a task."""


def _stop_after(trials: int):
    def report(done: int) -> None:
        if done > trials:
            raise Stopped

    return report


def _named_paths(root):
    """Every string in the sweep's task and result files that starts with a '/'."""
    found = []

    def walk(value):
        if isinstance(value, dict):
            for item in value.values():
                walk(item)
        elif isinstance(value, list):
            for item in value:
                walk(item)
        elif isinstance(value, str) and value.startswith("/"):
            found.append(value)

    for path in [*root.glob("runs/*/result.json"), *root.glob("runs/*/task.json")]:
        walk(json.loads(path.read_text()))
    return found


def test_moved_sweeps_resume_and_report(tmp_path, ray_local):
    experiments = keepout_experiments.experiments(CFG)
    challengers = experiments["challengers"]
    reference = tmp_path / "reference"
    results = {}
    for task in challengers.tasks:  # in-process, uninterrupted
        results[task.key] = execute(task.fn, task.key, task.params,
                                    str(task_folder(reference, task.key)), None,
                                    list(task.needs), *(results[k] for k in task.needs))
    table = (run_experiment(challengers, reference, ray_local, show_progress=False).parent
             / "results.csv").read_text()

    # Half-finished: self-play and the attacker's challenger done, the defender's challenger
    # stopped after its checkpoint at trial 2 (in-process, as a killed worker leaves it).
    start = tmp_path / "start"
    selfplay, attacker, defender = challengers.tasks
    assert (attacker.params["side"], defender.params["side"]) == ("attacker", "defender")
    done = execute(selfplay.fn, selfplay.key, selfplay.params,
                   str(task_folder(start, selfplay.key)), None, [])
    execute(attacker.fn, attacker.key, attacker.params, str(task_folder(start, attacker.key)),
            None, [selfplay.key], done)
    folder = task_folder(start, defender.key)
    write_json_atomic(folder / "task.json", defender.params)
    with pytest.raises(Stopped):
        challenger_task(defender.params, folder, _stop_after(2), {selfplay.key: done})
    assert (folder / "challenger" / "checkpoint" / "state.json").is_file()
    assert not (folder / "result.json").exists()

    moved = tmp_path / "moved"
    shutil.move(start, moved)
    report = run_experiment(challengers, moved, ray_local, show_progress=False)
    assert (report.parent / "results.csv").read_text() == table
    assert _named_paths(moved) == []

    # Finished, moved again: the report is rebuilt, and new tasks read the moved policies.
    again = tmp_path / "again"
    shutil.move(moved, again)
    report = run_experiment(challengers, again, ray_local, show_progress=False)
    assert (report.parent / "results.csv").read_text() == table
    improvement = run_experiment(experiments["improvement"], again, ray_local,
                                 show_progress=False)
    assert "## Claims" in improvement.read_text()
    assert _named_paths(again) == []


def test_absolute_paths_of_older_results(tmp_path):
    folder = tmp_path / "sweep" / "runs" / "selfplay-wolf-r00"
    policy = folder / "frozen-00006" / "attacker.npz"
    policy.parent.mkdir(parents=True)
    policy.write_bytes(b"")
    old = "/cluster/scratch/sweep/runs/selfplay-wolf-r00/frozen-00006/attacker.npz"
    assert stored_path(folder, old) == policy  # rebased into the sweep where it lies now
    assert stored_path(folder, str(policy)) == policy  # a sweep that never moved
    assert stored_path(folder, "frozen-00006/attacker.npz") == policy
    with pytest.raises(ValueError, match="does not exist.*result.json"):
        stored_path(folder, "/cluster/scratch/sweep/runs/selfplay-wolf-r00/gone/attacker.npz")


def test_moved_goofspiel_sweep_feeds_new_tasks(tmp_path, ray_local):
    cfg = GoofspielExperimentConfig(sizes=(3,), algorithms=("wolf",), runs=1, train_games=20,
                                    snapshot_every=10, challenger_games=10, eval_games=10,
                                    table_size=4096)
    experiments = goofspiel_experiments.experiments(cfg)
    start = tmp_path / "start"
    run_experiment(experiments["challengers"], start, ray_local, show_progress=False)
    moved = tmp_path / "moved"
    shutil.move(start, moved)
    report = run_experiment(experiments["improvement"], moved, ray_local, show_progress=False)
    assert "## Claims" in report.read_text()
    assert _named_paths(moved) == []
