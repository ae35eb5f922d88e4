"""The task options every keepout command takes, and the settings they resolve to.

An option left out takes the saved policy's setting when the command plays a saved policy
(``keepout.task.saved_policy``), else the default shown in ``--help``; an option given that
differs from a policy's setting is refused, naming the difference, unless
``--allow-mismatch`` is given. ``--realism NAME|FILE`` sets the world's sensing (and the
defaults of ``--latency`` and ``--noise``) from a preset (:mod:`keepout.realism`).
"""

from __future__ import annotations

import argparse

from keepout.cli import numbers

#: Defaults of the task options (the task's own defaults; KeepoutConfig, TaskSettings).
DEFAULTS = {"radius": 0.35, "attacker_kind": "omni", "defender_kind": "omni",
            "collision_rule": True, "critic_start": "lowest", "latency": 0.1, "noise": 0.002}
#: Option destination -> the TaskSettings.flat() field it sets.
FIELDS = {"radius": "circle_radius", "attacker_kind": "attacker_kind",
          "defender_kind": "defender_kind", "collision_rule": "collision_rule",
          "critic_start": "critic_start", "latency": "latency", "noise": "position_noise"}
_FROM_POLICY = "or a saved policy's own"


def add_task_options(parser: argparse.ArgumentParser, seed: bool = True) -> None:
    """Options shared by every command that plays keepout (defaults None: see module)."""
    d = DEFAULTS
    parser.add_argument("--radius", type=numbers.positive, default=None,
                        help=f"keepout circle radius, m (default: {d['radius']}, "
                             f"{_FROM_POLICY})")
    for side in ("attacker", "defender"):
        parser.add_argument(f"--{side}-kind", choices=("omni", "diff"), default=None,
                            help=f"the {side}'s robot (default: omni, {_FROM_POLICY})")
    parser.add_argument("--collision-rule", action=argparse.BooleanOptionalAction,
                        default=None,
                        help="a collision with the defender nearer the centre ends the trial "
                             f"as the attacker's failure (default: on, {_FROM_POLICY})")
    parser.add_argument("--critic-start", choices=("lowest", "zero"), default=None,
                        help="learners' critics start at their side's lowest reward or at "
                             "zero, as in the thesis (optimistic for the defender) "
                             f"(default: lowest, {_FROM_POLICY})")
    parser.add_argument("--latency", type=numbers.non_negative, default=None,
                        help=f"total latency, s (default: the realism preset's, {d['latency']} "
                             f"for thesis, {_FROM_POLICY})")
    parser.add_argument("--noise", type=numbers.non_negative, default=None,
                        help=f"camera position noise σ, m (default: the realism preset's, "
                             f"{d['noise']} for thesis, {_FROM_POLICY})")
    from keepout.realism import add_realism_argument

    add_realism_argument(parser, None, f"thesis, {_FROM_POLICY}")
    parser.add_argument("--allow-mismatch", action="store_true",
                        help="play a saved policy under task settings other than its own "
                             "(a warning instead of an error)")
    if seed:
        parser.add_argument("--seed", type=numbers.seed, default=0, help="random seed")


def task_settings(args: argparse.Namespace, policies: list[str]):
    """The TaskSettings the command plays under: the options given, the rest from the saved
    policies among ``policies`` (specs ending in ``.npz``), else the defaults."""
    from keepout.realism import DEFAULT_REALISM, load_realism
    from keepout.task.config import KeepoutConfig
    from keepout.task.saved_policy import TaskSettings, resolve

    realism = load_realism(args.realism or DEFAULT_REALISM)
    values = {name: getattr(args, name) for name in DEFAULTS}
    explicit = {FIELDS[name] for name, value in values.items() if value is not None}
    defaults = {**DEFAULTS, "latency": realism.world.total_latency,
                "noise": realism.world.position_noise}
    if args.realism is not None:  # the preset's sensing, latency and noise are given
        explicit |= set(TaskSettings().flat()) - set(KeepoutConfig().to_dict())
    full = {name: defaults[name] if value is None else value for name, value in values.items()}
    given = TaskSettings(
        KeepoutConfig(circle_radius=full["radius"], attacker_kind=full["attacker_kind"],
                      defender_kind=full["defender_kind"],
                      collision_rule=full["collision_rule"], critic_start=full["critic_start"]),
        latency=full["latency"], position_noise=full["noise"], realism=realism.name,
        sensing=realism.world)
    saved = [spec for spec in policies if str(spec).endswith(".npz")]
    return resolve(saved, given, explicit, args.allow_mismatch)
