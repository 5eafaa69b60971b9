"""The exact distance between two convex hulls given by their points, and the LR Mate 200iD/7L's
link hulls.

data/lrmate200id7l_hulls.npz holds, per link of the ROS-Industrial description (base_link,
link_1 .. link_6), the vertices of the convex hull of its collision mesh in the link frame,
metres, float32 as in the STL (tools/derive_envelopes.py writes it; source and licence in
data/NOTICE.md). The meshes are convex, so the hull of these vertices is the mesh itself: no
vertex is dropped, and a distance measured between two hulls is the distance between the meshes.

:func:`hull_distance` is the Gilbert-Johnson-Keerthi distance: the point of the Minkowski
difference A - B nearest the origin, sought on a simplex of at most four of its support points
(each a pair of vertex indices, one of A and one of B). It returns a bracket: ``upper`` is the
length of that point (a pair of hull points this far apart exists), ``lower`` the separation of
the hulls along its direction (every pair is at least this far apart); the true distance lies
between, and the iteration stops when they are ``tol`` apart. The last simplex can start the
next call on nearly the same pair (consecutive time samples), which then ends in an iteration or
two.
"""

import math
from functools import cache
from importlib.resources import files
from itertools import combinations
from typing import Final, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray, IntArray

LINKS: Final = ("base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6")
"""The description's links, in the order of :func:`tsreg_cli.kinematics.links.link_frames`."""

TOLERANCE: Final = 1e-10
"""Width of the bracket at which :func:`hull_distance` stops, metres."""


@cache
def link_hulls() -> tuple[FloatArray, ...]:
    """The (n_k, 3) hull vertices of each of the seven links (:data:`LINKS`), link frames,
    metres (float64 copies of the stored float32)."""
    source = files("tsreg_cli.kinematics") / "data" / "lrmate200id7l_hulls.npz"
    with source.open("rb") as stream, np.load(stream) as data:
        hulls = tuple(np.asarray(data[name], dtype=np.float64) for name in LINKS)
    for h in hulls:
        h.setflags(write=False)
    return hulls


class Separation(NamedTuple):
    """lower <= distance between two hulls <= upper, metres (lower <= 0: they touch or overlap;
    upper is then 0), and ``simplex`` (k <= 4, 2) the vertex indices (of A, of B) of the support
    points the nearest point lies on, to start a call on a nearby pair."""

    lower: float
    upper: float
    simplex: IntArray


_SUBSETS: Final = {
    (k, size): np.array(list(combinations(range(k), size)), dtype=np.intp)
    for k in range(1, 5)
    for size in range(1, k + 1)
}
"""Every subset of ``size`` of k <= 4 simplex points, (c, size) indices."""


def _affine_weights(gram: FloatArray, chosen: IntArray) -> FloatArray:
    """The weights (c, size), summing to one, of the point of each chosen face's affine hull
    nearest the origin, from the (k, k) Gram matrix of the points; NaN for a degenerate face."""
    count, size = chosen.shape
    system = np.ones((count, size + 1, size + 1))
    system[:, :size, :size] = gram[chosen[:, :, None], chosen[:, None, :]]
    system[:, size, size] = 0.0
    rhs = np.zeros((count, size + 1, 1))
    rhs[:, size] = 1.0
    try:
        out: FloatArray = np.linalg.solve(system, rhs)[:, :size, 0]
        return out
    except np.linalg.LinAlgError:  # one singular face: solve them one by one
        rows = []
        for s in system:
            try:
                rows.append(np.linalg.solve(s, rhs[0])[:size, 0])
            except np.linalg.LinAlgError:
                rows.append(np.full(size, np.nan))
        return np.array(rows)


def _nearest_on_simplex(points: FloatArray) -> tuple[FloatArray, IntArray]:
    """(k <= 4, 3) points -> the point of their convex hull nearest the origin (3,) and the
    indices of the points of the face it lies in.

    Every face is tried: the nearest point of its affine hull (the weights w, summing to one, with
    P P^T w constant), kept when the weights are non-negative, i.e. when it lies in the face. Each
    kept point is a convex combination of the points, so none is nearer than the true nearest
    point, and the face whose relative interior holds the true one yields it. The whole set is
    tried first: when its affine hull's nearest point lies in the hull, it is the hull's (the hull
    lies in the affine hull), which is what a simplex carried over from a nearby pair gives.
    """
    k = len(points)
    gram = points @ points.T
    if k > 1:
        system = np.ones((k + 1, k + 1))
        system[:k, :k] = gram
        system[k, k] = 0.0
        rhs = np.zeros(k + 1)
        rhs[k] = 1.0
        try:
            weights = np.linalg.solve(system, rhs)[:k]
        except np.linalg.LinAlgError:
            weights = np.zeros(k)
        if np.all(weights > 1e-12):
            return weights @ points, _SUBSETS[(k, k)][0]
    best = int(np.argmin(np.diag(gram)))  # the faces of one point: the vertices
    best_norm, nearest, kept = float(gram[best, best]), points[best], np.array([best])
    for size in range(2, k + 1):
        chosen = _SUBSETS[(k, size)]
        weights = _affine_weights(gram, chosen)
        valid = np.all(weights >= -1e-12, axis=1)  # NaN rows fail this too
        if not valid.any():
            continue
        weights, chosen = np.clip(weights[valid], 0.0, None), chosen[valid]
        weights /= weights.sum(axis=1, keepdims=True)
        candidates = np.einsum("cs,csk->ck", weights, points[chosen])
        norms = np.einsum("ck,ck->c", candidates, candidates)
        c = int(np.argmin(norms))
        if norms[c] < best_norm - 1e-24:
            best_norm, nearest = float(norms[c]), candidates[c]
            kept = chosen[c][weights[c] > 1e-12]
            if len(kept) == 0:
                kept = chosen[c][:1]
    return nearest, kept


def hull_distance(
    a: FloatArray,
    b: FloatArray,
    start: IntArray | None = None,
    tol: float = TOLERANCE,
    iterations: int = 100,
) -> Separation:
    """(n, 3) and (p, 3) points, metres -> the bracket of the distance between their convex hulls.

    ``start`` (k <= 4, 2): vertex indices (of ``a``, of ``b``) of a first simplex, e.g. the
    ``simplex`` of a previous call on a nearby pair; otherwise the first vertex of each.
    """
    simplex = np.zeros((1, 2), dtype=np.intp) if start is None else start
    points = a[simplex[:, 0]] - b[simplex[:, 1]]
    v, kept = _nearest_on_simplex(points)
    simplex = simplex[kept]
    lower = -np.inf
    for _ in range(iterations):
        norm = math.sqrt(float(v @ v))
        if norm < 1e-12:
            return Separation(min(lower, 0.0), 0.0, simplex)
        i, j = int(np.argmin(a @ v)), int(np.argmax(b @ v))  # support of A - B towards -v
        w = a[i] - b[j]
        lower = max(lower, float(v @ w) / norm)
        if norm - lower <= tol or any(p == i and q == j for p, q in simplex.tolist()):
            break
        simplex = np.vstack([simplex, [[i, j]]])
        v, kept = _nearest_on_simplex(a[simplex[:, 0]] - b[simplex[:, 1]])
        simplex = simplex[kept]
    upper = math.sqrt(float(v @ v))
    return Separation(min(lower, upper), upper, simplex)


def moved(points: FloatArray, pose: FloatArray) -> FloatArray:
    """(n, 3) points moved by the (4, 4) ``pose``."""
    out: FloatArray = points @ pose[:3, :3].T + pose[:3, 3]
    return out
