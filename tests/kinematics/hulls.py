"""The description's collision hulls (package data, :mod:`tsreg_cli.kinematics.hull_distance`)
moved by the tabulated chain, and an independent, slow distance between convex hulls that checks
the product's GJK.

:func:`minkowski_distance` builds the Minkowski difference A - B of two small point sets in full
(every pairwise difference), takes its convex hull with Qhull (scipy.spatial.ConvexHull) and
measures the origin against it: zero when the origin is inside every facet's half-space, else the
nearest of the hull's boundary triangles (the nearest point of a convex body to a point outside
lies on its boundary). It shares nothing with GJK but the question.
"""

import numpy as np
from scipy.spatial import ConvexHull

from tests.kinematics.chain import chain_frames
from tsreg_cli.arrays import FloatArray
from tsreg_cli.kinematics.hull_distance import LINKS, Separation, hull_distance, link_hulls
from tsreg_cli.simulate.collision import segment_distance

__all__ = ["LINKS", "Separation", "hull_distance", "hulls_at", "link_hulls", "minkowski_distance"]


def hulls_at(
    hulls: tuple[FloatArray, ...], joints: FloatArray, base: FloatArray
) -> list[FloatArray]:
    """The hulls moved to the (6,) ``joints`` (degrees, description convention) of an arm whose
    base plate is the (4, 4) ``base`` pose, by the tabulated chain (tests/kinematics/chain.py)."""
    frames = [base, *(base @ f for f in chain_frames(joints))]
    return [h @ f[:3, :3].T + f[:3, 3] for h, f in zip(hulls, frames, strict=True)]


def _origin_to_triangles(triangles: FloatArray) -> FloatArray:
    """(f, 3, 3) triangles -> (f,) the distance of the origin from each, metres."""
    p0, p1, p2 = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    normal = np.cross(p1 - p0, p2 - p0)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    height = np.einsum("fk,fk->f", normal, p0)
    foot = height[:, None] * normal  # the origin's projection onto each plane
    # the foot is inside when it lies on the inner side of all three edges
    inside = np.ones(len(triangles), dtype=bool)
    for s, e in ((p0, p1), (p1, p2), (p2, p0)):
        side = np.einsum("fk,fk->f", np.cross(e - s, foot - s), normal)
        inside &= side >= 0.0
    zero = np.zeros_like(p0)
    edges = np.min(
        [segment_distance(s, e, zero, zero) for s, e in ((p0, p1), (p1, p2), (p2, p0))], axis=0
    )
    out: FloatArray = np.where(inside, np.abs(height), edges)
    return out


def minkowski_distance(a: FloatArray, b: FloatArray) -> float:
    """The distance between the convex hulls of (n, 3) ``a`` and (p, 3) ``b``, metres (0 when
    they overlap), by the hull of their Minkowski difference (n * p points: small sets only)."""
    difference = (a[:, None, :] - b[None, :, :]).reshape(-1, 3)
    hull = ConvexHull(difference)
    if np.all(hull.equations[:, 3] <= 0.0):  # normal . 0 + offset <= 0: inside every facet
        return 0.0
    return float(_origin_to_triangles(difference[hull.simplices]).min())
