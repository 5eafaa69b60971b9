"""Capsules that contain a convex point set: the fit behind the link envelopes.

A capsule is the set of points within ``radius`` of the segment ``start``-``end``. It is convex,
so it contains the convex hull of a point set as soon as it contains the set's points. A link's
collision mesh may be cut by a plane into pieces (the mesh's hull on each side of the plane, whose
vertices are the hull's vertices on that side and the points where the hull's edges cross the
plane); a capsule per piece then contains the whole hull. The fit itself
(:func:`smallest_capsule`) minimises the capsule's volume over its axis; whatever it finds, the
radius is the largest distance of a point from the segment (:func:`containing_radius`), so the
capsule contains every point by construction. Lengths are metres.

Only the generator of :mod:`tsreg_cli.kinematics.link_envelopes` (tools/derive_envelopes.py) and
the tests use the fit; the playback reads the derived numbers.
"""

import math
from typing import Any, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray

Point = tuple[float, float, float]


class HalfSpace(NamedTuple):
    """The points x with ``normal`` . x <= ``offset`` (metres) of a link frame."""

    normal: Point
    offset: float


class LinkCapsule(NamedTuple):
    """One capsule of a link's envelope, fixed in the link's frame.

    ``link`` indexes the description's links (0 base_link, 1-6 link_1 .. link_6, the frames of
    :func:`tsreg_cli.kinematics.links.link_frames`); ``start``, ``end`` (metres, link frame) are
    the segment, ``radius`` (metres) its radius; ``piece`` is the half-space of the link's
    collision mesh the capsule contains (None: all of it).
    """

    name: str
    link: int
    start: Point
    end: Point
    radius: float
    piece: HalfSpace | None


class Fit(NamedTuple):
    """A capsule: segment ``start``, ``end`` (3,) and ``radius``, metres."""

    start: FloatArray
    end: FloatArray
    radius: float


def segment_point_distance(points: FloatArray, start: FloatArray, end: FloatArray) -> FloatArray:
    """(n, 3) points, segment ends (3,) -> (n,) distances of the points from the segment, metres."""
    d = end - start
    length2 = float(d @ d)
    if length2 <= 0.0:
        t = np.zeros(len(points))
    else:
        t = np.clip((points - start) @ d / length2, 0.0, 1.0)
    out: FloatArray = np.linalg.norm(points - (start + t[:, None] * d), axis=1)
    return out


def containing_radius(points: FloatArray, start: FloatArray, end: FloatArray) -> float:
    """The smallest radius of the capsule on ``start``-``end`` (3,) that contains every one of
    the (n, 3) ``points``, metres."""
    return float(np.max(segment_point_distance(points, start, end)))


def hull_piece(points: FloatArray, piece: HalfSpace | None) -> FloatArray:
    """(n, 3) points -> (p, 3) the vertices of their convex hull inside the half-space ``piece``:
    the hull's vertices on its side and the points where the hull's edges cross its plane (every
    edge of the hull's triangulation; a crossing of a diagonal lies inside a face, harmless). A
    set that contains these contains the hull's part in the half-space. None: the hull's
    vertices."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(points)
    vertices: FloatArray = points[hull.vertices]
    if piece is None:
        return vertices
    normal = np.asarray(piece.normal, dtype=float)
    side = points @ normal - piece.offset
    edges = np.concatenate([hull.simplices[:, [0, 1]], hull.simplices[:, [1, 2]]])
    edges = np.concatenate([edges, hull.simplices[:, [2, 0]]])
    a, b = side[edges[:, 0]], side[edges[:, 1]]
    crossing = edges[(a < 0.0) & (b > 0.0) | (a > 0.0) & (b < 0.0)]
    sa, sb = side[crossing[:, 0]], side[crossing[:, 1]]
    t = (sa / (sa - sb))[:, None]
    cut = points[crossing[:, 0]] + t * (points[crossing[:, 1]] - points[crossing[:, 0]])
    inside = vertices[vertices @ normal - piece.offset <= 0.0]
    out: FloatArray = np.unique(np.concatenate([inside, cut]), axis=0)
    return out


def _axial(points: FloatArray, centre: FloatArray, axis: FloatArray) -> tuple[FloatArray, ...]:
    """Axial coordinates (n,) and distances from the axis line (n,) of the points."""
    d = points - centre
    s = d @ axis
    rho = np.linalg.norm(d - s[:, None] * axis, axis=1)
    return s, rho


def _ends(s: FloatArray, rho: FloatArray, radius: FloatArray) -> tuple[FloatArray, FloatArray]:
    """For radii (k,) >= max rho: the shortest segment [t0, t1] of the axis whose capsule holds
    every point (t1 < t0: a sphere at any t in [t1, t0] does)."""
    w = np.sqrt(np.maximum(radius[:, None] ** 2 - rho[None, :] ** 2, 0.0))
    return np.min(s + w, axis=1), np.max(s - w, axis=1)


def _volume(radius: FloatArray, t0: FloatArray, t1: FloatArray) -> FloatArray:
    out: FloatArray = (
        math.pi * radius**2 * np.maximum(t1 - t0, 0.0) + 4.0 / 3.0 * math.pi * radius**3
    )
    return out


def axis_capsule(points: FloatArray, centre: FloatArray, axis: FloatArray) -> tuple[Fit, float]:
    """The smallest-volume capsule around the (n, 3) ``points`` whose segment lies on the line
    through ``centre`` (3,) along the unit ``axis`` (3,), and its volume (m^3).

    For a radius r no smaller than every point's distance rho from the line, the shortest segment
    is [min(s + w), max(s - w)] with s the points' axial coordinates and w = sqrt(r^2 - rho^2);
    the volume is then a function of r alone: the best of a coarse grid, refined by a bounded
    scalar search between its neighbours.
    """
    from scipy.optimize import minimize_scalar

    s, rho = _axial(points, centre, axis)
    low, span = float(rho.max()), float(np.ptp(s)) + 1e-9
    grid = np.linspace(low, low + span, 17)
    k = int(np.argmin(_volume(grid, *_ends(s, rho, grid))))

    def volume(r: float) -> float:
        radius = np.array([r])
        return float(_volume(radius, *_ends(s, rho, radius))[0])

    bounds = (float(grid[max(k - 1, 0)]), float(grid[min(k + 1, len(grid) - 1)]))
    found = minimize_scalar(volume, bounds=bounds, method="bounded", options={"xatol": 1e-7})
    r = float(found.x) if float(found.fun) < volume(float(grid[k])) else float(grid[k])
    t0, t1 = (float(v[0]) for v in _ends(s, rho, np.array([r])))
    if t1 < t0:
        t0 = t1 = (t0 + t1) / 2.0
    start, end = centre + t0 * axis, centre + t1 * axis
    return Fit(start, end, containing_radius(points, start, end)), volume(r)


def _basis(axis: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    u = axis / np.linalg.norm(axis)
    other = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(u, other)
    e1 /= np.linalg.norm(e1)
    return u, e1, np.cross(u, e1)


def smallest_capsule(points: FloatArray, axes: FloatArray) -> Fit:
    """A small-volume capsule containing the (n, 3) ``points``: from each of the (k, 3) starting
    ``axes`` through the points' centroid, the axis line (direction and position, 4 parameters)
    is moved by Nelder-Mead to lower the volume of :func:`axis_capsule`; the smallest is kept.
    Whatever the search finds, the radius contains every point."""
    from scipy.optimize import minimize

    centroid = points.mean(axis=0)
    best: tuple[float, Fit] | None = None
    for axis in np.atleast_2d(axes):
        u0, e1, e2 = _basis(np.asarray(axis, dtype=float))

        def line(
            x: FloatArray, u0: FloatArray = u0, e1: FloatArray = e1, e2: FloatArray = e2
        ) -> tuple[FloatArray, FloatArray]:
            u = u0 + x[0] * e1 + x[1] * e2
            return centroid + x[2] * e1 + x[3] * e2, u / np.linalg.norm(u)

        def volume(x: FloatArray, line: Any = line) -> float:
            return axis_capsule(points, *line(x))[1]

        simplex = np.vstack([np.zeros(4), np.diag([0.1, 0.1, 0.01, 0.01])])
        options = {"xatol": 1e-7, "fatol": 1e-13, "maxiter": 3000, "initial_simplex": simplex}
        found = minimize(volume, np.zeros(4), method="Nelder-Mead", options=options)
        fit, vol = axis_capsule(points, *line(np.asarray(found.x, dtype=float)))
        if best is None or vol < best[0]:
            best = (vol, fit)
    assert best is not None
    return best[1]


def rounded(fit: Fit, points: FloatArray, decimals: int) -> Fit:
    """``fit`` with its ends rounded to ``decimals`` decimals of a metre and its radius the
    distance of the farthest of the (n, 3) ``points`` from the rounded segment, rounded up to
    them: still containing every point, and the numbers as they are written down."""
    start, end = np.round(fit.start, decimals), np.round(fit.end, decimals)
    need = containing_radius(points, start, end)
    step = 10.0**-decimals
    radius = round(math.ceil(need / step) * step, decimals)
    while radius < need:
        radius = round(radius + step, decimals)
    return Fit(start, end, radius)
