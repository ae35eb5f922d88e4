"""A run folder cannot be corrupted: one process at a time, and a damaged log, checkpoint or
stored configuration is refused, naming the file and the problem, with nothing on disk
changed; what a kill leaves behind (temporary files, stale checkpoints) is removed."""

import json
import os
import shutil
import signal
import subprocess
import sys

import pytest
from fault_kit import CONFIG, REPO, assert_same_run, snapshot, temporary_files, train

from keepout.lock import FolderBusy, FolderLock
from keepout.task.players import make_learner, policy_header
from keepout.task.training import Run

HOLD = ("import sys, time\nfrom keepout.lock import FolderLock\n"
        "lock = FolderLock(sys.argv[1])\nprint('locked', flush=True)\ntime.sleep(120)\n")


def holder(folder):
    """Another process holding ``folder``'s lock, until killed."""
    child = subprocess.Popen([sys.executable, "-c", HOLD, str(folder)], cwd=REPO,
                             stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "locked"
    return child


# -- two runs on one folder ------------------------------------------------------------------
def test_a_second_run_on_a_locked_folder_is_refused_naming_the_holder(tmp_path, killed):
    child = holder(killed)
    try:
        before = snapshot(killed)
        busy = rf"in use by another keepout process \(pid {child.pid}\)"
        with pytest.raises(FolderBusy, match=busy):
            Run(CONFIG, killed, resume=True)
        empty = tmp_path / "empty"
        child_two = holder(empty)
        try:
            with pytest.raises(FolderBusy, match=f"pid {child_two.pid}"):
                Run(CONFIG, empty)
        finally:
            child_two.kill()
        assert snapshot(killed) == before
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait()
    # The kernel released the killed holder's lock: the run opens.
    Run(CONFIG, killed, resume=True).close()


def test_a_run_holds_its_folder_for_its_whole_life(killed):
    run = Run(CONFIG, killed, resume=True)
    with pytest.raises(FolderBusy, match=f"pid {os.getpid()}"):
        Run(CONFIG, killed, resume=True)
    with pytest.raises(FolderBusy):
        FolderLock(killed)
    run.close()
    with FolderLock(killed):  # released by close()
        pass


# -- damaged logs ----------------------------------------------------------------------------
def _lines(folder):
    return (folder / "trials.jsonl").read_bytes().splitlines(keepends=True)


def _write(folder, lines):
    (folder / "trials.jsonl").write_bytes(b"".join(lines))


LOG_DAMAGE = {
    "cut short": (lambda ls: [ls[0], ls[1][:20] + b"\n", ls[2]], 2, "not valid JSON"),
    "garbled": (lambda ls: [b"\x00\xff garbage\n", *ls[1:]], 1, "not valid JSON"),
    "merged": (lambda ls: [ls[0][:-1] + ls[1], ls[2]], 1, "not valid JSON"),
    "lost": (lambda ls: [ls[1], ls[2]], 1, "trial 1 where trial 0 belongs"),
    "twice": (lambda ls: [ls[0], ls[0], ls[2]], 2, "trial 0 where trial 1 belongs"),
    "not an object": (lambda ls: [ls[0], b"[1, 2]\n", ls[2]], 2, "not a JSON object"),
    "no newline": (lambda ls: [ls[0], ls[1][:-1]], 2, "cut off"),
    "short": (lambda ls: [ls[0]], None, "has 1 trials, checkpoint has 2"),
}


@pytest.mark.parametrize("damage", list(LOG_DAMAGE))
def test_a_damaged_log_is_refused_naming_the_line_and_nothing_changes(killed, damage):
    change, line, message = LOG_DAMAGE[damage]
    _write(killed, change(_lines(killed)))
    before = snapshot(killed)
    where = "trials.jsonl" + (f", line {line}" if line else "")
    with pytest.raises(ValueError, match=f"{where}.*{message}|{message}") as caught:
        Run(CONFIG, killed, resume=True)
    assert str(killed / "trials.jsonl") in str(caught.value)
    assert snapshot(killed) == before


def test_a_missing_log_is_refused(killed):
    (killed / "trials.jsonl").unlink()
    before = snapshot(killed)
    with pytest.raises(ValueError, match="trials.jsonl is missing"):
        Run(CONFIG, killed, resume=True)
    assert snapshot(killed) == before


# -- damaged checkpoints ---------------------------------------------------------------------
def _state(folder):
    return json.loads((folder / "checkpoint" / "state.json").read_text())


def _set_state(folder, **changes):
    state = {**_state(folder), **changes}
    (folder / "checkpoint" / "state.json").write_text(json.dumps(state))


def _files(**files):
    return lambda folder: _set_state(folder, files=files)


def _npz(name, content):
    return lambda folder: (folder / "checkpoint" / name).write_bytes(content(folder))


def _outside(folder):
    elsewhere = folder.parent / "elsewhere"
    elsewhere.mkdir()
    target = folder / "checkpoint" / "attacker-0000002.npz"
    shutil.move(target, elsewhere / target.name)
    target.symlink_to(elsewhere / target.name)


def _learner(folder, variant="wolf", side="attacker", trials=2):
    learner = make_learner(variant, CONFIG.keepout, side)
    learner.save(folder / "checkpoint" / "attacker-0000002.npz",
                 {**policy_header(side, CONFIG.task), "trials": trials})


A, D = "attacker-0000002.npz", "defender-0000002.npz"
CHECKPOINT_DAMAGE = {
    "state not JSON": (lambda f: (f / "checkpoint" / "state.json").write_text("{not"),
                       "corrupt checkpoint state"),
    "state a list": (lambda f: (f / "checkpoint" / "state.json").write_text("[]"),
                     "not a JSON object"),
    "other format": (lambda f: _set_state(f, format="other"), "unknown format"),
    "negative count": (lambda f: _set_state(f, trials_done=-5), "trials_done must be"),
    "count a word": (lambda f: _set_state(f, trials_done="forty"), "trials_done must be"),
    "count a bool": (lambda f: _set_state(f, trials_done=True), "trials_done must be"),
    "count off the files": (lambda f: _set_state(f, trials_done=1), "expected 'attacker-0000001"),
    "path outside": (_files(attacker="../../elsewhere/" + A, defender=D), "names '../../"),
    "absolute path": (_files(attacker="/etc/passwd", defender=D), "names '/etc/passwd'"),
    "sides swapped": (_files(attacker=D, defender=A), f"names '{D}' for the attacker"),
    "side missing": (_files(attacker=A), "no checkpoint for the defender"),
    "side unknown": (_files(attacker=A, defender=D, ball=A), "'ball', which has no learner"),
    "symlink outside": (_outside, "lies outside"),
    "file missing": (lambda f: (f / "checkpoint" / A).unlink(), "unreadable checkpoint"),
    "file cut short": (_npz(A, lambda f: (f / "checkpoint" / A).read_bytes()[:300]),
                       "unreadable checkpoint"),
    "file garbage": (_npz(A, lambda f: os.urandom(4000)), "not an .npz archive"),
    "file a pickle": (_npz(A, lambda f: b"\x80\x04\x95" + os.urandom(100)),
                      "not an .npz archive"),
    "file of the other side": (_npz(A, lambda f: (f / "checkpoint" / D).read_bytes()),
                               "a defender policy cannot play attacker"),
    "file of other settings": (lambda f: _learner(f, "fast"), "learner of other settings"),
    "file saved later": (lambda f: _learner(f, trials=4), "saved at trial 4"),
    "config not JSON": (lambda f: (f / "config.json").write_text("{"), "config.json: "),
    "config trials a word": (lambda f: _edit_config(f, trials="forty"),
                             "trials must be an integer, got 'forty'"),
    "config rule a string": (lambda f: _edit_config(f, keepout={"collision_rule": "no"}),
                             "keepout.collision_rule must be true or false"),
    "config unknown key": (lambda f: _edit_config(f, speed=3), "unknown training settings"),
    "config a list": (lambda f: (f / "config.json").write_text("[1]"), "must be a table"),
}


def _edit_config(folder, **changes):
    spec = json.loads((folder / "config.json").read_text())
    for key, value in changes.items():
        spec[key] = {**spec[key], **value} if isinstance(value, dict) else value
    (folder / "config.json").write_text(json.dumps(spec))


@pytest.mark.parametrize("damage", list(CHECKPOINT_DAMAGE))
def test_a_damaged_checkpoint_is_refused_and_nothing_changes(killed, damage):
    change, message = CHECKPOINT_DAMAGE[damage]
    change(killed)
    before = snapshot(killed)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(".", r"\.")):
        Run(CONFIG, killed, resume=True)
    assert snapshot(killed) == before


def test_a_resume_below_the_trials_done_is_refused(killed):
    before = snapshot(killed)
    fewer = CONFIG.__class__(**{**CONFIG.__dict__, "trials": 1})
    with pytest.raises(ValueError, match="2 trials are done, more than the 1 asked for"):
        Run(fewer, killed, resume=True)
    assert snapshot(killed) == before  # config.json still says 4


def test_a_damaged_npz_does_not_advise_unpickling(tmp_path):
    from keepout.learning import GraWoLF

    path = tmp_path / "policy.npz"
    path.write_bytes(b"\x80\x04\x95 a pickle")
    with pytest.raises(ValueError) as caught:
        GraWoLF.load(path)
    assert "pickle" not in str(caught.value) and str(path) in str(caught.value)


# -- what a kill leaves behind ---------------------------------------------------------------
def test_temporary_files_and_stale_checkpoints_are_removed_on_resume(killed, reference):
    for name in (".trials.jsonl.x1.tmp", ".config.json.x2.tmp", "checkpoint/.state.json.x3.tmp",
                 "checkpoint/.attacker-0000004.npz.x4.tmp", "checkpoint/attacker-0000004.npz"):
        (killed / name).write_bytes(b"left by a kill")
    (killed / ".frozen-00004.x5.tmp").mkdir()
    train(killed, resume=True)
    assert temporary_files(killed) == []
    assert_same_run(killed, reference)


def test_files_are_written_for_sharing_under_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        train(tmp_path / "run", config=CONFIG.__class__(trials=1))
    finally:
        os.umask(old)
    for path in (tmp_path / "run").rglob("*"):
        if path.is_file() and path.name != ".lock":
            assert path.stat().st_mode & 0o777 == 0o644, path


@pytest.mark.parametrize(("name", "text"), [("result.json", "{"), ("task.json", "[1]"),
                                            ("result.json", '"done"')])
def test_a_damaged_task_file_of_a_sweep_is_named(tmp_path, name, text):
    from keepout.experiments.runner import Task, run_sweep, task_folder

    task = Task("a", dict, {"kind": "x"}, 1)
    folder = task_folder(tmp_path, "a")
    folder.mkdir(parents=True)
    (folder / "task.json").write_text('{"kind": "x"}')
    (folder / name).write_text(text)
    with pytest.raises(ValueError, match=f"{folder / name}: damaged"):
        run_sweep([task], tmp_path, show_progress=False)
