"""Ready-made robot line-ups for the command line and the benchmarks."""

from __future__ import annotations

from keepout.sim.robots import robot_kind


def parse_robot(text: str) -> tuple[str, str]:
    """``"name:kind"`` -> ``(name, kind)``, checking the kind."""
    name, sep, kind = text.partition(":")
    if not sep or not name or not kind:
        raise ValueError(f"robot must be given as NAME:KIND (e.g. attacker:omni), got {text!r}")
    robot_kind(kind)
    return name, kind


def teams(
    per_side: int, blue_kind: str = "omni", yellow_kind: str = "diff"
) -> list[tuple[str, str]]:
    """``per_side`` v ``per_side`` robots named blue0.. and yellow0.."""
    if not 1 <= per_side <= 5:
        raise ValueError(f"teams have 1 to 5 robots a side, got {per_side}")
    return [(f"blue{i}", blue_kind) for i in range(per_side)] + [
        (f"yellow{i}", yellow_kind) for i in range(per_side)
    ]
