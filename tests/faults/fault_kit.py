"""Shared pieces of the fault-injection suite: one small run configuration, its killed and
uninterrupted versions, faults injected at the file layer, and the byte-for-byte comparison
of a run folder with the uninterrupted reference."""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from pathlib import Path

from script_kit import load_script

from keepout.task.training import Run, TrainConfig

#: Four trials with a checkpoint every two: nine atomic writes (config.json; two learners
#: and state.json at trials 2 and 4; the two final learners).
CONFIG = TrainConfig(trials=4, checkpoint_every=2, seed=5)
ATOMIC_WRITES = 9
REPO = Path(__file__).resolve().parents[2]
CLI_ARGS = ["train", "--trials", "4", "--checkpoint-every", "2", "--seed", "5",
            "--record", "0", "--quiet"]


class Killed(Exception):
    """A simulated crash raised from the progress callback."""


def train(folder: Path, resume: bool = False, config: TrainConfig = CONFIG, on_trial=None):
    run = Run(config, folder, resume=resume)
    try:
        return run.train(on_trial)
    finally:
        run.close()


def killed_run(folder: Path) -> Path:
    """A run killed after trial 2: checkpoint at 2, three lines in the log."""

    def kill(k, _record):
        if k == 2:
            raise Killed

    try:
        train(folder, on_trial=kill)
    except Killed:
        pass
    return folder


def snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file below ``folder`` (bytes and mode), but the lock file, which holds the pid
    of whoever opened the run last."""
    return {str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mode)
            for p in sorted(folder.rglob("*")) if p.is_file() and p.name != ".lock"}


def temporary_files(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob(".*.tmp"))


def _campaign():
    """scripts/fault_campaign.py, which holds the comparison of two run folders."""
    return load_script("fault_campaign")


campaign = _campaign()


def assert_same_run(folder: Path, reference: Path) -> None:
    """``folder`` holds what the uninterrupted run in ``reference`` holds, byte for byte
    (learners by header and arrays), and no temporary file."""
    assert campaign.differences(folder, reference) == []


# -- faults at the file layer ----------------------------------------------------------------
class _PartialWriter:
    """A file whose first write puts half its bytes down, then finds the disk full."""

    def __init__(self, handle) -> None:
        self._handle = handle

    def write(self, data) -> int:
        self._handle.write(bytes(data)[: len(data) // 2])
        self._handle.flush()
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def __getattr__(self, name):
        return getattr(self._handle, name)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self._handle.close()


class FileFaults:
    """Make the ``at``-th atomic write of :mod:`keepout.atomic` fail at one of its steps:

    ``mkstemp`` (EPERM: a read-only or immutable folder), ``write`` (ENOSPC after half the
    bytes), ``fsync`` (ENOSPC) or ``replace`` (EPERM). Installed on the module's own
    ``os`` and ``tempfile`` names, so nothing else in the process is touched.
    """

    STEPS = {"mkstemp": errno.EPERM, "write": errno.ENOSPC, "fsync": errno.ENOSPC,
             "replace": errno.EPERM}

    def __init__(self, step: str, at: int) -> None:
        self.step, self.at, self.writes, self.fired = step, at, 0, False
        self.code = self.STEPS[step]
        fault = self

        class OS:
            def __getattr__(self, name):
                real = getattr(os, name)
                if not fault._armed():
                    return real
                if name == "fdopen" and fault.step == "write":
                    return lambda fd, mode: _PartialWriter(fault._fire(os.fdopen(fd, mode)))
                if name == fault.step:
                    return fault._raise
                return real

        class Tempfile:
            def __getattr__(self, name):
                real = getattr(tempfile, name)
                if name != "mkstemp":
                    return real

                def mkstemp(*args, **kwargs):
                    fault.writes += 1
                    if fault._armed() and fault.step == "mkstemp":
                        fault._raise(kwargs.get("dir"))
                    return real(*args, **kwargs)

                return mkstemp

        self.os, self.tempfile = OS(), Tempfile()

    def _armed(self) -> bool:
        return self.writes == self.at and not self.fired

    def _fire(self, value=None):
        self.fired = True
        return value

    def _raise(self, *args, **_kwargs):
        self.fired = True
        raise OSError(self.code, os.strerror(self.code))

    def install(self, monkeypatch) -> FileFaults:
        import keepout.atomic

        monkeypatch.setattr(keepout.atomic, "os", self.os)
        monkeypatch.setattr(keepout.atomic, "tempfile", self.tempfile)
        return self


def copy_run(source: Path, target: Path) -> Path:
    shutil.copytree(source, target)
    return target
