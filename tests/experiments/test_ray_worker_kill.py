"""A Ray worker killed with SIGKILL from outside, mid-sweep: Ray retries the task, which
resumes from its checkpoint and ends exactly as an uninterrupted run (expensive: Ray, and
two self-play runs)."""

import os
import signal
import sys
import threading
import time

import pytest
from ray import cloudpickle

from keepout.experiments.keepout_experiments import (
    KeepoutExperimentConfig,
    selfplay_task,
    selfplay_tasks,
)
from keepout.experiments.runner import Task, execute, run_sweep, task_folder

cloudpickle.register_pickle_by_value(sys.modules[__name__])  # workers cannot import tests


def waiting_selfplay(params, folder, report, inputs):
    """The real self-play task; on its first try it names its pid after trial 6 and waits
    for the kill."""
    marker = folder / "worker.pid"

    def report_or_wait(done):
        if done == 6 and not marker.exists():
            marker.write_text(str(os.getpid()))
            time.sleep(300)
        report(done)

    return selfplay_task(params, folder, report_or_wait, inputs)


def kill_when_named(marker, stop):
    while not stop.is_set():
        if marker.is_file() and marker.read_text():
            os.kill(int(marker.read_text()), signal.SIGKILL)
            return
        time.sleep(0.1)


@pytest.mark.expensive
def test_a_worker_killed_from_outside_is_retried_and_loses_nothing(tmp_path, ray_local):
    cfg = KeepoutExperimentConfig(algorithms=("wolf",), runs=1, train_trials=8,
                                  freeze_at=(8,), checkpoint_every=4)
    (task,) = selfplay_tasks(cfg)
    folder = task_folder(tmp_path / "killed", task.key)
    stop = threading.Event()
    killer = threading.Thread(target=kill_when_named, args=(folder / "worker.pid", stop))
    killer.start()
    try:
        results = run_sweep([Task(task.key, waiting_selfplay, task.params, task.cost)],
                            tmp_path / "killed", ray_local, show_progress=False)
    finally:
        stop.set()
        killer.join()
    assert (folder / "worker.pid").is_file()
    reference = tmp_path / "reference"
    expected = execute(task.fn, task.key, task.params, str(reference), None, [])
    assert results[task.key]["returns"] == expected["returns"]
    assert (folder / "trials.jsonl").read_bytes() == (reference / "trials.jsonl").read_bytes()
    assert not list(folder.rglob(".*.tmp"))
