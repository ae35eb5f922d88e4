"""Realism presets: how well the robots see, as files a user can copy and edit.

``thesis`` (30 Hz, 100 ms, sigma 2 mm / 1 degree: the default everywhere), ``ideal`` (no
noise, latency or lost frames) and ``modern`` (recent small-size vision: about 73 Hz, tens
of ms, sub-mm noise per camera, about 2 cm between overlapping cameras, occasional
outages). Each is a TOML file in this folder: a ``[world]`` table of
:class:`~keepout.sim.config.WorldConfig` fields and a ``[cameras]`` table of the
multi-camera effects. ``--realism NAME|FILE`` takes a preset's name or a file's path.

The ``[cameras]`` effects (disagreement, outages) are read and checked, but keepout's camera
(:mod:`keepout.sim.camera`) simulates one camera with independent noise and drops only: they
are not applied yet, and :func:`load_realism` says so when a preset sets them.
"""

from __future__ import annotations

import argparse
import math
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path

from keepout.settings import from_spec
from keepout.sim.config import WorldConfig

PRESETS_DIR = Path(__file__).resolve().parent
PRESETS = ("thesis", "ideal", "modern")
DEFAULT_REALISM = "thesis"


@dataclass(frozen=True)
class Realism:
    """A preset: its name, the world's sensing, and the multi-camera effects (m, 1/s, s)."""

    name: str
    world: WorldConfig
    disagreement: float = 0.0
    outage_rate: float = 0.0
    outage_duration: float = 0.0


class CameraEffectsWarning(UserWarning):
    """A preset asks for camera effects the simulated camera does not have yet."""


def _cameras(spec: object, where: str) -> dict[str, float]:
    keys = ("disagreement", "outage_rate", "outage_duration")
    if spec is None:
        return dict.fromkeys(keys, 0.0)
    if not isinstance(spec, dict):
        raise ValueError(f"{where}: [cameras] must be a table")
    unknown = sorted(set(spec) - set(keys))
    if unknown:
        raise ValueError(f"{where}: unknown [cameras] settings: {', '.join(unknown)}")
    out = {}
    for key in keys:
        value = spec.get(key, 0.0)
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value) or value < 0:
            raise ValueError(f"{where}: cameras.{key} must be a finite number >= 0, "
                             f"got {value!r}")
        out[key] = float(value)
    return out


def load_realism(name_or_path: str | Path) -> Realism:
    """The preset ``name_or_path``: one of :data:`PRESETS`, or a TOML file of the same
    layout. A clear error names an unknown preset, a missing file or a bad setting."""
    text = str(name_or_path)
    path = PRESETS_DIR / f"{text}.toml" if text in PRESETS else Path(text)
    if not path.is_file():
        raise ValueError(f"no realism preset or file {text!r}; presets: {', '.join(PRESETS)}")
    try:
        spec = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"realism file {path}: {error}") from None
    unknown = sorted(set(spec) - {"name", "world", "cameras"})
    if unknown:
        raise ValueError(f"realism file {path}: unknown settings: {', '.join(unknown)}")
    world = from_spec(WorldConfig, spec.get("world", {}), "realism world")
    realism = Realism(str(spec.get("name", path.stem)), world,
                      **_cameras(spec.get("cameras"), f"realism file {path}"))
    if realism.disagreement or realism.outage_rate:
        warnings.warn(f"realism {realism.name!r}: camera disagreement and outages are not "
                      "simulated yet (one camera, independent noise and drops)",
                      CameraEffectsWarning, stacklevel=2)
    return realism


def add_realism_argument(parser: argparse.ArgumentParser) -> None:
    """``--realism NAME|FILE`` on a command that builds a world."""
    parser.add_argument("--realism", default=DEFAULT_REALISM, metavar="NAME|FILE",
                        help=f"sensing preset ({', '.join(PRESETS)}) or a TOML file of the "
                             f"same layout (default {DEFAULT_REALISM})")


__all__ = ["PRESETS", "Realism", "add_realism_argument", "load_realism"]
