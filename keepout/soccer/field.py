"""Soccer fields as MJCF: the 2002 small-size field (§7.1.1) and the current Division B one.

A preset gives the playing surface, whether walls surround it, the goals (a mouth in each
goal line, a box of three short walls behind it) and the kick-off positions. The arena is
``field.xml`` (its options, floor and markings) with the walls rebuilt round the goal
mouths, each goal's volume an MJCF site: the referee's ``insidesite`` sensors report the
ball inside a goal, so goals are detected by MuJoCo, not by Python geometry.

Team frame: the home team defends the goal at -x (``goal_west``) and attacks +x; the away
team the reverse. Kick-off slots are written in a team's own frame and mirrored for away.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from dm_control import mjcf

from keepout.assets import FIELD_XML
from keepout.sim.config import FieldGeometry

WALL_HEIGHT = 0.1  # m
WALL_THICKNESS = 0.02  # m
GOAL_HEIGHT = 0.16  # m
# kick-off slots in a team's frame, as fractions of the half-length and half-width
# (slot 0 the goalie; the kicking team's last robot takes the ball instead)
_SLOTS = ((-0.9, 0.0), (-0.6, 0.35), (-0.6, -0.35), (-0.3, 0.6), (-0.3, -0.6),
          (-0.35, 0.0))


@dataclass(frozen=True)
class FieldPreset:
    """One field: its size and its goals (m).

    Attributes:
        name: what ``--field`` calls it.
        length: goal line to goal line.
        width: touch line to touch line.
        walls: whether walls stand on the boundary (else the ball can leave play).
        goal_width: between the posts.
        goal_depth: behind the goal line.
        runoff: floor beyond the boundary (no walls: where the ball goes out).
        centre_circle_radius: the kick-off circle.
        penalty_distance: the penalty spot's distance from the goal line.
        robots_per_side: the most robots a team fields.
    """

    name: str
    length: float
    width: float
    walls: bool
    goal_width: float
    goal_depth: float
    runoff: float
    centre_circle_radius: float
    penalty_distance: float
    robots_per_side: int

    @property
    def geometry(self) -> FieldGeometry:
        """The playable interior as the world and the navigator read it."""
        return FieldGeometry(self.length, self.width, self.centre_circle_radius)

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2

    def penalty_spot(self, side: int = 1) -> tuple[float, float]:
        """The spot in front of the goal at ``side`` * x (m)."""
        return (side * (self.half_length - self.penalty_distance), 0.0)

    def kickoff_poses(self, n: int, away: bool, kicking: bool,
                      robot_radius: float = 0.09) -> list[tuple[float, float, float]]:
        """Kick-off poses of ``n`` robots of one team, field frame: each in its own half,
        outside the centre circle, facing the other goal; the kicking team's last robot
        behind the ball at the centre spot."""
        if not 1 <= n <= self.robots_per_side:
            raise ValueError(f"a team on the {self.name} field has 1 to "
                             f"{self.robots_per_side} robots, got {n}")
        sign = -1.0 if away else 1.0
        poses = []
        for k in range(n):
            fx, fy = _SLOTS[k]
            x, y = fx * self.half_length, fy * self.half_width
            if kicking and k == n - 1:
                x, y = -(robot_radius + 0.0215 + 0.01), 0.0
            elif math.hypot(x, y) < self.centre_circle_radius + robot_radius:
                x = -(self.centre_circle_radius + robot_radius + 0.02)
            poses.append((sign * x, sign * y, 0.0 if not away else math.pi))
        return poses


#: The presets by name.
FIELDS: Mapping[str, FieldPreset] = MappingProxyType({
    "2002": FieldPreset("2002", 2.8, 2.3, walls=True, goal_width=0.5, goal_depth=0.18,
                        runoff=0.0, centre_circle_radius=0.25, penalty_distance=0.45,
                        robots_per_side=5),
    "division_b": FieldPreset("division_b", 9.0, 6.0, walls=False, goal_width=1.0,
                              goal_depth=0.18, runoff=0.3, centre_circle_radius=0.5,
                              penalty_distance=6.0 / 6, robots_per_side=6),
})
DEFAULT_FIELD = "2002"


def field_preset(name: str | FieldPreset) -> FieldPreset:
    """The preset called ``name`` (a clear error naming the known ones)."""
    if isinstance(name, FieldPreset):
        return name
    if name not in FIELDS:
        raise ValueError(f"no field preset {name!r}; presets: {', '.join(FIELDS)}")
    return FIELDS[name]


def _box(parent: mjcf.Element, name: str, centre: tuple[float, float],
         half: tuple[float, float], height: float) -> None:
    parent.add("geom", name=name, type="box", dclass="wall",
               pos=[centre[0], centre[1], height / 2], size=[half[0], half[1], height / 2])


def arena(preset: FieldPreset | str) -> mjcf.RootElement:
    """The MJCF arena of ``preset``: floor, markings, walls with goal mouths (if the preset
    has walls), both goals, and a site filling each goal (``goal_west``, ``goal_east``)."""
    preset = field_preset(preset)
    root = mjcf.from_path(str(FIELD_XML))
    for geom in list(root.worldbody.geom):
        if geom.name.startswith("wall_"):
            geom.remove()
    hl, hw, t = preset.half_length, preset.half_width, WALL_THICKNESS / 2
    floor = root.find("geom", "floor")
    floor.size = [hl + max(preset.goal_depth, preset.runoff) + 0.2,
                  hw + preset.runoff + 0.2, 0.01]
    root.find("geom", "centre_line").size = [0.005, hw, 0.0005]
    root.find("geom", "centre_circle").size = [preset.centre_circle_radius, 0.0005]
    gw, depth = preset.goal_width / 2, preset.goal_depth
    body = root.worldbody
    for name, side in (("west", -1.0), ("east", 1.0)):
        line = side * hl
        # the goal: back wall and two side walls, behind the goal line
        _box(body, f"wall_goal_{name}_back", (line + side * (depth + t), 0.0),
             (t, gw + 2 * t), GOAL_HEIGHT)
        for sy in (-1.0, 1.0):
            _box(body, f"wall_goal_{name}_{'north' if sy > 0 else 'south'}",
                 (line + side * depth / 2, sy * (gw + t)), (depth / 2, t), GOAL_HEIGHT)
        body.add("site", name=f"goal_{name}", type="box",
                 pos=[line + side * depth / 2, 0.0, GOAL_HEIGHT / 2],
                 size=[depth / 2, gw, GOAL_HEIGHT / 2], rgba=[1, 1, 0, 0.15])
        if preset.walls:  # the end wall either side of the mouth
            span = (hw - gw) / 2
            for sy in (-1.0, 1.0):
                _box(body, f"wall_{name}_{'north' if sy > 0 else 'south'}",
                     (line + side * t, sy * (gw + span)), (t, span), WALL_HEIGHT)
        else:  # the goal line, drawn
            body.add("geom", name=f"goal_line_{name}", dclass="marking", type="box",
                     pos=[line, 0.0, 0.0006], size=[0.005, hw, 0.0005])
    if preset.walls:
        for name, sy in (("north", 1.0), ("south", -1.0)):
            _box(body, f"wall_{name}", (0.0, sy * (hw + t)), (hl + 2 * t, t), WALL_HEIGHT)
    else:
        for name, sy in (("north", 1.0), ("south", -1.0)):
            body.add("geom", name=f"touch_line_{name}", dclass="marking", type="box",
                     pos=[0.0, sy * hw, 0.0006], size=[hl, 0.005, 0.0005])
    root.worldbody.find("camera", "overhead").pos = [0, 0, 4 * max(1.0, hl / 1.4)]
    return root


def mirror(xy: np.ndarray) -> np.ndarray:
    """A point ``[x, y]`` (or a pose ``[x, y, theta]``) seen from the other team's frame:
    the field turned half round its centre."""
    xy = np.asarray(xy, dtype=float)
    out = -xy
    if xy.shape[-1] == 3:
        out[..., 2] = np.pi - np.mod(-xy[..., 2], 2 * np.pi)
    return out


__all__ = ["DEFAULT_FIELD", "FIELDS", "FieldPreset", "arena", "field_preset", "mirror"]
