"""Result tables and config files (written atomically, see :mod:`keepout.atomic`)."""

from __future__ import annotations

import csv
import io
import json
import tomllib
from collections.abc import Sequence
from pathlib import Path

from keepout.atomic import write_bytes_atomic, write_json_atomic, write_text_atomic

__all__ = [
    "load_config_file", "read_csv", "write_bytes_atomic", "write_csv_atomic",
    "write_json_atomic", "write_text_atomic",
]


def write_csv_atomic(path: Path, rows: Sequence[dict]) -> None:
    """One table: the columns are the union of the rows' keys, in first-seen order."""
    columns: dict[str, None] = {}
    for row in rows:
        columns.update(dict.fromkeys(row))
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(columns), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_text_atomic(path, buffer.getvalue())


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def load_config_file(path: str | Path) -> dict:
    """A JSON or TOML file (by extension) holding an experiment's settings: one table of
    them. A parse error names the file (and the line, where the parser says)."""
    path = Path(path)
    if path.suffix not in (".toml", ".json"):
        raise ValueError(f"{path}: config files are .json or .toml")
    text = path.read_text()
    try:
        spec = tomllib.loads(text) if path.suffix == ".toml" else json.loads(text)
    except ValueError as error:  # TOMLDecodeError, JSONDecodeError
        raise ValueError(f"{path}: not valid {path.suffix[1:].upper()} ({error})") from None
    if not isinstance(spec, dict):
        raise ValueError(f"{path}: must hold a table of settings, got {type(spec).__name__}")
    return spec
