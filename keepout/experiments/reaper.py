"""Ray's processes share the fate of the experiment driver that started them.

Ray's own clean-up runs at a normal exit, and its reaper stops the GCS and the raylet when
the driver dies; but the raylet's agents (``ray::DashboardAgent``, ``ray::RuntimeEnvAgent``)
and idle workers outlive a driver killed with ``kill -9``, orphaned. :func:`watch` starts a
small watchdog process holding the read end of a pipe whose write end only the driver
holds: the kernel closes it however the driver ends, and the watchdog then stops every Ray
process it saw descend from the driver (checked by start time, so a reused pid is spared).

Run as ``python -m keepout.experiments.reaper DRIVER_PID``; it imports nothing heavy.
"""

from __future__ import annotations

import os
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

POLL_S = 0.5  # s between looks at the driver's descendants
GRACE_S = 2.0  # s between SIGTERM and SIGKILL

_watchdog: subprocess.Popen | None = None


def watch() -> None:
    """Start the watchdog for this process (once; a no-op where /proc is missing)."""
    global _watchdog
    if _watchdog is not None or not Path("/proc/self/stat").exists():
        return
    _watchdog = subprocess.Popen(
        [sys.executable, "-m", "keepout.experiments.reaper", str(os.getpid())],
        stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        start_new_session=True)  # a terminal's Ctrl-C for the driver must not stop it


def _stat(pid: int) -> tuple[int, int] | None:
    """(parent pid, start time in clock ticks) of a live process."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rindex(")") + 2:].split()
    return int(fields[1]), int(fields[19])


def _is_ray(pid: int) -> bool:
    try:
        command = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ")
    except OSError:
        return False
    return b"ray::" in command or b"/ray/" in command


def descendants(root: int) -> dict[int, int]:
    """Ray processes below ``root``: pid -> start time."""
    children: dict[int, list[int]] = {}
    started: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit() and (stat := _stat(int(entry))) is not None:
            children.setdefault(stat[0], []).append(int(entry))
            started[int(entry)] = stat[1]
    found, stack = {}, list(children.get(root, []))
    while stack:
        pid = stack.pop()
        stack.extend(children.get(pid, []))
        if pid != os.getpid() and _is_ray(pid):
            found[pid] = started[pid]
    return found


def _stop(seen: dict[int, int]) -> None:
    for sig in (signal.SIGTERM, signal.SIGKILL):
        alive = {pid for pid, start in seen.items() if (_stat(pid) or (0, -1))[1] == start}
        for pid in alive:
            try:
                os.kill(pid, sig)
            except OSError:
                pass
        if not alive:
            return
        time.sleep(GRACE_S)


def main(driver: int) -> None:
    """Note the driver's Ray processes until stdin closes, then stop those left."""
    seen: dict[int, int] = {}
    while True:
        seen.update(descendants(driver))
        ready, _, _ = select.select([sys.stdin.buffer], [], [], POLL_S)
        if ready and not os.read(sys.stdin.fileno(), 1024):
            break
    time.sleep(POLL_S)  # a clean shutdown stops them itself
    _stop(seen)


if __name__ == "__main__":
    main(int(sys.argv[1]))
