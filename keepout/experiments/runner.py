"""A sweep of independent runs on Ray: skip what is done, retry what died, one progress bar.

Each :class:`Task` is one Ray task that writes into its own folder ``root/runs/<key>``.
A task is complete when its ``result.json`` exists (written atomically, last), so a
stopped sweep started again submits only the rest. A worker that dies (killed, out of
memory, a node lost) is retried up to ``max_retries`` times by Ray; task functions resume
from their own checkpoints in the folder, so a retry redoes only the work since the last
one. Tasks may need other tasks' results (``needs``): they are passed as Ray object
references, so Ray starts a task as soon as its inputs exist, and independent chains
pipeline across cores.

A task function has the signature ``fn(params, folder, report, inputs) -> dict``:
``params`` its JSON settings, ``report(done)`` progress in units of its ``cost``, and
``inputs`` the results of the tasks it needs, by key. It must be a module-level function
(Ray ships it to workers by reference). Paths in a result are relative to the task's folder
(:func:`stored_path`, :func:`path_in_result`), so a sweep folder can be moved or copied off a
cluster and still resume and report.
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from keepout.experiments.files import write_json_atomic
from keepout.settings import check_fields, require

Report = Callable[[int], None]
TaskFn = Callable[[dict, Path, Report, dict[str, dict]], dict]
REPORT_INTERVAL = 0.5  # s between progress messages from one task


@dataclass(frozen=True)
class Task:
    """Attributes:
    key: unique name, also the folder ``runs/<key>``.
    fn: the work, a module-level function (see the module docstring).
    params: JSON-serialisable settings; stored as ``task.json``, and a folder holding a
        task of other settings is an error rather than a silent reuse.
    cost: units of work (trials, games) for the progress display.
    needs: keys of tasks whose results this one reads.
    """

    key: str
    fn: TaskFn
    params: dict
    cost: int
    needs: tuple[str, ...] = field(default=())


@dataclass(frozen=True)
class RayOptions:
    """Attributes:
    address: an existing cluster (``auto``, ``ray://host:10001``); None starts Ray locally.
    num_cpus: CPUs of the local instance (None: all); ignored with ``address``.
    max_retries: times a task whose worker died is run again.
    quiet: no Ray start-up lines and no worker output on the console (errors still show).
    """

    address: str | None = None
    num_cpus: int | None = None
    max_retries: int = 3
    quiet: bool = False

    def __post_init__(self) -> None:
        check_fields(self)
        require(self, "num_cpus", self.num_cpus is None or self.num_cpus >= 1, "at least 1")
        require(self, "max_retries", self.max_retries >= 0,
                "a non-negative integer (Ray reads -1 as retry forever)")


def connect(options: RayOptions) -> None:
    """Start or join Ray once per process (later calls reuse the connection)."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    import ray

    if ray.is_initialized():
        return
    hush = {"logging_level": logging.ERROR, "log_to_driver": False} if options.quiet else {}
    if options.address:
        ray.init(address=options.address, **hush)
    else:
        ray.init(num_cpus=options.num_cpus, include_dashboard=False, **hush)
        from keepout.experiments.reaper import watch

        watch()  # Ray's agents and workers would outlive a killed driver


def task_folder(root: Path, key: str) -> Path:
    return root / "runs" / key


def input_folder(folder: Path, key: str) -> Path:
    """The folder of task ``key`` of the sweep that holds the task folder ``folder``."""
    return folder.parent / key


def path_in_result(folder: Path, path: Path) -> str:
    """How a result stores ``path``: relative to the task's ``folder`` (POSIX separators;
    ``..`` reaches other tasks' folders), so the sweep folder can move."""
    return Path(os.path.relpath(Path(path).absolute(), Path(folder).absolute())).as_posix()


def stored_path(folder: Path, stored: str) -> Path:
    """The file a result of the task in ``folder`` names (:func:`path_in_result`).

    Results written before paths were relative hold absolute ones. Where such a path no
    longer exists (the sweep moved), its part after ``runs/<key>/`` is found in this sweep.
    """
    path = Path(stored)
    if not path.is_absolute():
        return folder / path
    if path.exists():
        return path
    parts = path.parts
    runs = [i for i, part in enumerate(parts[:-2]) if part == "runs"]
    if runs:
        rebased = folder.parent.joinpath(*parts[runs[-1] + 1:])
        if rebased.exists():
            return rebased
    raise ValueError(f"{folder / 'result.json'} names {stored}, which does not exist (a sweep "
                     f"written with absolute paths, then moved?): move it back, or remove "
                     f"that result.json to run the task again")


def completed(root: Path, task: Task) -> dict | None:
    """The stored result of a finished task, after checking it was run with these params."""
    folder = task_folder(root, task.key)
    spec_path = folder / "task.json"
    if spec_path.is_file():
        stored = read_json(spec_path)
        if stored != json.loads(json.dumps(task.params)):
            raise ValueError(f"{folder} holds a run with other settings than this sweep's; "
                             f"use another --out or remove it")
    result_path = folder / "result.json"
    return read_json(result_path) if result_path.is_file() else None


def read_json(path: Path) -> dict:
    """A task's stored JSON object, or an error naming the damaged file."""
    try:
        value = json.loads(path.read_text())
    except ValueError as error:
        raise ValueError(f"{path}: damaged ({error}); remove it to run the task again") from None
    if not isinstance(value, dict):
        raise ValueError(f"{path}: damaged (not a JSON object); remove it to run the task again")
    return value


def execute(fn: TaskFn, key: str, params: dict, folder: str, progress, names: Sequence[str],
            *inputs: dict) -> dict:
    """Run one task in a worker (or in-process when ``progress`` is None) and store its
    result last, atomically: its presence is what marks the task complete."""
    path = Path(folder)
    result_path = path / "result.json"
    if result_path.is_file():
        return json.loads(result_path.read_text())
    write_json_atomic(path / "task.json", params)
    last = [0.0]

    def report(done: int) -> None:
        now = time.monotonic()
        if progress is not None and now - last[0] >= REPORT_INTERVAL:
            last[0] = now
            progress.report.remote(key, done)

    start = time.perf_counter()
    result = fn(params, path, report, dict(zip(names, inputs, strict=True)))
    result = {**result, "wall_s": time.perf_counter() - start}
    write_json_atomic(result_path, result)
    return result


def _progress_actor():
    import ray

    @ray.remote(num_cpus=0)
    class Progress:
        """Latest progress of every running task, polled by the driver."""

        def __init__(self) -> None:
            self.done: dict[str, int] = {}

        def report(self, key: str, done: int) -> None:
            self.done[key] = done

        def snapshot(self) -> dict[str, int]:
            return dict(self.done)

    # On the driver's own node: a worker node lost mid-sweep must not take it along (its
    # tasks are retried elsewhere; the sweep's progress display stays).
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    here = NodeAffinitySchedulingStrategy(ray.get_runtime_context().get_node_id(), soft=False)
    return Progress.options(scheduling_strategy=here).remote()


def run_sweep(tasks: Sequence[Task], root: Path, options: RayOptions | None = None,
              description: str = "sweep", show_progress: bool = True,
              unit: str = "trial") -> dict[str, dict]:
    """Run every task not yet complete under ``root``; returns every task's result by key.

    Tasks must come in an order where each one's ``needs`` precede it.
    """
    from tqdm import tqdm

    options = options or RayOptions()
    keys = [task.key for task in tasks]
    if len(set(keys)) != len(keys):
        raise ValueError("task keys must be unique")
    results: dict[str, dict] = {}
    pending = []
    for task in tasks:
        stored = completed(root, task)
        if stored is None:
            pending.append(task)
        else:
            results[task.key] = stored
    cost = {task.key: task.cost for task in tasks}
    if pending:
        connect(options)  # before the clock: Ray's start-up is not the sweep's time
    bar = tqdm(total=sum(cost.values()), unit=unit, desc=description,
               disable=not show_progress, smoothing=0.05)
    bar.update(sum(cost[key] for key in results))
    if pending:
        _submit_and_wait(pending, root, options, results, cost, bar)
    bar.close()
    return results


def _submit_and_wait(pending: Sequence[Task], root: Path, options: RayOptions,
                     results: dict[str, dict], cost: dict[str, int], bar) -> None:
    connect(options)
    import ray

    remote = ray.remote(execute).options(max_retries=options.max_retries, num_cpus=1)
    progress = _progress_actor()
    refs: dict[str, object] = {}
    for task in pending:
        inputs = [refs[key] if key in refs else results[key] for key in task.needs]
        refs[task.key] = remote.remote(task.fn, task.key, task.params,
                                       str(task_folder(root, task.key)), progress,
                                       list(task.needs), *inputs)
    key_of = {ref: key for key, ref in refs.items()}
    waiting = list(refs.values())
    finished = sum(cost[key] for key in results)
    while waiting:
        ready, waiting = ray.wait(waiting, num_returns=1, timeout=REPORT_INTERVAL)
        for ref in ready:
            key = key_of[ref]
            results[key] = ray.get(ref)
            finished += cost[key]
        try:
            running = ray.get(progress.snapshot.remote())
        except ray.exceptions.RayError:  # progress only: the results come from the tasks
            running = {}
        bar.n = finished + sum(done for key, done in running.items() if key not in results)
        bar.refresh()
    ray.kill(progress)
