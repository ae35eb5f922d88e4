"""A write that fails (disk full, a read-only or immutable folder), then a resume: the error
names the file, no temporary file is left, and the resumed run ends byte for byte as the
uninterrupted one. Faults are injected at the file layer (keepout.atomic's own os and
tempfile names, the log's file object), the real code paths run."""

import errno
import os
import pathlib

import pytest
from fault_kit import ATOMIC_WRITES, CONFIG, FileFaults, assert_same_run, temporary_files, train

import keepout.task.training

STEPS = tuple(FileFaults.STEPS)
#: Each kind of failure once: config.json (1), a checkpointed learner (2), the checkpoint's
#: state (4), a final learner (8).
FAST = [("mkstemp", 1), ("write", 2), ("fsync", 4), ("replace", 8)]
#: The rest of the grid: every write with every kind of failure.
FULL = [(step, at) for at in range(1, ATOMIC_WRITES + 1) for step in STEPS
        if (step, at) not in FAST]


def fail_then_resume(folder, reference, install):
    """Train with a fault installed, expect the OSError, then resume without it."""
    with pytest.MonkeyPatch.context() as patch:
        fault = install(patch)
        with pytest.raises(OSError) as caught:
            train(folder)
    assert fault.fired
    assert caught.value.filename is not None  # the message says which file
    assert str(folder) in str(caught.value.filename)
    assert temporary_files(folder) == []
    train(folder, resume=(folder / "config.json").is_file())
    assert_same_run(folder, reference)
    return caught.value


@pytest.mark.parametrize(("step", "at"), FAST)
def test_a_failed_atomic_write_is_named_and_the_run_resumes(tmp_path, reference, step, at):
    error = fail_then_resume(tmp_path / "run", reference,
                             lambda patch: FileFaults(step, at).install(patch))
    assert error.errno == FileFaults.STEPS[step]


@pytest.mark.expensive
@pytest.mark.parametrize(("step", "at"), FULL)
def test_every_atomic_write_with_every_failure(tmp_path, reference, step, at):
    test_a_failed_atomic_write_is_named_and_the_run_resumes(tmp_path, reference, step, at)


class _Once:
    def __init__(self) -> None:
        self.fired = False


def test_a_checkpoint_clean_up_refused_by_the_filesystem(tmp_path, reference):
    """EPERM on deleting the previous checkpoint's files: the new state is already in
    place, and the next checkpoint of the resumed run removes them."""

    def install(patch):
        once, real = _Once(), keepout.task.training.remove

        def remove(path):
            if not once.fired and path.name.endswith("-0000002.npz"):
                once.fired = True
                raise PermissionError(errno.EPERM, os.strerror(errno.EPERM), str(path))
            real(path)

        patch.setattr(keepout.task.training, "remove", remove)
        return once

    fail_then_resume(tmp_path / "run", reference, install)


@pytest.mark.parametrize("record", [2, 4])
def test_the_log_hits_a_full_disk_mid_line(tmp_path, reference, record):
    """Half of log record ``record`` reaches the file, then ENOSPC: the cut line lies after
    the checkpoint, so the resume replays it."""

    def install(patch):
        once, real_open = _Once(), pathlib.Path.open
        count = [0]

        class Log:
            def __init__(self, handle):
                self._handle = handle

            def write(self, text):
                count[0] += 1
                if count[0] == record and not once.fired:
                    once.fired = True
                    self._handle.write(text[: len(text) // 2])
                    self._handle.flush()
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                return self._handle.write(text)

            def __getattr__(self, name):
                return getattr(self._handle, name)

            def __enter__(self):
                return self

            def __exit__(self, *exc):
                self._handle.close()

        def open_(path, mode="r", *args, **kwargs):
            handle = real_open(path, mode, *args, **kwargs)
            return Log(handle) if path.name == "trials.jsonl" and "a" in mode else handle

        patch.setattr(pathlib.Path, "open", open_)
        return once

    error = fail_then_resume(tmp_path / "run", reference, install)
    assert error.errno == errno.ENOSPC
    assert CONFIG.trials == 4
