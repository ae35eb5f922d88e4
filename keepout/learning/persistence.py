"""Checkpoints without pickle: one ``.npz`` holding named arrays and a JSON header.

The header records a format name (which learner), a format version and whatever the
learner needs to rebuild itself (configuration, counters). Files are written to a temporary
file in the destination folder and moved into place with ``os.replace``, so a crash never
leaves a half-written checkpoint under the real name. Anything unreadable, of another
format or of another version raises ``ValueError`` with the path in the message.
"""

from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path

import numpy as np

from keepout.atomic import write_atomic

FORMAT_VERSION = 2  # 2: GraWoLF stores its lazy average state (theta_bar_lazy, stamps, log_keep)
_HEADER_KEY = "__header__"
_ZIP_SIGNATURES = (b"PK\x03\x04", b"PK\x05\x06")  # a zip's first entry; an empty zip


def save_checkpoint(path: str | os.PathLike, fmt: str, header: dict,
                    arrays: dict[str, np.ndarray]) -> Path:
    """Atomically write ``arrays`` and ``header`` (JSON-serialisable) to ``path``."""
    path = Path(path)
    if _HEADER_KEY in arrays:
        raise ValueError(f"array name {_HEADER_KEY!r} is reserved")
    full = {"format": fmt, "version": FORMAT_VERSION, **header}
    text = json.dumps(full, sort_keys=True)
    return write_atomic(
        path, lambda handle: np.savez_compressed(handle, **{_HEADER_KEY: np.array(text)}, **arrays)
    )


def load_checkpoint(path: str | os.PathLike, fmt: str) -> tuple[dict, dict[str, np.ndarray]]:
    """Read a checkpoint of format ``fmt``; returns ``(header, arrays)``."""
    path = Path(path)
    try:
        with path.open("rb") as handle:
            signature = handle.read(4)
    except OSError as error:
        raise ValueError(f"{path}: unreadable checkpoint ({error.strerror or error})") from None
    if signature not in _ZIP_SIGNATURES:
        raise ValueError(f"{path}: unreadable checkpoint (not an .npz archive: damaged, cut "
                         f"short, or another kind of file)")
    try:
        with np.load(path, allow_pickle=False) as data:
            names = list(data.files)
            header_text = str(data[_HEADER_KEY]) if _HEADER_KEY in names else None
            arrays = {name: data[name] for name in names if name != _HEADER_KEY}
        header = json.loads(header_text) if header_text is not None else None
    except (zipfile.BadZipFile, OSError, EOFError, KeyError, ValueError) as error:
        # numpy's own message for object (pickled) data advises loading with allow_pickle,
        # which is neither the cause here nor safe: keepout never writes such arrays.
        cause = ("it holds pickled or object data, which keepout never writes"
                 if "pickle" in str(error) else str(error))
        raise ValueError(f"{path}: unreadable checkpoint ({cause})") from None
    if header is None:
        raise ValueError(f"{path}: not a keepout checkpoint (no header)")
    if not isinstance(header, dict) or header.get("format") != fmt:
        found = header.get("format") if isinstance(header, dict) else None
        raise ValueError(f"{path}: checkpoint format is {found!r}, expected {fmt!r}")
    if header.get("version") != FORMAT_VERSION:
        raise ValueError(f"{path}: checkpoint version {header.get('version')!r}, "
                         f"this code reads version {FORMAT_VERSION}")
    return header, arrays


def require_arrays(path: str | os.PathLike, arrays: dict[str, np.ndarray],
                   shapes: dict[str, tuple[int, ...]]) -> None:
    """Raise ``ValueError`` unless every named array is present with the given shape."""
    for name, shape in shapes.items():
        if name not in arrays:
            raise ValueError(f"{path}: checkpoint lacks array {name!r}")
        if arrays[name].shape != shape:
            raise ValueError(f"{path}: array {name!r} has shape {arrays[name].shape}, "
                             f"expected {shape}")
        if not np.all(np.isfinite(arrays[name])):
            raise ValueError(f"{path}: array {name!r} holds non-finite values")
