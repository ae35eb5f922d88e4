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

from keepout.compiled import hypot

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
        goal_margin: how far beyond an obstacle's grown circle a target inside it is moved
            (the moved goal is then kept while it stays outside the circle:
            :func:`settle_goal`), m.
        pool_blocks: how many refills' worth of random numbers the navigator draws at once
            (:meth:`Navigator.refill`): a plan moves on to the next block where a refill
            would have drawn a new pool, so the numbers a plan uses are the same for any
            value (when nothing else draws from the navigator's Generator), and a compiled
            caller goes back to Python for a refill this many times less often.
    """

    p_goal: float = 0.1
    p_waypoint: float = 0.6
    step: float = 0.15
    max_nodes: int = 400
    max_iterations: int = 800
    cache_size: int = 64
    clearance: float = 0.02
    wall_clearance: float = 0.01
    goal_margin: float = 0.02
    pool_blocks: int = 1

    def __post_init__(self) -> None:
        if not (0 <= self.p_goal and 0 <= self.p_waypoint and self.p_goal + self.p_waypoint <= 1):
            raise ValueError(
                f"need p_goal, p_waypoint >= 0 with sum <= 1, got {self.p_goal}, {self.p_waypoint}"
            )
        for name in ("step", "max_nodes", "max_iterations", "cache_size", "pool_blocks"):
            if not getattr(self, name) > 0:
                raise ValueError(f"ERRTConfig.{name} must be positive, got {getattr(self, name)!r}")
        if self.clearance < 0 or self.wall_clearance < 0 or not self.goal_margin >= 0:
            raise ValueError("clearances and the goal margin must be non-negative")


_NO_NODES = np.zeros((0, 2))  # shared by every straight plan: read-only
_NO_NODES.flags.writeable = False
_NO_PARENTS = np.zeros(0, dtype=np.int64)
_NO_PARENTS.flags.writeable = False


@dataclass(frozen=True)
class Plan:
    """One frame's plan.

    Attributes:
        path: (k, 2) waypoints from the start to the goal (or the best partial end), m. When
            the start lay inside an obstacle or outside the free field, the second point is
            the nearest free point (``escaped``) and only the segments after it are checked.
        reached: the path ends at the goal; False means no path was found and ``path`` leads
            to the tree node nearest the goal.
        goal: the goal planned to (the target, moved out of any obstacle it lay in and in
            from the walls), m.
        nodes, parents: the search tree (empty when the straight line was clear), for
            recordings.
        straight: the straight line to the goal was clear.
        escaped: the start was in collision and the path begins by leaving it.
    """

    path: np.ndarray
    reached: bool
    goal: np.ndarray
    nodes: np.ndarray = field(default_factory=lambda: _NO_NODES)
    parents: np.ndarray = field(default_factory=lambda: _NO_PARENTS)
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
) -> tuple[int, int, int, int]:
    """Grow an RRT from ``start`` until it connects to ``goal``.

    ``uniforms`` (iterations, 4) are the random numbers: which kind of target, which cached
    waypoint, and the two coordinates of a uniform sample. Writes the tree into ``nodes`` and
    ``parents``; returns (number of nodes, index of the goal node or -1, index of the node
    nearest the goal, rows of ``uniforms`` used).
    """
    nodes[0, 0] = start[0]
    nodes[0, 1] = start[1]
    parents[0] = -1
    n = 1
    best = 0
    best_d2 = (start[0] - goal[0]) ** 2 + (start[1] - goal[1]) ** 2
    n_cache = cache.shape[0]
    capacity = nodes.shape[0]
    used = 0
    for it in range(uniforms.shape[0]):
        if n >= capacity - 1:
            break
        used = it + 1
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
            return n, n - 1, n - 1, used
    return n, -1, best, used


@numba.njit(cache=True)
def _consider(px: float, py: float, x: float, y: float, circles: np.ndarray,
              bounds: np.ndarray, best: np.ndarray) -> None:
    """Keep ``(px, py)`` in ``best`` ``[x, y, squared distance]`` when it is free and nearer
    to ``(x, y)`` than the best so far."""
    d2 = (px - x) ** 2 + (py - y) ** 2
    if d2 < best[2] and point_free(px, py, circles, bounds):
        best[0], best[1], best[2] = px, py, d2


@numba.njit(cache=True)
def free_point(
    x: float, y: float, circles: np.ndarray, bounds: np.ndarray, out: np.ndarray
) -> None:
    """Write to ``out`` the free point nearest to ``(x, y)`` pushed into the bounds.

    The free set is the bounds box less the union of the circles, so its nearest point lies
    on one piece of its boundary -- the rim of a circle containing the point (straight out
    from the centre), a side of the box (straight across) -- or at a corner of it: where two
    rims cross, a rim crosses a side, or two sides meet. Each candidate is tried (rims
    slightly grown, so a point on one is outside it) and the nearest free one kept. Pushing
    out of each circle in turn instead can leave one circle into another, or past a wall.
    When nothing is free the point stays where the bounds put it.
    """
    x = min(max(x, bounds[0]), bounds[1])
    y = min(max(y, bounds[2]), bounds[3])
    if point_free(x, y, circles, bounds):
        out[0], out[1] = x, y
        return
    best = np.array([x, y, math.inf])
    n = circles.shape[0]
    for i in range(n):
        cx, cy, r = circles[i, 0], circles[i, 1], circles[i, 2]
        reach = r * (1 + 1e-6) + 1e-6
        dx, dy = x - cx, y - cy
        dist = math.sqrt(dx * dx + dy * dy)
        if dist < r:  # straight out of a circle the point lies in
            ax, ay = (dx / dist, dy / dist) if dist > 1e-9 else (1.0, 0.0)
            _consider(cx + ax * reach, cy + ay * reach, x, y, circles, bounds, best)
        for j in range(i + 1, n):  # where two rims cross
            ex, ey = circles[j, 0] - cx, circles[j, 1] - cy
            rj = circles[j, 2] * (1 + 1e-6) + 1e-6
            d = math.sqrt(ex * ex + ey * ey)
            if d < 1e-12 or d > reach + rj or d < abs(reach - rj):
                continue
            along = (d * d + reach * reach - rj * rj) / (2 * d)
            half = math.sqrt(max(reach * reach - along * along, 0.0))
            mx, my = cx + ex * along / d, cy + ey * along / d
            _consider(mx - ey * half / d, my + ex * half / d, x, y, circles, bounds, best)
            _consider(mx + ey * half / d, my - ex * half / d, x, y, circles, bounds, best)
        for k in range(4):  # where a rim crosses a side of the box: x = v for k < 2, else y = v
            v = bounds[k]
            off, centre = (v - cx, cy) if k < 2 else (v - cy, cx)
            if abs(off) > reach:
                continue
            half = math.sqrt(reach * reach - off * off)
            for u in (centre - half, centre + half):
                px, py = (v, u) if k < 2 else (u, v)
                _consider(px, py, x, y, circles, bounds, best)
    for k in range(4):  # straight across to a side, and the box's corners
        v = bounds[k]
        px, py = (v, y) if k < 2 else (x, v)
        _consider(px, py, x, y, circles, bounds, best)
        _consider(bounds[k // 2], bounds[2 + k % 2], x, y, circles, bounds, best)
    out[0], out[1] = best[0], best[1]


#: slots of a navigator's goal memory (:func:`settle_goal`): 1 + the circle a target was
#: moved out of (0: none), that target and the goal it was moved to
_LATCHED, _TX, _TY, _GX, _GY = range(5)
GOAL_MEMORY = 5


@numba.njit(cache=True)
def settle_goal(
    start: np.ndarray, goal: np.ndarray, circles: np.ndarray, bounds: np.ndarray,
    margin: float, memory: np.ndarray, out: np.ndarray,
) -> None:
    """Write to ``out`` the free point a goal is planned to: the goal itself when free; a
    goal inside a circle is moved out of it to ``margin`` beyond its edge, and that point is
    remembered in ``memory`` and kept while the target stays the same and within ``margin``
    of the circle -- moved out again on the same side should the circle come over it; then
    (:func:`free_point`) into the bounds and out of any other circle.

    Why remembered: the circles are tracked robots, extrapolated, whose centres jitter by a
    centimetre or two from frame to frame. A target near a centre would otherwise be pushed
    out on a different side each frame -- the robot would circle and never settle -- and
    even on one side a goal that jitters toward a braking robot makes it overshoot into
    what it avoids. The side is chosen once: away from the centre when the target lies in
    the outer half of the circle (the nearest free point), else toward the robot's start
    (the near side).
    """
    x, y = goal[0], goal[1]
    k = int(memory[_LATCHED]) - 1
    if k >= 0:
        if memory[_TX] == x and memory[_TY] == y and k < circles.shape[0]:
            cx, cy, r = circles[k, 0], circles[k, 1], circles[k, 2]
            if hypot(x - cx, y - cy) >= r + margin:
                k = -1  # the circle has left the target
            else:
                dx, dy = memory[_GX] - cx, memory[_GY] - cy
                d = math.sqrt(dx * dx + dy * dy)
                if d < r:  # it has come over the goal: out again, on the same side
                    if d < 1e-9:
                        dx, dy, d = 1.0, 0.0, 1.0
                    reach = (r + margin) / d
                    memory[_GX], memory[_GY] = cx + dx * reach, cy + dy * reach
        else:
            k = -1
    if k < 0:
        memory[_LATCHED] = 0.0
        for i in range(circles.shape[0]):
            cx, cy, r = circles[i, 0], circles[i, 1], circles[i, 2]
            dx, dy = x - cx, y - cy
            d = math.sqrt(dx * dx + dy * dy)
            if d >= r:
                continue
            if d < 0.5 * r:
                dx, dy = start[0] - cx, start[1] - cy
                d = math.sqrt(dx * dx + dy * dy)
            if d < 1e-9:
                dx, dy, d = 1.0, 0.0, 1.0
            reach = r + margin
            memory[_LATCHED], memory[_TX], memory[_TY] = i + 1.0, x, y
            memory[_GX], memory[_GY] = cx + dx / d * reach, cy + dy / d * reach
            k = i
            break
    if k >= 0:
        x, y = memory[_GX], memory[_GY]
    free_point(x, y, circles, bounds, out)


@numba.njit(cache=True)
def inflate(circles: np.ndarray, pad: float, out: np.ndarray) -> bool:
    """Copy obstacle rows ``[x, y, radius]`` into ``out`` with radii grown by ``pad``; False
    (and ``out`` unusable) when a number is not finite or a radius is negative."""
    for i in range(circles.shape[0]):
        x, y, r = circles[i, 0], circles[i, 1], circles[i, 2]
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(r)) or r < 0.0:
            return False
        out[i, 0] = x
        out[i, 1] = y
        out[i, 2] = r + pad
    return True


@numba.njit(cache=True)
def prepare(
    start: np.ndarray, goal: np.ndarray, circles: np.ndarray, bounds: np.ndarray,
    margin: float, memory: np.ndarray, points: np.ndarray,
) -> tuple[bool, bool]:
    """The quick part of a plan: writes the free goal (:func:`settle_goal`, with its
    ``margin`` and the goal memory ``memory``) to ``points[0]`` and the free origin (the
    start, or where it escapes to) to ``points[1]``; returns (escaped, straight), where
    straight means the segment from the origin to the goal is clear."""
    settle_goal(start, goal, circles, bounds, margin, memory, points[0])
    escaped = not point_free(start[0], start[1], circles, bounds)
    if escaped:
        free_point(start[0], start[1], circles, bounds, points[1])
    else:
        points[1, 0] = start[0]
        points[1, 1] = start[1]
    straight = segment_free(
        points[1, 0], points[1, 1], points[0, 0], points[0, 1], circles, bounds
    ) and point_free(points[0, 0], points[0, 1], circles, bounds)
    return escaped, straight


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


@numba.njit(cache=True)
def pool_cursor(cursor: int, need: int, rows: int) -> int:
    """Where a plan starts reading a pool of ``rows`` rows drawn as blocks of ``2 * need``
    (:attr:`ERRTConfig.pool_blocks`): a cursor past ``need`` into its block, where a
    refill of one block would have drawn a new pool, moves to the next block's start if
    the pool holds one (else :meth:`Navigator.refill` has drawn a new pool first)."""
    block = 2 * need
    start = (cursor // block) * block
    if cursor - start > need and start + 2 * block <= rows:
        return start + block
    return cursor


@numba.njit(cache=True)
def plan_path(
    start: np.ndarray,
    goal: np.ndarray,
    circles: np.ndarray,
    bounds: np.ndarray,
    settings: np.ndarray,
    cache: np.ndarray,
    counts: np.ndarray,
    pool: np.ndarray,
    nodes: np.ndarray,
    parents: np.ndarray,
    path: np.ndarray,
    free_goal: np.ndarray,
    memory: np.ndarray,
) -> tuple[int, int, bool, bool, bool]:
    """One whole ERRT plan (``circles`` already inflated): straight line when clear, else
    grow a tree, shortcut it and refresh the waypoint cache. ``memory`` is the navigator's
    goal memory (:func:`settle_goal`), read and updated.

    ``settings`` is ``[p_goal, p_waypoint, step, max_iterations, goal_margin]``; ``counts`` holds
    ``[cached waypoints, next unused row of pool]`` and is advanced; ``pool`` is a store of
    uniform random numbers (rows of 4) with room for ``max_iterations`` rows past the cursor
    and one more per point of the longest path (:meth:`Navigator.refill`). Writes the path
    to ``path`` and the goal planned to to ``free_goal``;
    returns (path length, tree nodes, reached, straight, escaped).
    """
    points = np.empty((2, 2))
    escaped, straight = prepare(start, goal, circles, bounds, settings[4], memory, points)
    free_goal[0] = points[0, 0]
    free_goal[1] = points[0, 1]
    path[0, 0] = start[0]
    path[0, 1] = start[1]
    first = 1 if escaped else 0  # the last point of the path's fixed head
    if escaped:
        path[1, 0] = points[1, 0]
        path[1, 1] = points[1, 1]
    if straight:
        path[first + 1, 0] = points[0, 0]
        path[first + 1, 1] = points[0, 1]
        return first + 2, 0, True, True, escaped
    cursor = pool_cursor(counts[1], int(settings[3]) + nodes.shape[0] + 2, pool.shape[0])
    n, goal_node, best, used = grow_tree(
        points[1], points[0], circles, bounds, cache[: counts[0]],
        pool[cursor : cursor + int(settings[3])], settings[0], settings[1], settings[2],
        nodes, parents,
    )
    cursor += used
    end = goal_node if goal_node >= 0 else best
    length = 0
    i = end
    while i >= 0:
        length += 1
        i = parents[i]
    raw = np.empty((first + length, 2))  # the head (start before escaping) and the tree path
    raw[0, 0] = start[0]
    raw[0, 1] = start[1]
    i = end
    for k in range(first + length - 1, first - 1, -1):
        raw[k, 0] = nodes[i, 0]
        raw[k, 1] = nodes[i, 1]
        i = parents[i]
    keep = shortcut(raw, circles, bounds, first)
    m = keep.shape[0]
    for k in range(m):
        path[k, 0] = raw[keep[k], 0]
        path[k, 1] = raw[keep[k], 1]
    if goal_node >= 0:
        size = cache.shape[0]
        for k in range(first + 1, m - 1):  # the waypoints between the head and the goal
            if counts[0] < size:
                slot = counts[0]
                counts[0] += 1
            else:
                slot = min(int(pool[cursor, 0] * size), size - 1)
                cursor += 1
            cache[slot, 0] = path[k, 0]
            cache[slot, 1] = path[k, 1]
    counts[1] = cursor
    return m, n, goal_node >= 0, False, escaped


# -- navigator ---------------------------------------------------------------------------------


_NO_CIRCLES = np.zeros((0, 3))
_NO_CIRCLES.flags.writeable = False


def _point(name: str, value: np.ndarray) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != (2,) or not math.isfinite(array[0] + array[1]):
        raise ValueError(f"{name} must be two finite numbers, got {value!r}")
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
        self.pad = self.robot_radius + self.config.clearance
        cfg = self.config
        self.settings = np.array([cfg.p_goal, cfg.p_waypoint, cfg.step, cfg.max_iterations,
                                  cfg.goal_margin], dtype=float)
        self.counts = np.zeros(2, dtype=np.int64)  # cached waypoints, pool cursor
        self.cache_store = np.zeros((cfg.cache_size, 2))
        self.nodes = np.empty((cfg.max_nodes, 2))
        self.parents = np.empty(cfg.max_nodes, dtype=np.int64)
        self.path = np.empty((cfg.max_nodes + 2, 2))
        #: the side a target inside an obstacle was moved out on (:func:`settle_goal`)
        self.goal_memory = np.zeros(GOAL_MEMORY)
        self.pool = np.empty((0, 4))
        self._last_safe_cursor = -1  # a plan needs a refill once the cursor passes this

    def reset(self, rng: np.random.Generator) -> None:
        """Forget earlier plans and draw from ``rng`` from now on (a new trial)."""
        self._rng = rng
        self.counts[:] = 0
        self.goal_memory[:] = 0.0
        self._last_safe_cursor = -1  # (the pool is kept: the first plan refills it)

    @property
    def refill_after(self) -> int:
        """The pool cursor (``counts[1]``) past which :meth:`refill` draws a new pool."""
        return self._last_safe_cursor

    def refill(self) -> None:
        """Make sure the pool of uniform numbers holds enough for one more plan.

        Plans take their random numbers from this pool, drawn from the navigator's Generator
        in large batches, so that a compiled caller needs no Generator of its own.
        """
        if self.counts[1] > self._last_safe_cursor:
            # at most one row per tree extension, then one per waypoint the path leaves
            # in a full cache (a path holds at most max_nodes + 2 points); blocks of twice
            # that, a plan moving on to the next block once one more plan might not fit
            # (:func:`pool_cursor`), the last block's such point the refill's
            need = self.config.max_iterations + self.config.max_nodes + 2
            blocks = self.config.pool_blocks
            rows = blocks * 2 * need
            if self.pool.shape[0] == rows:  # in place: a bundle holding the pool stays good
                self._rng.random(out=self.pool)
            else:
                self.pool = self._rng.random((rows, 4))
            self.counts[1] = 0
            self._last_safe_cursor = (blocks - 1) * 2 * need + need

    @property
    def cache(self) -> np.ndarray:
        """The waypoints remembered from earlier plans, (n, 2) m."""
        return self.cache_store[: self.counts[0]].copy()

    def inflate(self, circles: np.ndarray) -> np.ndarray:
        """Obstacle circles ``[x, y, radius]`` grown by this robot's radius and the clearance."""
        c = np.asarray(circles, dtype=float).reshape(-1, 3)
        out = np.empty_like(c)
        if not inflate(c, self.pad, out):
            raise ValueError(f"obstacles must be finite [x, y, radius>=0] rows, got {circles!r}")
        return out

    def plan(
        self, start: np.ndarray, goal: np.ndarray, obstacles: np.ndarray | None = None
    ) -> Plan:
        """Plan from ``start`` to ``goal`` (field frame, m) among ``obstacles`` (m, 3).

        A goal outside the field is an error; one within a robot radius of a wall is moved
        to the nearest free point, one inside an obstacle out of it, to a point kept from
        plan to plan while the target and the obstacle stay put (:func:`settle_goal`). A
        start in collision is escaped.
        """
        start = _point("start", start)
        goal = _point("goal", goal)
        if not self.field.contains(goal):
            raise ValueError(
                f"goal {goal.tolist()} lies outside the field "
                f"(|x| <= {self.field.half_length}, |y| <= {self.field.half_width})"
            )
        circles = self.inflate(_NO_CIRCLES if obstacles is None else obstacles)
        self.refill()
        free_goal = np.empty(2)
        m, n, reached, straight, escaped = plan_path(
            start, goal, circles, self.bounds, self.settings, self.cache_store, self.counts,
            self.pool, self.nodes, self.parents, self.path, free_goal, self.goal_memory,
        )
        return self.plan_made(m, n, reached, straight, escaped, free_goal)

    def plan_made(
        self, m: int, n: int, reached: bool, straight: bool, escaped: bool, free_goal: np.ndarray
    ) -> Plan:
        """The :class:`Plan` that :func:`plan_path` left in this navigator's buffers."""
        if straight:
            return Plan(self.path[:m].copy(), True, free_goal, straight=True, escaped=escaped)
        return Plan(self.path[:m].copy(), reached, free_goal, self.nodes[:n].copy(),
                    self.parents[:n].copy(), escaped=escaped)
