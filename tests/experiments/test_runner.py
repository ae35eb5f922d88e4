"""The sweep runner: completed runs are skipped, settings are checked, and a task whose worker
dies is retried and resumes from its own checkpoint, ending exactly as an uninterrupted run."""

import json
import os
import sys

import pytest
from ray import cloudpickle

from keepout.experiments.keepout_experiments import (
    KeepoutExperimentConfig,
    selfplay_task,
    selfplay_tasks,
)
from keepout.experiments.runner import Task, execute, run_sweep, stored_path, task_folder

cloudpickle.register_pickle_by_value(sys.modules[__name__])  # workers cannot import tests


def counting_task(params, folder, report, inputs):
    """Counts its executions in a file, and adds its inputs' values to its own."""
    with (folder.parent.parent / "executions.log").open("a") as log:
        log.write(params["name"] + "\n")
    report(1)
    return {"value": params["value"] + sum(r["value"] for r in inputs.values())}


def dying_selfplay(params, folder, report, inputs):
    """The real self-play task, whose worker kills itself after trial 6 on its first try."""
    marker = folder / "died-once"

    def report_or_die(done):
        if done == 6 and not marker.exists():
            marker.touch()
            os._exit(1)
        report(done)

    return selfplay_task(params, folder, report_or_die, inputs)


def test_completed_tasks_are_skipped(tmp_path, ray_local):
    tasks = [Task("a", counting_task, {"name": "a", "value": 1}, 1),
             Task("b", counting_task, {"name": "b", "value": 2}, 1, needs=("a",))]
    first = run_sweep(tasks, tmp_path, ray_local, show_progress=False)
    assert first["b"]["value"] == 3
    again = run_sweep(tasks, tmp_path, ray_local, show_progress=False)
    assert again["b"]["value"] == 3
    assert sorted((tmp_path / "executions.log").read_text().split()) == ["a", "b"]


def test_folder_with_other_settings_is_refused(tmp_path, ray_local):
    run_sweep([Task("a", counting_task, {"name": "a", "value": 1}, 1)], tmp_path, ray_local,
              show_progress=False)
    with pytest.raises(ValueError, match="other settings"):
        run_sweep([Task("a", counting_task, {"name": "a", "value": 5}, 1)], tmp_path,
                  ray_local, show_progress=False)


def test_dead_worker_is_retried_and_resumes_from_checkpoint(tmp_path, ray_local):
    cfg = KeepoutExperimentConfig(algorithms=("wolf",), runs=1, train_trials=12,
                                  freeze_at=(8, 12), checkpoint_every=4)
    (task,) = selfplay_tasks(cfg)
    dying = Task(task.key, dying_selfplay, task.params, task.cost)
    results = run_sweep([dying], tmp_path / "killed", ray_local, show_progress=False)
    folder = task_folder(tmp_path / "killed", task.key)
    assert (folder / "died-once").exists()
    # The uninterrupted reference, in-process.
    reference = tmp_path / "reference"
    expected = execute(task.fn, task.key, task.params, str(reference), None, [])
    assert results[task.key]["returns"] == expected["returns"]
    assert (folder / "trials.jsonl").read_text() == (reference / "trials.jsonl").read_text()
    assert json.loads((folder / "result.json").read_text())["returns"] == expected["returns"]
    assert all(stored_path(folder, p).is_file() for p in results[task.key]["frozen"]["8"].values())
