"""Euclidean distance from points to the convex hull of a few vertices.

An equilibrium set of a small zero-sum game is a polytope (Colonel Blotto's column player
has a whole segment of equilibria), so "distance from equilibrium" has to be the distance
to that set, not to one of its points. The projection onto a hull lies in the relative
interior of one face, spanned (Carathéodory) by at most ``d + 1`` affinely independent
vertices; the projection onto that face's affine hull is then feasible (barycentric weights
all non-negative). Trying every small subset of vertices and keeping the nearest feasible
projection is exact, and cheap for the handful of vertices such sets have.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

#: Most vertices a hull may have here (the subsets tried grow as 2^k).
MAX_VERTICES = 16
_FEASIBLE = -1e-12


def distance_to_hull(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance of each row of ``points`` ``(n, d)`` (or one ``(d,)`` point) to conv(vertices).

    ``vertices`` is ``(k, d)``; one vertex makes it the distance to a point.
    """
    v = np.atleast_2d(np.asarray(vertices, dtype=np.float64))
    p = np.asarray(points, dtype=np.float64)
    single = p.ndim == 1
    p = np.atleast_2d(p)
    if v.shape[0] == 0 or v.shape[1] != p.shape[1]:
        raise ValueError(f"hull of {v.shape[0]} vertices in R^{v.shape[1]} cannot measure "
                         f"points in R^{p.shape[1]}")
    if v.shape[0] > MAX_VERTICES:
        raise ValueError(f"hull has {v.shape[0]} vertices; at most {MAX_VERTICES} supported")
    best = np.full(p.shape[0], np.inf)
    for size in range(1, min(v.shape[0], v.shape[1] + 1) + 1):
        for subset in combinations(range(v.shape[0]), size):
            face = v[list(subset)]
            base = face[0]
            edges = (face[1:] - base).T  # (d, size - 1)
            if size > 1 and np.linalg.matrix_rank(edges) < size - 1:
                continue  # affinely dependent: a smaller subset spans the same face
            offset = p - base
            if size == 1:
                weights = np.ones((p.shape[0], 1))
                projection = np.broadcast_to(base, p.shape)
            else:
                mu = offset @ np.linalg.pinv(edges).T  # (n, size - 1)
                weights = np.column_stack([1.0 - mu.sum(axis=1), mu])
                projection = base + mu @ edges.T
            feasible = (weights >= _FEASIBLE).all(axis=1)
            distance = np.linalg.norm(p - projection, axis=1)
            best = np.where(feasible, np.minimum(best, distance), best)
    return best[0] if single else best
