"""Players by name: learners, the random policy, scripted players and saved policies.

A saved policy (``.npz`` written by a keepout training run) is loaded frozen: it plays its
learnt Gibbs policy and learns nothing more. Its file records the side and the tile coder
it was trained with; a mismatch with the current task is an error, not a silent mis-read.
"""

from __future__ import annotations

from pathlib import Path

from keepout.learning import GraWoLF, UniformPolicy, Variant, challenger_config, keepout_config
from keepout.learning.policy import Learner as Player
from keepout.task.config import KeepoutConfig
from keepout.task.geometry import make_tile_coder
from keepout.task.rules import PAYOFFS
from keepout.task.saved_policy import POLICY_FORMAT, TaskSettings
from keepout.task.scripted import Faker, FixedAction, ZigZag

LEARNERS = {"wolf": Variant.WOLF, "fast": Variant.FAST, "slow": Variant.SLOW}
SCRIPTED = {
    "straight": lambda config: FixedAction(config.n_actions // 2),
    "midpoint": lambda config: FixedAction(config.n_actions // 2),
    "zigzag": lambda config: ZigZag(actions=(1, config.n_actions - 2)),
    "faker": lambda config: Faker(actions=(1, config.n_actions - 2)),
}
NAMES = (*LEARNERS, "challenger", "random", *SCRIPTED)


def is_learner(player: Player) -> bool:
    return isinstance(player, GraWoLF)


def initial_critic_weight(side: str, config: KeepoutConfig) -> float:
    """The weight every critic entry of ``side`` starts at (``config.critic_start``).

    ``"lowest"``: every Q_w(s, a) starts at the lowest reward the side can be paid
    (attacker 0, as in the thesis; defender -1). The thesis starts all weights at zero and
    notes (§6.4.2, Challengers) that zero is pessimistic for the attacker, whose rewards are
    non-negative, but optimistic for the defender, whose rewards are non-positive. Optimism
    does not stay neutral here: the action dimension's wide tiles let the outer action
    points share the fewest tiles, so they are updated least and stay the most optimistic,
    and the defender's policy locks onto them (README, "What learning does here").
    ``"zero"``: the thesis's start. The policy (theta) starts at zero, random, either way.
    """
    if config.critic_start == "zero":
        return 0.0
    lowest = min(getattr(payoff, side) for payoff in PAYOFFS.values())
    return lowest / config.tilings


def make_learner(name: str, config: KeepoutConfig, side: str) -> GraWoLF:
    """A fresh GraWoLF learner for ``side`` of keepout: theta zero (the random policy),
    the critic as :func:`initial_critic_weight` says."""
    initial = initial_critic_weight(side, config)
    if name == "challenger":
        return GraWoLF(challenger_config(keepout_config(config.table_size,
                                                        initial_weight=initial)))
    return GraWoLF(keepout_config(config.table_size, LEARNERS[name], initial))


def policy_header(side: str, settings: TaskSettings) -> dict:
    """What a saved keepout policy records: its side, how its features were made and the
    task it was trained in (:mod:`keepout.task.saved_policy`, format 2)."""
    return {"task": "keepout", "format": POLICY_FORMAT, "side": side,
            "tile_coder": make_tile_coder(settings.keepout).to_dict(),
            "settings": settings.to_dict()}


def load_policy(path: str | Path, side: str, config: KeepoutConfig) -> GraWoLF:
    """Load a saved keepout learner, checking it was trained for this side and features."""
    learner = GraWoLF.load(path)
    extra = learner.extra
    if extra.get("task") != "keepout":
        raise ValueError(f"{path}: not a keepout policy (task {extra.get('task')!r})")
    if extra.get("side") != side:
        raise ValueError(f"{path}: a {extra.get('side')} policy cannot play {side}")
    if extra.get("tile_coder") != make_tile_coder(config).to_dict():
        raise ValueError(f"{path}: trained with different tile coding than this task's "
                         f"(tilings, tile widths or table size differ)")
    return learner


def make_player(spec: str, side: str, config: KeepoutConfig) -> Player:
    """``spec``: a learner (wolf, fast, slow, challenger), ``random``, a scripted player
    (straight, midpoint, zigzag, faker) or the path of a saved policy (frozen)."""
    if spec in LEARNERS or spec == "challenger":
        return make_learner(spec, config, side)
    if spec == "random":
        return UniformPolicy()
    if spec in SCRIPTED:
        return SCRIPTED[spec](config)
    if spec.endswith(".npz"):
        if not Path(spec).is_file():
            raise ValueError(f"no saved policy at {spec}")
        return load_policy(spec, side, config).frozen()
    raise ValueError(f"unknown player {spec!r}: use one of {', '.join(NAMES)} "
                     f"or the path of a saved policy (.npz)")
