"""ERRT navigation: execution-extended rapidly-exploring random trees (Bruce & Veloso 2002).

Every frame the navigator plans from the robot's predicted position to its target. When the
straight line is clear that is the plan. Otherwise it grows an RRT whose extension targets
are drawn from the goal (probability ``p_goal``), from a cache of waypoints of earlier plans
(``p_waypoint``) or uniformly over the field, then shortcuts the path found. The cache
persists between frames and is refreshed from each path, so consecutive plans stay alike
-- memory the thesis (§6.1.2) names as a source of non-Markovian behaviour.

The robot is a point; obstacles are circles ``[x, y, radius]`` grown by the robot's own
radius and a clearance, and the field's interior shrunk by the same. The hot kernels are
compiled with numba; each keeps its plain-Python original as ``kernel.py_func``, the
reference the tests check them against. All randomness is drawn from the Generator the
navigator is given, before a kernel runs, so both versions see the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numba
import numpy as np

if TYPE_CHECKING:
    from keepout.sim.config import FieldGeometry


@dataclass(frozen=True)
class ERRTConfig:
    """ERRT settings (SI units); the probabilities follow Bruce & Veloso (2002) *(default)*.

    Attributes:
        p_goal: chance an extension aims at the goal.
        p_waypoint: chance it aims at a cached waypoint (once the cache holds any).
        step: length of one tree extension, m.
        max_nodes: tree size at which the search gives up, nodes.
        max_iterations: extension attempts at which the search gives up.
        cache_size: waypoints remembered between plans.
        clearance: gap kept to obstacles beyond the two robots' radii, m.
        wall_clearance: gap kept to the walls beyond the robot's radius, m.
    """

    p_goal: float = 0.1
    p_waypoint: float = 0.6
    step: float = 0.15
    max_nodes: int = 400
    max_iterations: int = 800
    cache_size: int = 64
    clearance: float = 0.02
    wall_clearance: float = 0.01

    def __post_init__(self) -> None:
        if not (0 <= self.p_goal and 0 <= self.p_waypoint and self.p_goal + self.p_waypoint <= 1):
            raise ValueError(
                f"need p_goal, p_waypoint >= 0 with sum <= 1, got {self.p_goal}, {self.p_waypoint}"
            )
        for name in ("step", "max_nodes", "max_iterations", "cache_size"):
            if not getattr(self, name) > 0:
                raise ValueError(f"ERRTConfig.{name} must be positive, got {getattr(self, name)!r}")
        if self.clearance < 0 or self.wall_clearance < 0:
            raise ValueError("clearances must be non-negative")


@dataclass(frozen=True)
class Plan:
    """One frame's plan.

    Attributes:
        path: (k, 2) waypoints from the start to the goal (or the best partial end), m. When
            the start lay inside an obstacle or outside the free field, the second point is
            the nearest free point (``escaped``) and only the segments after it are checked.
        reached: the path ends at the goal; False means no path was found and ``path`` leads
            to the tree node nearest the goal.
        goal: the goal planned to (the target, moved out of any obstacle it lay in), m.
        nodes, parents: the search tree (empty when the straight line was clear), for
            recordings.
        straight: the straight line to the goal was clear.
        escaped: the start was in collision and the path begins by leaving it.
    """

    path: np.ndarray
    reached: bool
    goal: np.ndarray
    nodes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    parents: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    straight: bool = False
    escaped: bool = False


# -- kernels ---------------------------------------------------------------------------------


@numba.njit(cache=True)
def point_free(x: float, y: float, circles: np.ndarray, bounds: np.ndarray) -> bool:
    """Point inside ``bounds`` ``[xmin, xmax, ymin, ymax]`` and outside every circle."""
    if x < bounds[0] or x > bounds[1] or y < bounds[2] or y > bounds[3]:
        return False
    for i in range(circles.shape[0]):
        dx = x - circles[i, 0]
        dy = y - circles[i, 1]
        if dx * dx + dy * dy < circles[i, 2] * circles[i, 2]:
            return False
    return True


@numba.njit(cache=True)
def segment_free(
    ax: float, ay: float, bx: float, by: float, circles: np.ndarray, bounds: np.ndarray
) -> bool:
    """Segment inside the (convex) bounds and no closer to any centre than its radius."""
    if not (point_free(ax, ay, circles[:0], bounds) and point_free(bx, by, circles[:0], bounds)):
        return False
    ux = bx - ax
    uy = by - ay
    length2 = ux * ux + uy * uy
    for i in range(circles.shape[0]):
        cx = circles[i, 0] - ax
        cy = circles[i, 1] - ay
        t = 0.0
        if length2 > 0.0:
            t = (cx * ux + cy * uy) / length2
            if t < 0.0:
                t = 0.0
            elif t > 1.0:
                t = 1.0
        dx = cx - t * ux
        dy = cy - t * uy
        if dx * dx + dy * dy < circles[i, 2] * circles[i, 2]:
            return False
    return True


@numba.njit(cache=True)
def grow_tree(
    start: np.ndarray,
    goal: np.ndarray,
    circles: np.ndarray,
    bounds: np.ndarray,
    cache: np.ndarray,
    uniforms: np.ndarray,
    p_goal: float,
    p_waypoint: float,
    step: float,
    nodes: np.ndarray,
    parents: np.ndarray,
) -> tuple[int, int, int]:
    """Grow an RRT from ``start`` until it connects to ``goal``.

    ``uniforms`` (iterations, 4) are the random numbers: which kind of target, which cached
    waypoint, and the two coordinates of a uniform sample. Writes the tree into ``nodes`` and
    ``parents``; returns (number of nodes, index of the goal node or -1, index of the node
    nearest the goal).
    """
    nodes[0, 0] = start[0]
    nodes[0, 1] = start[1]
    parents[0] = -1
    n = 1
    best = 0
    best_d2 = (start[0] - goal[0]) ** 2 + (start[1] - goal[1]) ** 2
    n_cache = cache.shape[0]
    capacity = nodes.shape[0]
    for it in range(uniforms.shape[0]):
        if n >= capacity - 1:
            break
        r = uniforms[it, 0]
        if r < p_goal:
            tx, ty = goal[0], goal[1]
        elif r < p_goal + p_waypoint and n_cache > 0:
            k = min(int(uniforms[it, 1] * n_cache), n_cache - 1)
            tx, ty = cache[k, 0], cache[k, 1]
        else:
            tx = bounds[0] + uniforms[it, 2] * (bounds[1] - bounds[0])
            ty = bounds[2] + uniforms[it, 3] * (bounds[3] - bounds[2])
        near = 0
        near_d2 = math.inf
        for j in range(n):
            d2 = (nodes[j, 0] - tx) ** 2 + (nodes[j, 1] - ty) ** 2
            if d2 < near_d2:
                near_d2 = d2
                near = j
        if near_d2 <= 1e-18:
            continue
        d = math.sqrt(near_d2)
        nx, ny = tx, ty
        if d > step:
            nx = nodes[near, 0] + (tx - nodes[near, 0]) * step / d
            ny = nodes[near, 1] + (ty - nodes[near, 1]) * step / d
        if not segment_free(nodes[near, 0], nodes[near, 1], nx, ny, circles, bounds):
            continue
        nodes[n, 0] = nx
        nodes[n, 1] = ny
        parents[n] = near
        n += 1
        gd2 = (nx - goal[0]) ** 2 + (ny - goal[1]) ** 2
        if gd2 < best_d2:
            best_d2 = gd2
            best = n - 1
        if gd2 <= step * step and segment_free(nx, ny, goal[0], goal[1], circles, bounds):
            nodes[n, 0] = goal[0]
            nodes[n, 1] = goal[1]
            parents[n] = n - 1
            n += 1
            return n, n - 1, n - 1
    return n, -1, best


@numba.njit(cache=True)
def shortcut(path: np.ndarray, circles: np.ndarray, bounds: np.ndarray, first: int) -> np.ndarray:
    """Indices of a greedy line-of-sight shortcut of ``path``, keeping points ``0..first``.

    From each kept point, jump to the farthest later point the segment to which is free.
    """
    k = path.shape[0]
    keep = np.empty(k, dtype=np.int64)
    m = 0
    for i in range(first + 1):
        keep[m] = i
        m += 1
    i = first
    while i < k - 1:
        j = k - 1
        while j > i + 1 and not segment_free(
            path[i, 0], path[i, 1], path[j, 0], path[j, 1], circles, bounds
        ):
            j -= 1
        keep[m] = j
        m += 1
        i = j
    return keep[:m]


# -- navigator ---------------------------------------------------------------------------------


def _finite(name: str, value: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != shape or not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite with shape {shape}, got {value!r}")
    return array


class Navigator:
    """ERRT path planner for one robot, with its persistent waypoint cache."""

    def __init__(
        self,
        field_geometry: FieldGeometry,
        robot_radius: float,
        rng: np.random.Generator,
        config: ERRTConfig | None = None,
    ) -> None:
        self.field = field_geometry
        self.robot_radius = float(robot_radius)
        self.config = config if config is not None else ERRTConfig()
        self._rng = rng
        margin = self.robot_radius + self.config.wall_clearance
        hx, hy = field_geometry.half_length - margin, field_geometry.half_width - margin
        if hx <= 0 or hy <= 0:
            raise ValueError(f"a robot of radius {robot_radius} m does not fit in the field")
        self.bounds = np.array([-hx, hx, -hy, hy])
        self._cache = np.zeros((self.config.cache_size, 2))
        self._cache_count = 0
        self._nodes = np.empty((self.config.max_nodes, 2))
        self._parents = np.empty(self.config.max_nodes, dtype=np.int64)

    @property
    def cache(self) -> np.ndarray:
        """The waypoints remembered from earlier plans, (n, 2) m."""
        return self._cache[: self._cache_count].copy()

    def clear_cache(self) -> None:
        """Forget earlier plans (a new trial, say)."""
        self._cache_count = 0

    def inflate(self, circles: np.ndarray) -> np.ndarray:
        """Obstacle circles ``[x, y, radius]`` grown by this robot's radius and the clearance."""
        c = np.array(circles, dtype=float).reshape(-1, 3)
        if not np.isfinite(c).all() or (c[:, 2] < 0).any():
            raise ValueError(f"obstacles must be finite [x, y, radius>=0] rows, got {circles!r}")
        c[:, 2] += self.robot_radius + self.config.clearance
        return c

    def free_point(self, xy: np.ndarray, inflated: np.ndarray) -> np.ndarray:
        """Nearest point to ``xy`` that is free (pushed into the field, out of circles)."""
        p = np.asarray(xy, dtype=float).copy()
        b = self.bounds
        for _ in range(8):
            p[0] = min(max(p[0], b[0]), b[1])
            p[1] = min(max(p[1], b[2]), b[3])
            if point_free(p[0], p[1], inflated, b):
                return p
            for cx, cy, r in inflated:
                d = p - (cx, cy)
                dist = float(np.hypot(*d))
                if dist < r:
                    away = d / dist if dist > 1e-9 else np.array([1.0, 0.0])
                    p = np.array([cx, cy]) + away * (r * (1 + 1e-6) + 1e-6)
        return p

    def plan(
        self, start: np.ndarray, goal: np.ndarray, obstacles: np.ndarray | None = None
    ) -> Plan:
        """Plan from ``start`` to ``goal`` (field frame, m) among ``obstacles`` (m, 3).

        A goal outside the field is an error; one within a robot radius of a wall or inside
        an obstacle is moved to the nearest free point. A start in collision is escaped.
        """
        start = _finite("start", start, (2,))
        goal = _finite("goal", goal, (2,))
        if not self.field.contains(goal):
            raise ValueError(
                f"goal {goal.tolist()} lies outside the field "
                f"(|x| <= {self.field.half_length}, |y| <= {self.field.half_width})"
            )
        circles = self.inflate(np.zeros((0, 3)) if obstacles is None else obstacles)
        b = self.bounds
        goal = self.free_point(goal, circles)
        escaped = not point_free(start[0], start[1], circles, b)
        head = [start]
        origin = start
        if escaped:
            origin = self.free_point(start, circles)
            head.append(origin)
        if segment_free(origin[0], origin[1], goal[0], goal[1], circles, b) and point_free(
            goal[0], goal[1], circles, b
        ):
            return Plan(np.array(head + [goal]), True, goal, straight=True, escaped=escaped)
        cfg = self.config
        uniforms = self._rng.random((cfg.max_iterations, 4))
        n, goal_node, best = grow_tree(
            origin,
            goal,
            circles,
            b,
            self._cache[: self._cache_count],
            uniforms,
            cfg.p_goal,
            cfg.p_waypoint,
            cfg.step,
            self._nodes,
            self._parents,
        )
        end = goal_node if goal_node >= 0 else best
        chain = []
        i = end
        while i >= 0:
            chain.append(i)
            i = self._parents[i]
        raw = np.vstack([np.array(head[:-1]).reshape(-1, 2), self._nodes[chain[::-1]]])
        first = len(head) - 1
        path = raw[shortcut(raw, circles, b, first)]
        if goal_node >= 0:
            self._remember(path[first + 1 : -1])
        return Plan(
            path,
            goal_node >= 0,
            goal,
            self._nodes[:n].copy(),
            self._parents[:n].copy(),
            escaped=escaped,
        )

    def _remember(self, waypoints: np.ndarray) -> None:
        """Refresh the cache with a path's waypoints, replacing random entries once full."""
        size = self.config.cache_size
        for w in waypoints:
            if self._cache_count < size:
                self._cache[self._cache_count] = w
                self._cache_count += 1
            else:
                self._cache[self._rng.integers(size)] = w
