"""ERRT navigator: collision-free paths, partial paths, cache memory, kernels v. reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from keepout.control.errt import (
    GOAL_MEMORY,
    ERRTConfig,
    Navigator,
    grow_tree,
    plan_path,
    shortcut,
)
from keepout.sim.config import FieldGeometry

FIELD = FieldGeometry()
RADIUS = 0.09


def _navigator(seed: int = 0, **config) -> Navigator:
    return Navigator(FIELD, RADIUS, np.random.default_rng(seed), ERRTConfig(**config))


def _path_ok(nav: Navigator, plan, obstacles) -> None:
    """Every segment after an escape keeps the robot's centre at least its radius plus the
    clearance from each obstacle's edge, and its radius plus the wall clearance inside the
    walls: judged here from the field's size and the settings, not by the planner's own
    ``segment_free``, ``inflate`` or ``bounds``."""
    config = nav.config
    obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 3)
    keep = obstacles[:, 2] + RADIUS + config.clearance  # centre-to-centre distance, m
    half = np.array([FIELD.length, FIELD.width]) / 2 - RADIUS - config.wall_clearance
    first = 1 if plan.escaped else 0
    path = plan.path
    assert np.all(np.isfinite(path))
    assert np.all(np.abs(path[first:]) <= half + 1e-12), (path, half)  # a box is convex
    for a, b in zip(path[first:], path[first + 1 :], strict=False):
        gaps = _segment_point_distances(a, b, obstacles[:, :2])
        assert np.all(gaps >= keep - 1e-9), (a, b, gaps - keep)


def _segment_point_distances(a: np.ndarray, b: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Least distance from each point to the segment a-b, by the segment's own frame: along
    it, a point projects inside (perpendicular distance) or beyond an end (distance to it)."""
    length = float(np.hypot(*(b - a)))
    if length == 0.0:
        return np.hypot(*(points - a).T)
    along = (b - a) / length
    rel = points - a
    s = rel @ along  # position along the segment, m
    across = np.abs(rel @ np.array([-along[1], along[0]]))
    to_end = np.minimum(np.hypot(*rel.T), np.hypot(*(points - b).T))
    return np.where((s >= 0.0) & (s <= length), across, to_end)


def test_the_oracle_itself():
    a, b = np.array([0.0, 0.0]), np.array([2.0, 0.0])
    points = np.array([[1.0, 0.5], [-1.0, 0.0], [3.0, 1.0], [1.0, -0.25]])
    np.testing.assert_allclose(_segment_point_distances(a, b, points),
                               [0.5, 1.0, np.sqrt(2.0), 0.25])


xs = st.floats(-1.3, 1.3)
ys = st.floats(-1.05, 1.05)
circles = st.lists(st.tuples(xs, ys, st.floats(0.02, 0.25)), max_size=8)
anywhere = st.tuples(st.floats(-FIELD.length / 2, FIELD.length / 2),
                     st.floats(-FIELD.width / 2, FIELD.width / 2))  # goals up to the walls


@settings(max_examples=60, deadline=None)
@given(
    start=st.tuples(xs, ys), goal=anywhere, obstacles=circles, seed=st.integers(0, 2**16)
)
def test_every_path_is_collision_free_and_inside(start, goal, obstacles, seed):
    nav = _navigator(seed)
    obstacles = np.array(obstacles, dtype=float).reshape(-1, 3)
    plan = nav.plan(np.array(start), np.array(goal), obstacles)
    _path_ok(nav, plan, obstacles)
    np.testing.assert_allclose(plan.path[0], start)
    if plan.reached:
        np.testing.assert_allclose(plan.path[-1], plan.goal)


def test_straight_line_when_clear():
    plan = _navigator().plan(
        np.array([-1.0, 0.5]), np.array([1.0, 0.5]), np.array([[0.0, -0.5, 0.09]])
    )
    assert plan.straight and plan.reached and len(plan.path) == 2


def test_detours_around_a_robot():
    obstacles = np.array([[0.0, 0.0, 0.09]])
    nav = _navigator()
    plan = nav.plan(np.array([-1.0, 0.0]), np.array([1.0, 0.0]), obstacles)
    assert plan.reached and not plan.straight and len(plan.path) >= 3
    _path_ok(nav, plan, obstacles)
    assert len(nav.cache) > 0


def test_no_path_reports_best_partial():
    ring = np.array(
        [
            [0.5 + 0.3 * np.cos(a), 0.3 * np.sin(a), 0.1]
            for a in np.linspace(0, 2 * np.pi, 12, endpoint=False)
        ]
    )
    nav = _navigator()
    plan = nav.plan(np.array([-1.0, 0.0]), np.array([0.5, 0.0]), ring)
    assert not plan.reached
    _path_ok(nav, plan, ring)
    end_gap = np.hypot(*(plan.path[-1] - plan.goal))
    assert end_gap == pytest.approx(np.min(np.hypot(*(plan.nodes - plan.goal).T)))
    assert end_gap < 1.0


def test_waypoint_cache_makes_consecutive_plans_alike():
    """Replanning every frame from a start that creeps along, with and without the cache:
    with it, consecutive paths stay closer to each other."""
    obstacles = np.array([[0.0, 0.0, 0.12], [0.1, 0.35, 0.09], [0.1, -0.35, 0.09]])

    def churn(p_waypoint: float) -> float:
        changes = []
        for seed in range(4):
            nav = _navigator(seed, p_waypoint=p_waypoint)
            previous = None
            for k in range(25):
                start = np.array([-1.0 + 0.01 * k, 0.02 * np.sin(k)])
                path = nav.plan(start, np.array([1.0, 0.0]), obstacles).path
                samples = _resample(path, 20)
                if previous is not None:
                    changes.append(np.mean(np.hypot(*(samples - previous).T)))
                previous = samples
        return float(np.mean(changes))

    assert churn(0.6) < 0.7 * churn(0.0)


def _resample(path: np.ndarray, n: int) -> np.ndarray:
    lengths = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
    s = np.linspace(0.0, lengths[-1], n)
    return np.column_stack([np.interp(s, lengths, path[:, 0]), np.interp(s, lengths, path[:, 1])])


def test_compiled_kernels_match_reference():
    rng = np.random.default_rng(5)
    for _ in range(20):
        circles = np.column_stack([rng.uniform(-1, 1, (6, 2)), rng.uniform(0.1, 0.3, 6)])
        bounds = np.array([-1.3, 1.3, -1.05, 1.05])
        cache = rng.uniform(-1, 1, (10, 2))
        uniforms = rng.random((300, 4))
        start, goal = np.array([-1.2, -0.9]), np.array([1.2, 0.9])
        out = []
        for fn in (grow_tree, grow_tree.py_func):
            nodes, parents = np.zeros((200, 2)), np.zeros(200, dtype=np.int64)
            n, g, b, used = fn(
                start, goal, circles, bounds, cache, uniforms, 0.1, 0.5, 0.15, nodes, parents
            )
            out.append((n, g, b, used, nodes[:n].copy(), parents[:n].copy()))
        assert out[0][:4] == out[1][:4]
        np.testing.assert_array_equal(out[0][4], out[1][4])
        np.testing.assert_array_equal(out[0][5], out[1][5])
        path = out[0][4]
        np.testing.assert_array_equal(
            shortcut(path, circles, bounds, 0), shortcut.py_func(path, circles, bounds, 0)
        )


def test_compiled_plan_matches_reference():
    """The whole plan (escape, straight line, tree, shortcut, cache refresh) compiled and as
    plain Python agree exactly, and draw the same numbers from the pool."""
    rng = np.random.default_rng(11)
    bounds = np.array([-1.3, 1.3, -1.05, 1.05])
    settings = np.array([0.1, 0.6, 0.15, 300.0, 0.02])
    pool = rng.random((2000, 4))
    cache = [rng.uniform(-1, 1, (8, 2))]
    cache.append(cache[0].copy())
    counts = [np.array([3, 0]), np.array([3, 0])]
    memory = [np.zeros(GOAL_MEMORY), np.zeros(GOAL_MEMORY)]
    moved = 0
    for i in range(40):
        circles = np.column_stack([rng.uniform(-1, 1, (5, 2)), rng.uniform(0.05, 0.3, 5)])
        start, goal = rng.uniform(-1.2, 1.2, 2), rng.uniform(-1.2, 1.2, 2)
        if i % 2:  # one goal inside an obstacle that jitters: the goal memory kept, renewed
            goal = np.array([0.31, -0.2])
            circles[0] = [0.3 + rng.uniform(-0.03, 0.03), -0.2 + rng.uniform(-0.03, 0.03), 0.2]
        results = []
        for k, fn in enumerate((plan_path, plan_path.py_func)):
            counts[k][1] = 0
            nodes, parents = np.zeros((200, 2)), np.zeros(200, dtype=np.int64)
            path, free_goal = np.zeros((202, 2)), np.zeros(2)
            m, n, *flags = fn(start, goal, circles, bounds, settings, cache[k], counts[k],
                              pool, nodes, parents, path, free_goal, memory[k])
            results.append((m, n, flags, path[:m].copy(), free_goal, counts[k].copy()))
        fast, plain = results
        assert fast[:3] == plain[:3]
        np.testing.assert_array_equal(fast[3], plain[3])
        np.testing.assert_array_equal(fast[4], plain[4])
        np.testing.assert_array_equal(fast[5], plain[5])
        np.testing.assert_array_equal(cache[0], cache[1])
        np.testing.assert_array_equal(memory[0], memory[1])
        moved += memory[0][0] > 0
    assert counts[0][0] == 8  # the cache filled up and was refreshed
    assert moved >= 10  # goals were moved out of obstacles and remembered


def test_bad_input_and_recovery():
    nav = _navigator()
    with pytest.raises(ValueError, match="outside the field"):
        nav.plan(np.array([0.0, 0.0]), np.array([2.0, 0.0]))
    with pytest.raises(ValueError, match="finite"):
        nav.plan(np.array([np.nan, 0.0]), np.array([1.0, 0.0]))
    with pytest.raises(ValueError, match="finite"):
        nav.plan(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([[0, 0, np.inf]]))
    # a start inside an obstacle is left by the shortest way, then planned from
    obstacles = np.array([[0.0, 0.0, 0.09]])
    plan = nav.plan(np.array([0.05, 0.0]), np.array([1.0, 0.5]), obstacles)
    assert plan.escaped and plan.reached
    assert np.hypot(*plan.path[1]) >= 0.09 + RADIUS + nav.config.clearance - 1e-9
    _path_ok(nav, plan, obstacles)
    # a goal inside an obstacle or against a wall is moved to the nearest free point
    plan = nav.plan(np.array([-1.0, 0.0]), np.array([0.6, 0.0]), np.array([[0.6, 0.0, 0.09]]))
    assert plan.reached and plan.goal[0] != 0.6
    plan = nav.plan(np.array([-1.0, 0.0]), np.array([1.4, 1.15]))
    assert plan.reached and FIELD.contains(plan.goal, margin=RADIUS)
    with pytest.raises(ValueError):
        ERRTConfig(p_goal=0.6, p_waypoint=0.6)


def test_the_random_pool_always_holds_a_whole_plan():
    """With a tiny cache that is always full, every waypoint of a long path draws a number
    for its slot: the pool must still hold the worst plan past its cursor."""
    config = ERRTConfig(cache_size=1, max_iterations=30, step=0.6, max_nodes=40)
    nav = Navigator(FIELD, RADIUS, np.random.default_rng(0), config)
    rng = np.random.default_rng(1)
    for _ in range(2000):
        obstacles = np.column_stack([rng.uniform(-1, 1, (4, 2)), rng.uniform(0.05, 0.3, 4)])
        start, goal = rng.uniform(-1.0, 1.0, 2), rng.uniform(-1.0, 1.0, 2)
        nav.refill()
        room = len(nav.pool) - nav.counts[1]
        assert room >= config.max_iterations + config.max_nodes + 2
        nav.plan(start, goal, obstacles)
        assert nav.counts[1] <= len(nav.pool)


def test_pool_blocks_give_the_same_plans_with_fewer_refills():
    """A pool drawn as several refills' blocks at once: every plan the same, to the bit, as
    with a pool drawn one refill at a time (a plan moves to the next block where a refill
    drew a new pool), and the pool drawn again several times less often (a refill sends the
    cursor back to the pool's start) into the same array (a bundle holding it stays good)."""
    config = dict(cache_size=4, max_iterations=30, step=0.3, max_nodes=40)
    navs = [_navigator(5, **config), _navigator(5, pool_blocks=4, **config)]
    refills = [0, 0]
    held = [math.inf, math.inf]  # each pool's cursor after the last plan
    pools = [None, None]
    rng = np.random.default_rng(2)
    for _ in range(300):
        obstacles = np.column_stack([rng.uniform(-1, 1, (6, 2)), rng.uniform(0.1, 0.3, 6)])
        start, goal = rng.uniform(-1.0, 1.0, 2), rng.uniform(-1.0, 1.0, 2)
        plans = []
        for k, nav in enumerate(navs):
            plans.append(nav.plan(start, goal, obstacles))
            refills[k] += nav.counts[1] < held[k]
            held[k] = nav.counts[1]
            assert pools[k] is None or nav.pool is pools[k], "a refill draws in place"
            pools[k] = nav.pool
        np.testing.assert_array_equal(plans[0].path, plans[1].path)
        np.testing.assert_array_equal(plans[0].nodes, plans[1].nodes)
    assert refills[0] > 10  # refills happened, and crossed blocks
    assert refills[1] <= refills[0] / 3
    with pytest.raises(ValueError, match="pool_blocks"):
        ERRTConfig(pool_blocks=0)


@pytest.mark.parametrize("offset", [(0.0, 0.0), (0.03, -0.02), (0.0, 0.15), (-0.12, -0.1)])
def test_a_target_inside_a_jittering_obstacle_keeps_one_goal(offset):
    """A target inside a tracked robot: its estimate jitters by a centimetre a frame, and
    the goal planned to must stay the one point, outside the grown circle by the margin,
    on the robot's side for a target near the centre and on the target's side otherwise."""
    nav = _navigator(3)
    rng = np.random.default_rng(7)
    start, centre = np.array([-0.8, 0.3]), np.array([0.2, -0.1])
    target = centre + offset
    goals = []
    for _ in range(40):
        jitter = rng.uniform(-0.01, 0.01, 2)
        obstacle = np.array([[*(centre + jitter), RADIUS]])
        plan = nav.plan(start, target, obstacle)
        goals.append(plan.goal.copy())
        grown = RADIUS + nav.pad
        assert np.hypot(*(plan.goal - centre - jitter)) >= grown
    assert all(np.array_equal(goal, goals[0]) for goal in goals)
    reach = RADIUS + nav.pad + nav.config.goal_margin
    assert np.hypot(*(goals[0] - centre)) == pytest.approx(reach, abs=0.011)
    side = np.asarray(offset) if np.hypot(*offset) >= 0.5 * (RADIUS + nav.pad) else start - centre
    assert np.dot(goals[0] - centre, side) > 0.9 * reach * np.hypot(*side)
    # a new target, or the obstacle moved away from under it, is planned afresh
    assert not np.array_equal(nav.plan(start, target + 0.01, obstacle).goal, goals[0])
    far = np.array([[*(centre + 0.5), RADIUS]])
    np.testing.assert_array_equal(nav.plan(start, target, far).goal, target)


def _nearest_free_by_grid(nav: Navigator, point, obstacles, step: float = 5e-4) -> float:
    """The distance from ``point`` (already inside the field's free box) to the nearest free
    point, by brute force over a fine grid: free means inside the box worked out from the
    field and the settings and at least radius + clearance from every obstacle's edge."""
    obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 3)
    keep = obstacles[:, 2] + RADIUS + nav.config.clearance
    half = np.array([FIELD.length, FIELD.width]) / 2 - RADIUS - nav.config.wall_clearance
    reach = keep.max() * 2 + 0.01
    xs = np.arange(max(point[0] - reach, -half[0]), min(point[0] + reach, half[0]) + step, step)
    ys = np.arange(max(point[1] - reach, -half[1]), min(point[1] + reach, half[1]) + step, step)
    gx, gy = np.meshgrid(np.minimum(xs, half[0]), np.minimum(ys, half[1]))
    free = np.ones(gx.shape, dtype=bool)
    for (cx, cy, _), k in zip(obstacles, keep, strict=True):
        free &= np.hypot(gx - cx, gy - cy) >= k
    return float(np.hypot(gx - point[0], gy - point[1])[free].min())


CORNERED = {
    # start, obstacles: where pushing out of each circle in turn left the field or a circle
    "two circles on the x axis at the +x wall": ((1.0, 0.0), [[1.125, 0.0, 0.125],
                                                              [0.875, 0.0, 0.25]]),
    "one circle at the +x wall": ((1.25, 0.3), [[1.2, 0.3, 0.1]]),
    "in a corner": ((1.25, 1.0), [[1.2, 0.95, 0.12]]),
    "between two touching circles": ((0.0, 0.0), [[-0.1, 0.0, 0.12], [0.1, 0.0, 0.12]]),
    "three circles round the start": ((0.0, 0.0), [[0.15, 0.0, 0.1], [-0.075, 0.13, 0.1],
                                                   [-0.075, -0.13, 0.1]]),
}


@pytest.mark.parametrize("name", CORNERED)
def test_a_cornered_start_escapes_to_the_nearest_free_point_in_the_field(name):
    """Found by the independent oracle (issue 18): a start inside two overlapping obstacles
    by the +x wall was pushed out along +x to x = 1.36 m, outside the free field that ends
    at 1.3 m, because the escape pushed out of each circle in turn and never turned aside.
    The escape must land in the free field, outside every grown obstacle, and be the
    nearest such point (a brute-force grid finds none nearer), and the plan go on clean."""
    start, obstacles = np.array(CORNERED[name][0]), np.array(CORNERED[name][1])
    nav = _navigator()
    plan = nav.plan(start, np.array([0.0, -0.8]), obstacles)
    assert plan.escaped
    escape = plan.path[1]
    keep = obstacles[:, 2] + RADIUS + nav.config.clearance
    half = np.array([FIELD.length, FIELD.width]) / 2 - RADIUS - nav.config.wall_clearance
    assert np.all(np.abs(escape) <= half + 1e-12), (escape, half)
    assert np.all(np.hypot(*(obstacles[:, :2] - escape).T) >= keep), escape
    inside = np.clip(start, -half, half)
    nearest = _nearest_free_by_grid(nav, inside, obstacles)
    assert np.hypot(*(escape - inside)) <= nearest + 1e-4, (escape, nearest)
    _path_ok(nav, plan, obstacles)


def test_escapes_from_random_clusters_by_the_walls_are_free_and_nearest():
    """Forty seeded clusters of one to three obstacles, most near a wall or a corner, each
    round a start inside at least one of them: every escape lands in the free field,
    outside every grown obstacle, and no point a brute-force grid finds is nearer."""
    rng = np.random.default_rng(18)
    nav = _navigator()
    half = np.array([FIELD.length, FIELD.width]) / 2 - RADIUS - nav.config.wall_clearance
    done = 0
    while done < 40:
        centre = rng.uniform(-1, 1, 2) * (half + 0.05)
        n = int(rng.integers(1, 4))
        obstacles = np.column_stack([centre + rng.normal(0.0, 0.1, (n, 2)),
                                     rng.uniform(0.03, 0.15, n)])
        start = centre + rng.normal(0.0, 0.05, 2)
        keep = obstacles[:, 2] + RADIUS + nav.config.clearance
        inside = np.clip(start, -half, half)
        if not np.any(np.hypot(*(obstacles[:, :2] - inside).T) < keep):
            continue
        plan = nav.plan(start, np.array([0.0, 0.0]), obstacles)
        escape = plan.path[1]
        assert plan.escaped
        assert np.all(np.abs(escape) <= half + 1e-12), (escape, obstacles)
        assert np.all(np.hypot(*(obstacles[:, :2] - escape).T) >= keep), (escape, obstacles)
        nearest = _nearest_free_by_grid(nav, inside, obstacles, step=1e-3)
        assert np.hypot(*(escape - inside)) <= nearest + 1e-4, (escape, nearest, obstacles)
        done += 1
