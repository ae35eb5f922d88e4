"""A sweep on a real local Ray cluster (a head and a second worker node, each with its own
temp dir), the worker node killed mid-sweep: the sweep completes with every task's result
once, nothing lost or duplicated, and the cluster is stopped afterwards (expensive: two Ray
nodes start, about a minute or more)."""

import csv
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil
import pytest

ROOT = Path(__file__).parents[2]
SIZES = ('sizes = [3]\nruns = 3\ntrain_games = 400\nsnapshot_every = 100\n'
         'challenger_games = 200\neval_games = 100\ncurve_size = 3\ncurve_every = 100\n'
         'curve_eval_games = 50\nalgorithms = ["wolf", "fast"]\n')


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def ray_cli(*args: str, env: dict) -> None:
    ray = Path(sys.executable).with_name("ray")
    subprocess.run([str(ray), *args], check=True, env=env, timeout=180,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def node_processes(temp_dir: str) -> list[psutil.Process]:
    """The processes of the Ray node whose temp dir is ``temp_dir`` (their command lines
    name it), with their children (workers rename themselves ``ray::...``)."""
    found = {}
    for proc in psutil.process_iter(["cmdline"]):
        try:
            if any(temp_dir in part for part in proc.info["cmdline"] or ()):
                found[proc.pid] = proc
                for child in proc.children(recursive=True):
                    found[child.pid] = child
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
    return list(found.values())


def kill_node(temp_dir: str) -> int:
    procs = node_processes(temp_dir)
    for proc in procs:
        try:
            proc.send_signal(signal.SIGKILL)
        except psutil.NoSuchProcess:
            pass
    psutil.wait_procs(procs, timeout=30)
    return len(procs)


@pytest.mark.expensive
def test_a_sweep_survives_losing_a_worker_node(tmp_path):
    head_dir = tempfile.mkdtemp(prefix="kh", dir="/tmp")  # short: Ray's socket paths
    worker_dir = tempfile.mkdtemp(prefix="kw", dir="/tmp")
    port = free_port()
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    address = f"127.0.0.1:{port}"
    config = tmp_path / "sizes.toml"
    config.write_text(SIZES)
    out = tmp_path / "shared"  # both nodes' tasks write here: one machine, one filesystem
    sweep = None
    try:
        ray_cli("start", "--head", f"--port={port}", "--num-cpus=1", f"--temp-dir={head_dir}",
                "--include-dashboard=false", env=env)
        ray_cli("start", f"--address={address}", "--num-cpus=1", f"--temp-dir={worker_dir}",
                env=env)
        assert node_processes(worker_dir), "the worker node did not start"
        sweep = subprocess.Popen(
            [sys.executable, "-m", "keepout", "experiment", "improvement", "--game",
             "goofspiel", "--config", str(config), "--out", str(out), "--address", address,
             "--max-retries", "3", "--quiet"],
            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 300
        while not list(out.glob("runs/*/result.json")):  # some tasks done, others running
            assert sweep.poll() is None, sweep.communicate()
            assert time.monotonic() < deadline, "no task finished in 5 minutes"
            time.sleep(0.2)
        running = [p for p in out.glob("runs/*") if not (p / "result.json").exists()]
        assert kill_node(worker_dir) > 0
        stdout, stderr = sweep.communicate(timeout=600)
        assert sweep.returncode == 0, stderr[-3000:]
        assert running, "the kill came after every task had finished"
    finally:
        if sweep is not None and sweep.poll() is None:
            sweep.kill()
        kill_node(worker_dir)
        kill_node(head_dir)
        stopped = not node_processes(head_dir) and not node_processes(worker_dir)
        shutil.rmtree(head_dir, ignore_errors=True)
        shutil.rmtree(worker_dir, ignore_errors=True)
    assert stopped  # the cluster is gone
    tasks = sorted(p.name for p in out.glob("runs/*"))
    assert all((out / "runs" / key / "result.json").is_file() for key in tasks)
    with (out / "improvement" / "results.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert rows and (out / "improvement" / "report.md").is_file()
    keys = [tuple(row.values()) for row in rows]
    assert len(keys) == len(set(keys))  # no row twice
