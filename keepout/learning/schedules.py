"""Learning-rate schedules as functions of an update count (appendix A).

Every rate in the thesis has the form ``numerator / (base + t / per)``, e.g. keepout's
``alpha = 0.1 / (1 + t / 200000)`` or matching pennies' ``delta_w = 1 / (20000 + t)``; a
constant is ``per = inf``. One small frozen class covers them all and round-trips through
JSON, so a checkpoint records exactly the schedules it was trained with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Hyperbolic:
    """``value(t) = numerator / (base + t / per)``; ``per = inf`` gives a constant."""

    numerator: float
    base: float = 1.0
    per: float = math.inf

    def __post_init__(self) -> None:
        if self.base <= 0 or self.per <= 0:
            raise ValueError("schedule base and per must be positive")

    def __call__(self, t: int | float) -> float:
        return self.numerator / (self.base + t / self.per)

    def scaled(self, factor: float) -> Hyperbolic:
        """The same decay with ``factor`` times the value (e.g. ``delta_l = 2 delta_w``)."""
        return Hyperbolic(self.numerator * factor, self.base, self.per)

    def to_dict(self) -> dict:
        return {"numerator": self.numerator, "base": self.base,
                "per": None if math.isinf(self.per) else self.per}

    @classmethod
    def from_dict(cls, spec: dict) -> Hyperbolic:
        per = spec.get("per")
        return cls(float(spec["numerator"]), float(spec["base"]),
                   math.inf if per is None else float(per))


def constant(value: float) -> Hyperbolic:
    """A schedule that never decays."""
    return Hyperbolic(float(value))
