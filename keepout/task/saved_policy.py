"""The task a saved keepout policy was trained in, carried in its file.

A policy learnt on a diff attacker at 0.3 m and no latency plays a different game on an omni
robot at 0.35 m and 100 ms, so every saved policy's header records, besides its side and
tile coder, the task settings its run was given (:class:`TaskSettings`: the rules, the
latency and noise, and the realism preset with the rest of the world's sensing). Commands and
environments that play a saved policy take those settings by default and refuse a given
setting that differs (:func:`resolve`), naming each difference; ``allow_mismatch`` turns
the refusal into a warning.

Policy file format (the ``extra`` header of the GraWoLF checkpoint): version 1 (no
``format`` key) holds ``task``, ``side`` and ``tile_coder``; version 2 adds ``format`` and
``settings`` (:meth:`TaskSettings.to_dict`). A version 1 file still loads, with a note that
its task cannot be checked.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from keepout.learning.grawolf import CHECKPOINT_FORMAT
from keepout.learning.persistence import load_checkpoint
from keepout.settings import check_fields, from_spec, require_all
from keepout.sim import WorldConfig
from keepout.sim.config import DEFAULT_TOTAL_LATENCY
from keepout.task.config import KeepoutConfig

POLICY_FORMAT = 2
#: Default camera position noise of a keepout run, m.
DEFAULT_POSITION_NOISE = 0.002
#: The command-line option that sets each task setting, for messages.
OPTIONS = {"circle_radius": "--radius", "attacker_kind": "--attacker-kind",
           "defender_kind": "--defender-kind", "collision_rule": "--collision-rule",
           "critic_start": "--critic-start", "latency": "--latency",
           "position_noise": "--noise", "realism": "--realism"}
#: Prefix of the sensing fields in :meth:`TaskSettings.flat` (``world.camera_rate``).
WORLD = "world."
#: The world's fields that :class:`TaskSettings` holds itself (latency, noise).
_OWN_WORLD_FIELDS = ("position_noise", "observation_latency", "command_latency")


class PolicyNote(UserWarning):
    """A saved policy's task could not be checked, or differs and was allowed to."""


@dataclass(frozen=True)
class TaskSettings:
    """What a keepout run is given about its task and world.

    Attributes:
    keepout: the task's rules and representation.
    latency: total latency, s (split as ``sensing`` splits its own when equal to it, else
        2/3 observation, 1/3 command).
    position_noise: camera position noise, m.
    realism: the realism preset's name (:mod:`keepout.realism`) the sensing came from.
    sensing: that preset's world (camera rate, angle noise, drops, the cameras' effects);
        its latency and position noise give way to the two fields above.
    """

    keepout: KeepoutConfig = field(default_factory=KeepoutConfig)
    latency: float = DEFAULT_TOTAL_LATENCY
    position_noise: float = DEFAULT_POSITION_NOISE
    realism: str = "thesis"
    sensing: WorldConfig = field(default_factory=WorldConfig)

    def __post_init__(self) -> None:
        check_fields(self)
        require_all(self, ("latency", "position_noise"), lambda x: x >= 0, "non-negative")

    def world_config(self) -> WorldConfig:
        sensing = self.sensing
        if self.latency == sensing.total_latency:
            observation, command = sensing.observation_latency, sensing.command_latency
        else:
            observation, command = self.latency * 2 / 3, self.latency / 3
        return dataclasses.replace(sensing, position_noise=self.position_noise,
                                   observation_latency=observation, command_latency=command)

    @classmethod
    def of(cls, keepout: KeepoutConfig | None, world: WorldConfig | None,
           realism: str | None = None) -> TaskSettings:
        """The settings an environment built from these configs plays under (``realism``:
        the preset's name, default the preset ``world`` is, else ``custom``)."""
        from keepout.realism import realism_name

        world = world or WorldConfig()
        return cls(keepout or KeepoutConfig(), world.total_latency, world.position_noise,
                   realism or realism_name(world), world)

    def to_dict(self) -> dict:
        spec = dataclasses.asdict(self)
        spec["keepout"] = self.keepout.to_dict()
        return spec

    @property
    def default_sensing(self) -> bool:
        """Whether the sensing is the thesis's (what a configuration file may leave out)."""
        return self.realism == "thesis" and self.sensing == WorldConfig()

    @classmethod
    def from_dict(cls, spec: dict) -> TaskSettings:
        return from_spec(cls, spec, "settings")

    def flat(self) -> dict:
        """Every setting under one name (the keepout config's fields, latency, noise, the
        realism's other sensing fields as ``world.<field>``; not the realism's name, a
        label)."""
        sensing = {WORLD + f.name: getattr(self.sensing, f.name)
                   for f in dataclasses.fields(WorldConfig) if f.name not in _OWN_WORLD_FIELDS}
        return {**self.keepout.to_dict(), "latency": self.latency,
                "position_noise": self.position_noise, **sensing}

    @classmethod
    def from_flat(cls, flat: dict, realism: str, sensing: WorldConfig) -> TaskSettings:
        """The settings of a :meth:`flat` dictionary, its sensing ``sensing`` (its latency
        split kept) with the dictionary's ``world.`` fields, named ``realism``."""
        keepout_names = {f.name for f in dataclasses.fields(KeepoutConfig)}
        fields = {name[len(WORLD):]: value for name, value in flat.items()
                  if name.startswith(WORLD)}
        return cls(KeepoutConfig(**{k: v for k, v in flat.items() if k in keepout_names}),
                   flat["latency"], flat["position_noise"], realism,
                   dataclasses.replace(sensing, **fields))


def differences(policy: TaskSettings, given: TaskSettings) -> list[str]:
    """One phrase per setting that differs: ``circle_radius (--radius): policy 0.3, given
    0.35``; the realisms' names first when their sensing differs and they do."""
    trained, here = policy.flat(), given.flat()
    phrases = []
    sensing_differs = any(here[name] != value for name, value in trained.items()
                          if name.startswith(WORLD))
    if sensing_differs and policy.realism != given.realism:
        phrases.append(f"realism ({OPTIONS['realism']}): policy {policy.realism!r}, given "
                       f"{given.realism!r}")
    for name, value in trained.items():
        if here[name] != value:
            flag = OPTIONS["realism"] if name.startswith(WORLD) else OPTIONS.get(name)
            option = f" ({flag})" if flag else ""
            phrases.append(f"{name}{option}: policy {value!r}, given {here[name]!r}")
    return phrases


def read_settings(path: str | Path) -> TaskSettings | None:
    """The task settings a saved policy records; None for a version 1 file (with a
    :class:`PolicyNote`). A newer format, or not a keepout policy, is an error."""
    extra = read_header(path).get("extra") or {}
    if extra.get("task") != "keepout":
        raise ValueError(f"{path}: not a keepout policy (task {extra.get('task')!r})")
    version = extra.get("format", 1)
    if version == 1:
        warnings.warn(f"{path}: policy format 1 (saved before policies recorded their task): "
                      f"its task settings cannot be checked; playing it under the given ones",
                      PolicyNote, stacklevel=2)
        return None
    if version != POLICY_FORMAT:
        raise ValueError(f"{path}: policy format {version!r}; this keepout reads formats 1 "
                         f"and {POLICY_FORMAT}")
    try:
        return TaskSettings.from_dict(extra["settings"])
    except (KeyError, TypeError) as error:
        raise ValueError(f"{path}: policy format {POLICY_FORMAT} without its settings "
                         f"({error})") from None


def read_header(path: str | Path) -> dict:
    """A saved GraWoLF policy's JSON header (an error naming the path if it is none)."""
    if not Path(path).is_file():
        raise ValueError(f"no saved policy at {path}")
    return load_checkpoint(path, CHECKPOINT_FORMAT)[0]


def resolve(paths: list[str | Path], given: TaskSettings, explicit: set[str],
            allow_mismatch: bool = False) -> TaskSettings:
    """The settings to play ``paths``' policies under: the policies' own, with the settings
    named in ``explicit`` (fields of :meth:`TaskSettings.flat`) as ``given``. A policy whose
    settings differ from an explicit one, or from another policy's, is refused, naming each
    difference (a :class:`PolicyNote` instead with ``allow_mismatch``)."""
    recorded = [(Path(p), s) for p in paths if (s := read_settings(p)) is not None]
    if not recorded:
        return given
    first_path, first = recorded[0]
    chosen = dict(first.flat())
    given_flat = given.flat()
    for name in explicit:
        chosen[name] = given_flat[name]
    source = given if any(n.startswith(WORLD) for n in explicit) else first
    result = TaskSettings.from_flat(chosen, source.realism, source.sensing)
    for path, settings in recorded:
        differ = differences(settings, result)
        if not differ:
            continue
        message = (f"{path} was trained under other task settings: {'; '.join(differ)}")
        if not allow_mismatch:
            raise ValueError(message + " (--allow-mismatch plays it anyway)")
        warnings.warn(message, PolicyNote, stacklevel=2)
    return result


def configs_for(paths: list[str | Path], config: KeepoutConfig | None = None,
                world_config: WorldConfig | None = None, allow_mismatch: bool = False,
                realism: str | None = None) -> tuple[KeepoutConfig, WorldConfig]:
    """The configs an environment playing ``paths``' policies is built from: those given,
    else the policies' own (:func:`resolve`; every field of a given config counts as
    given; ``realism``: the given world's preset name)."""
    explicit = set()
    if config is not None:
        explicit |= {f.name for f in dataclasses.fields(KeepoutConfig)}
    if world_config is not None:
        explicit |= set(TaskSettings().flat()) - set(KeepoutConfig().to_dict())
    settings = resolve(paths, TaskSettings.of(config, world_config, realism), explicit,
                       allow_mismatch)
    return settings.keepout, world_config or settings.world_config()
