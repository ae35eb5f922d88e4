"""Realism presets: how well the robots see, as files a user can copy and edit.

``thesis`` (30 Hz, 100 ms, sigma 2 mm / 1 degree: the default everywhere), ``ideal`` (no
noise, latency or lost frames) and ``modern`` (recent small-size vision: about 73 Hz, tens
of ms, sub-mm noise per camera, about 2 cm between overlapping cameras, occasional
outages). Each is a TOML file in this folder: a ``[world]`` table of
:class:`~keepout.sim.config.WorldConfig` fields and a ``[cameras]`` table of the
multi-camera effects (:data:`CAMERA_KEYS`: the same config's camera fields, simulated by
:mod:`keepout.sim.camera`). ``--realism NAME|FILE`` takes a preset's name or a file's path.
"""

from __future__ import annotations

import argparse
import dataclasses
import tomllib
from dataclasses import dataclass
from pathlib import Path

from keepout.settings import from_spec
from keepout.sim.config import WorldConfig

PRESETS_DIR = Path(__file__).resolve().parent
PRESETS = ("thesis", "ideal", "modern")
DEFAULT_REALISM = "thesis"


#: ``[cameras]`` key -> the :class:`WorldConfig` field it sets.
CAMERA_KEYS = {"count": "cameras", "overlap": "camera_overlap",
               "disagreement": "disagreement", "outage_rate": "outage_rate",
               "camera_outage_rate": "camera_outage_rate", "outage_duration": "outage_duration"}


@dataclass(frozen=True)
class Realism:
    """A preset: its name and the world's sensing (camera effects included)."""

    name: str
    world: WorldConfig

    @property
    def disagreement(self) -> float:
        return self.world.disagreement

    @property
    def outage_rate(self) -> float:
        return self.world.outage_rate

    @property
    def outage_duration(self) -> float:
        return self.world.outage_duration


def _cameras(spec: object, where: str) -> dict[str, object]:
    """The ``[cameras]`` table as :class:`WorldConfig` fields (checked there)."""
    if spec is None:
        return {}
    if not isinstance(spec, dict):
        raise ValueError(f"{where}: [cameras] must be a table")
    unknown = sorted(set(spec) - set(CAMERA_KEYS))
    if unknown:
        raise ValueError(f"{where}: unknown [cameras] settings: {', '.join(unknown)}; "
                         f"known: {', '.join(CAMERA_KEYS)}")
    return {CAMERA_KEYS[key]: value for key, value in spec.items()}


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
    world = spec.get("world", {})
    if not isinstance(world, dict):
        raise ValueError(f"realism file {path}: [world] must be a table")
    cameras = _cameras(spec.get("cameras"), f"realism file {path}")
    clash = sorted(set(world) & set(cameras))
    if clash:
        raise ValueError(f"realism file {path}: {', '.join(clash)} set in both [world] and "
                         "[cameras]")
    try:
        config = from_spec(WorldConfig, {**world, **cameras}, "realism world")
    except ValueError as error:
        raise ValueError(f"realism file {path}: {error}") from None
    return Realism(str(spec.get("name", path.stem)), config)


def realism_name(world: WorldConfig) -> str:
    """The preset whose sensing ``world`` has, its latency and position noise aside (the
    commands' ``--latency`` and ``--noise``), or ``"custom"``."""
    own = {"position_noise": 0.0, "observation_latency": 0.0, "command_latency": 0.0}
    for name in PRESETS:
        if dataclasses.replace(load_realism(name).world, **own) == \
                dataclasses.replace(world, **own):
            return name
    return "custom"


def resolve_realism(realism: str | Path | None, world: WorldConfig | None,
                    what: str = "an environment") -> tuple[str | None, WorldConfig | None]:
    """A constructor's ``realism=`` and ``world_config=`` as (name, world): the preset's
    when ``realism`` is given (with ``world_config`` too, an error), else as they were."""
    if realism is None:
        return None, world
    if world is not None:
        raise ValueError(f"{what} takes realism= or world_config=, not both")
    preset = load_realism(realism)
    return preset.name, preset.world


def world_options(parser: argparse.ArgumentParser) -> None:
    """``--realism``, and ``--noise``, ``--latency``, ``--drop`` over it, on a command that
    builds a bare world (:func:`world_from_options`)."""
    from keepout.cli import numbers

    add_realism_argument(parser)
    parser.add_argument("--noise", type=numbers.non_negative, default=None,
                        help="camera position noise σ, m (default: the realism preset's, "
                             "0.002 for thesis)")
    parser.add_argument("--latency", type=numbers.non_negative, default=None,
                        help="total latency, s, 2/3 observation and 1/3 command (default: "
                             "the realism preset's, 0.1 for thesis)")
    parser.add_argument("--drop", type=numbers.probability, default=None,
                        help="frame-drop probability (default: the realism preset's, 0 for "
                             "thesis)")


def world_from_options(args: argparse.Namespace) -> WorldConfig:
    """The world of :func:`world_options`: the preset's, with the options given."""
    world = load_realism(args.realism).world
    changes: dict[str, float] = {}
    if args.noise is not None:
        changes["position_noise"] = args.noise
    if args.latency is not None:
        changes["observation_latency"] = args.latency * 2 / 3
        changes["command_latency"] = args.latency / 3
    if args.drop is not None:
        changes["drop_probability"] = args.drop
    return dataclasses.replace(world, **changes)


def add_realism_argument(parser: argparse.ArgumentParser, default: str | None = DEFAULT_REALISM,
                         default_text: str = DEFAULT_REALISM) -> None:
    """``--realism NAME|FILE`` on a command that builds a world (``default`` None: the
    command decides, as ``default_text`` says)."""
    parser.add_argument("--realism", default=default, metavar="NAME|FILE",
                        help=f"sensing preset ({', '.join(PRESETS)}) or a TOML file of the "
                             f"same layout (default {default_text})")


__all__ = ["CAMERA_KEYS", "PRESETS", "Realism", "add_realism_argument", "load_realism",
           "realism_name", "resolve_realism"]
