"""Where numba keeps the compiled kernels: a folder keyed on everything they are built from.

numba's own on-disk cache checks only the decorated function's file (numba issue 1833): a
kernel that calls a kernel of another file keeps its old machine code after that file is
edited. So the whole cache lives in a folder named by a hash of every source file of the
package (a superset of the files that define or call kernels), the built C++ bridge, and
the versions of Python, numba, llvmlite and mujoco, and of the CPU target numba compiles for.
Any edit, rebuild or upgrade gives a new folder, and so a fresh compilation: nothing can
go stale. :func:`configure` runs when ``keepout`` is imported, before any kernel is decorated.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
from collections.abc import Mapping
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

PACKAGE_ROOT = Path(__file__).resolve().parent
SOURCE_SUFFIXES = (".py", ".cpp", ".so", ".pyd")  # kernels, the bridge's source and build
TOOLCHAIN = ("numba", "llvmlite", "mujoco")
KEEP = 8  # cache folders of other keys kept (other checkouts, branches, versions)


def toolchain_versions() -> dict[str, str]:
    """The versions that change compiled code: Python's, the toolchain's, numba's CPU target."""
    versions = {"python": sys.version}
    for name in TOOLCHAIN:
        try:
            versions[name] = version(name)
        except PackageNotFoundError:
            versions[name] = "absent"
    versions["NUMBA_CPU_NAME"] = os.environ.get("NUMBA_CPU_NAME", "host")
    versions["NUMBA_CPU_FEATURES"] = os.environ.get("NUMBA_CPU_FEATURES", "")
    return versions


def source_key(root: Path = PACKAGE_ROOT, versions: Mapping[str, str] | None = None) -> str:
    """A hex digest of every source and built file under ``root`` and the toolchain versions.

    Files are hashed by path relative to ``root`` and content, in sorted order, so two copies
    of one tree get one key wherever they lie, and any byte changed gives another.
    """
    digest = hashlib.sha256()
    for name, value in sorted((versions or toolchain_versions()).items()):
        digest.update(f"{name}={value}\n".encode())
    for path in sorted(p for p in root.rglob("*") if p.suffix in SOURCE_SUFFIXES):
        if "__pycache__" in path.parts or not path.is_file():
            continue
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()[:24]


def cache_base() -> Path:
    """``$KEEPOUT_KERNEL_CACHE``, else ``$XDG_CACHE_HOME/keepout/kernels`` (``~/.cache``)."""
    explicit = os.environ.get("KEEPOUT_KERNEL_CACHE")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(xdg) / "keepout" / "kernels"


def prune(base: Path, current: Path, keep: int = KEEP) -> None:
    """Remove all but the ``keep`` most recently used folders of other keys."""
    try:
        others = [p for p in base.iterdir() if p.is_dir() and p != current]
    except OSError:
        return
    others.sort(key=lambda p: p.stat().st_mtime, reverse=True)
    for stale in others[keep:]:
        shutil.rmtree(stale, ignore_errors=True)


def configure() -> Path:
    """Point numba's cache at this tree's keyed folder and return it.

    Sets ``NUMBA_CACHE_DIR`` (numba re-reads the environment before compiling, and child
    processes such as Ray workers inherit it); each process computes its own key, so a child
    started after an edit still compiles afresh. A ``NUMBA_CACHE_DIR`` that the user set is
    taken as the base folder, still keyed.
    """
    own = os.environ.get("KEEPOUT_KERNEL_DIR")
    user_dir = os.environ.get("NUMBA_CACHE_DIR")
    if own and user_dir == own:  # inherited from a keepout parent: its base, a fresh key
        base = Path(os.environ.get("KEEPOUT_KERNEL_BASE") or cache_base())
    elif user_dir:
        base = Path(user_dir)
    else:
        base = cache_base()
    folder = base / source_key()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        os.utime(folder)
    except OSError:
        return folder  # unwritable: numba then compiles without its on-disk cache
    os.environ.update(
        NUMBA_CACHE_DIR=str(folder), KEEPOUT_KERNEL_DIR=str(folder), KEEPOUT_KERNEL_BASE=str(base)
    )
    if "numba" in sys.modules:
        sys.modules["numba"].config.CACHE_DIR = str(folder)
    prune(base, folder)
    return folder


#: Seconds a cold compilation is announced at before one has been timed on this machine.
DEFAULT_COMPILE_S = 40.0
_TIMING_FILE = "compile_seconds"


def current_folder() -> Path | None:
    """The keyed folder :func:`configure` pointed numba at (None if it did not)."""
    folder = os.environ.get("KEEPOUT_KERNEL_DIR")
    return Path(folder) if folder else None


def is_cold(folder: Path | None = None) -> bool:
    """True when no compiled kernel is cached in the folder yet (numba writes one ``.nbi``
    index per cached function): the next kernel call compiles, for tens of seconds."""
    folder = folder or current_folder()
    if folder is None:
        return True
    try:
        return not any(folder.rglob("*.nbi"))
    except OSError:
        return True


def compile_estimate(folder: Path | None = None) -> float:
    """Seconds the last timed cold compilation took on this machine (any key), else
    :data:`DEFAULT_COMPILE_S`."""
    folder = folder or current_folder()
    try:
        return float((folder.parent / _TIMING_FILE).read_text())
    except (AttributeError, OSError, ValueError):
        return DEFAULT_COMPILE_S


def record_compile_time(seconds: float, folder: Path | None = None) -> None:
    """Keep a cold compilation's duration for the next announcement (best effort)."""
    folder = folder or current_folder()
    if folder is None:
        return
    try:
        (folder.parent / _TIMING_FILE).write_text(f"{seconds:.1f}\n")
    except OSError:
        pass
