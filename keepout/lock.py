"""One process at a time in a run folder: an OS-level lock held for the run's whole life.

The lock is ``fcntl.flock`` on ``<folder>/.lock``, which holds the holder's pid for the
refusal message. The kernel releases a flock when the last descriptor of the open file
closes, so a run killed by any means (``kill -9`` included) leaves no stale lock behind and
no clean-up is needed; the file itself stays and is reused. Locks are per open file, so two
:class:`FolderLock` objects on one folder conflict even inside one process.
"""

from __future__ import annotations

import errno
import fcntl
import os
from pathlib import Path

LOCK_NAME = ".lock"


class FolderBusy(ValueError):
    """Another process holds the folder's lock."""


class FolderLock:
    """An exclusive lock on ``folder`` (created, with its parents, if missing).

    Release with :meth:`release` or by using the lock as a context manager; a process's
    exit releases it too.
    """

    def __init__(self, folder: str | os.PathLike) -> None:
        self._fd: int | None = None
        self.folder = Path(folder)
        if self.folder.exists() and not self.folder.is_dir():
            raise ValueError(f"{self.folder} is a file, not a folder")
        self.folder.mkdir(parents=True, exist_ok=True)
        self.path = self.folder / LOCK_NAME
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            os.close(fd)
            if error.errno not in (errno.EWOULDBLOCK, errno.EAGAIN):
                raise
            raise FolderBusy(f"{self.folder} is in use by another keepout process "
                             f"({holder(self.path)}); wait for it to end or stop it") from None
        try:
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
        except OSError:
            os.close(fd)  # releases the lock
            raise
        self._fd = fd

    @property
    def held(self) -> bool:
        return self._fd is not None

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> FolderLock:
        return self

    def __exit__(self, *_exc) -> None:
        self.release()

    def __del__(self) -> None:
        self.release()


def holder(path: Path) -> str:
    """``pid N`` of the process that wrote ``path`` last, as well as it can be read."""
    try:
        text = path.read_text().strip()
    except OSError:
        text = ""
    return f"pid {text}" if text.isdigit() else "pid unknown"
