"""Keepout's rules and representation, as one frozen configuration (SI units)."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from keepout.settings import check_fields, from_spec, require, require_all
from keepout.sim.robots import ROBOT_KINDS

#: Default keepout-circle radius, m. The thesis leaves it open; fixed by measurement on the
#: full stack (README, "Choosing the circle's radius"; ``scripts/measure_radius.py``).
DEFAULT_CIRCLE_RADIUS = 0.35
CRITIC_STARTS = ("lowest", "zero")


@dataclass(frozen=True)
class KeepoutConfig:
    """Attributes:
    circle_radius: radius of the circle the attacker must reach, m (centre at the field's).
    start_distance: attacker's distance from the centre at the start, m; the defender
        starts half-way between.
    time_limit: a trial ends with reward 0 after this long, s.
    discount: discount per second of delay (0.8, §6.1.2).
    decision_period: time between decisions, s (0.1 s = three frames), skipped while the
        agent's active tiles are unchanged.
    n_actions: points on the action line (7).
    line_factor: action line length / attacker's distance (3).
    collision_rule: a collision with the defender nearer the centre than the attacker ends
        the trial as a failure for the attacker (the thesis's simulator rule).
    attacker_kind, defender_kind: ``"omni"`` or ``"diff"``.
    tilings: tilings over the 8-D state-action space (16).
    distance_tile: tile width of distance dimensions, m (0.8).
    velocity_tile: tile width of velocity dimensions, m/s (1.6).
    table_size: hashed tile table length.
    critic_start: where each learner's critic starts: ``"lowest"`` (every Q at the lowest
        reward its side can be paid: attacker 0, defender -1) or ``"zero"`` (every weight 0,
        as the thesis has it; optimistic for the defender). The policy starts random either
        way. README, "What learning does here".
    """

    circle_radius: float = DEFAULT_CIRCLE_RADIUS
    start_distance: float = 1.0
    time_limit: float = 10.0
    discount: float = 0.8
    decision_period: float = 0.1
    n_actions: int = 7
    line_factor: float = 3.0
    collision_rule: bool = True
    attacker_kind: str = "omni"
    defender_kind: str = "omni"
    tilings: int = 16
    distance_tile: float = 0.8
    velocity_tile: float = 1.6
    table_size: int = 2**18
    critic_start: str = "lowest"

    def __post_init__(self) -> None:
        check_fields(self)
        for name in ("attacker_kind", "defender_kind"):
            require(self, name, getattr(self, name) in ROBOT_KINDS,
                    f"one of {', '.join(ROBOT_KINDS)}")
        require_all(self, ("circle_radius", "start_distance", "time_limit", "decision_period",
                           "line_factor", "distance_tile", "velocity_tile"),
                    lambda value: value > 0, "positive")
        require(self, "discount", 0 < self.discount <= 1, "in (0, 1]")
        require(self, "n_actions", self.n_actions >= 2, "at least 2")
        require(self, "circle_radius", self.circle_radius < self.start_distance / 2,
                f"under half the start distance ({self.start_distance / 2} m), where the "
                f"defender starts")
        require_all(self, ("tilings", "table_size"), lambda value: value >= 1, "at least 1")
        require(self, "critic_start", self.critic_start in CRITIC_STARTS,
                f"one of {', '.join(CRITIC_STARTS)}")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, spec: dict) -> KeepoutConfig:
        return from_spec(cls, spec, "keepout")
