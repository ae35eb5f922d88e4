"""kill -9 of a real ``keepout train`` process in the middle of a checkpoint write and of a
log line, then a resume that ends byte for byte as the uninterrupted run; the campaign of
kills at random moments, two runs started on one folder at once, and a killed experiment
driver's Ray processes (expensive)."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from fault_kit import CLI_ARGS, REPO, assert_same_run, campaign, temporary_files, train


@pytest.mark.parametrize(("kind", "at"), [
    pytest.param("write", 4, id="mid-state-write"),
    pytest.param("log", 3, id="mid-log-line", marks=pytest.mark.expensive)])
def test_kill_mid_write_then_resume(tmp_path, reference, kind, at):
    """``write 4``: killed with the first checkpoint's state.json in its temporary file,
    so no checkpoint exists yet; ``log 3``: half of trial 2's line on disk after the
    checkpoint at 2."""
    out = tmp_path / "run"
    child = campaign.cli([*CLI_ARGS, "--out", str(out)], (kind, at))
    child.communicate()
    assert child.returncode == -signal.SIGKILL
    assert campaign.damaged_mid_write(out)
    if kind == "write":
        (left,) = temporary_files(out)
        assert left.startswith("checkpoint/.state.json.")
    train(out, resume=True)
    assert_same_run(out, reference)


@pytest.mark.expensive
def test_the_kill_campaign_loses_nothing(tmp_path):
    tally = campaign.campaign(tmp_path / "campaign", kills=8, seed=1)
    print(tally.line())
    assert tally.failures == []
    assert tally.survived == tally.tried >= 8 + 15 + 3
    assert tally.mid_write >= 15 + 3


@pytest.mark.expensive
def test_two_runs_started_on_one_empty_folder(tmp_path):
    out = tmp_path / "run"
    args = [*CLI_ARGS[:2], "8", *CLI_ARGS[3:], "--out", str(out)]  # eight trials
    children = [campaign.cli(args) for _ in range(2)]
    results = [(child.wait(), child.stderr.read()) for child in children]
    codes = sorted(code for code, _ in results)
    assert codes == [0, 2], results
    refused = next(err for code, err in results if code == 2)
    assert "in use by another keepout process (pid" in refused or "already holds" in refused
    lines = (out / "trials.jsonl").read_text().splitlines()
    assert [json.loads(line)["trial"] for line in lines] == list(range(8))


DRIVER = """
import os, sys, time
import ray
from keepout.experiments.runner import RayOptions, connect
connect(RayOptions(num_cpus=1))
@ray.remote
def pid():
    return os.getpid()
print(ray.get(pid.remote()), flush=True)
time.sleep(300)
"""


@pytest.mark.expensive
def test_a_killed_experiment_driver_leaves_no_ray_process():
    from keepout.experiments.reaper import descendants

    driver = subprocess.Popen([sys.executable, "-c", DRIVER], cwd=REPO, text=True,
                              env={**os.environ, "PYTHONPATH": str(REPO)},
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    worker = int(driver.stdout.readline())
    ray_processes = descendants(driver.pid)
    assert worker in ray_processes and len(ray_processes) >= 4
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    deadline = time.monotonic() + 30
    alive = set(ray_processes)
    while alive and time.monotonic() < deadline:
        time.sleep(0.5)
        alive = {pid for pid in alive if os.path.exists(f"/proc/{pid}")
                 and not open(f"/proc/{pid}/stat").read().split(") ")[1].startswith("Z")}
    assert alive == set(), [open(f"/proc/{p}/cmdline").read() for p in alive]
