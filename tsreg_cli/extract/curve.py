"""Ordering a point cloud end to end and resampling it as uniformly spaced nodes.

A point's place along the curve (its arc-length coordinate ``s``) comes either from one frame (the
longest path of a spanning tree over a coarse voxel grid) or from tracked nodes (the nearest
node's place); the centreline is then the per-``s``-bin median, extended to the outermost points.
"""

from typing import Any, NamedTuple

import numpy as np

from tsreg_cli.arrays import BoolArray, FloatArray
from tsreg_cli.extract.cloud import voxel_means
from tsreg_cli.extract.strip import END_BINS, sharpen_creases, square_end
from tsreg_cli.polyline import cumulative_length


def _along(points: FloatArray, path: FloatArray) -> FloatArray:
    """Arc-length coordinate (K,) of points along an ordered polyline ``path`` (L, 3)."""
    from scipy.spatial import cKDTree

    s_path = cumulative_length(path)
    tangent = np.gradient(path, axis=0)
    if len(path) > 3:  # voxel means zigzag: the ends' directions over three steps
        tangent[0], tangent[-1] = path[3] - path[0], path[-1] - path[-4]
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    _, j = cKDTree(path).query(points)
    out: FloatArray = s_path[j] + np.sum((points - path[j]) * tangent[j], axis=1)
    return out


def spanning_path(points: FloatArray, voxel: float) -> FloatArray:
    """The longest path (L, 3) through the minimum spanning tree of the points' voxel means."""
    from scipy.sparse.csgraph import minimum_spanning_tree, shortest_path
    from scipy.spatial.distance import cdist

    coarse = voxel_means(points, voxel)
    if len(coarse) < 2:
        return coarse
    tree = minimum_spanning_tree(cdist(coarse, coarse))
    d0 = shortest_path(tree, directed=False, indices=0)
    a = int(np.argmax(d0))
    da, pred = shortest_path(tree, directed=False, indices=a, return_predecessors=True)
    b = int(np.argmax(da))
    order = [b]
    while order[-1] != a:
        order.append(int(pred[order[-1]]))
    return coarse[order[::-1]]


def single_frame_s(points: FloatArray, voxel: float, flat: bool) -> FloatArray:
    """Arc-length coordinates (K,) along the spanning path. On a ``flat`` strip wider than the
    voxels (a cloth's hem) the path zigzags across it; each vertex is averaged with its two
    neighbours to take the zigzag out.
    """
    path = spanning_path(points, voxel)
    if flat and len(path) > 3:
        from scipy.ndimage import uniform_filter1d

        path = uniform_filter1d(path, 3, axis=0, mode="nearest")
    return _along(points, path)


def tracked_s(points: FloatArray, nodes: FloatArray) -> FloatArray:
    return _along(points, nodes)


END_FIT_BINS = 7  # a rope's end is a quadratic through this many bin medians ...
END_KEEP = 3  # ... and replaces the smoothed line over this many


def centreline(
    points: FloatArray,
    s: FloatArray,
    bin_m: float,
    smooth: int,
    flat: bool,
    spacing: float,
    rim_m: float = 0.0,
) -> FloatArray:
    """Per-bin medians along ``s``, smoothed over ``smooth`` bins (a cubic Savitzky-Golay
    filter: the sensor's jitter would otherwise add length), with ends that run out to the
    outermost points (B, 3).

    A rope's ends are a quadratic fitted to all the points of its last ``END_FIT_BINS`` bins
    (the smoothing alone would hook there with the noise of a few medians), run out ``rim_m``
    beyond the outermost point: the sensor loses the rim of an end, where the depth jumps. A
    ``flat`` strip (a cloth's hem) keeps its creases sharp and its ends square, a quarter of the
    points' ``spacing`` (m, the cleanup voxel) beyond the outermost points.
    """
    from scipy.signal import savgol_filter

    edges = np.arange(s.min(), s.max() + bin_m, bin_m)
    idx = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, len(edges) - 1)
    full = [b for b in np.unique(idx) if np.sum(idx == b) >= 2]
    if len(full) < 2:
        return points[np.argsort(s)][[0, -1]]
    line = np.array([np.median(points[idx == b], axis=0) for b in full])
    line_s = np.array([np.median(s[idx == b]) for b in full])
    window = min(smooth, len(line) - (1 - len(line) % 2))
    if window >= 5:
        line = savgol_filter(line, window, 3, axis=0, mode="interp")
    if flat:
        head, tail = points[idx <= idx.min() + 1], points[idx >= idx.max() - 1]
        line = sharpen_creases(line, smooth // 2 + 1, bin_m)
        if len(line) > END_BINS + 2:
            line = square_end(line[::-1], tail, bin_m, spacing)[::-1]
            return square_end(line, head, bin_m, spacing)
    return _fitted_ends(line, line_s, points, s, bin_m, rim_m)


def _fitted_ends(
    line: FloatArray, line_s: FloatArray, points: FloatArray, s: FloatArray, bin_m: float,
    rim_m: float,
) -> FloatArray:  # fmt: skip
    """The smoothed line (B, 3) at arc lengths ``line_s`` with quadratic ends, each run out to
    the outermost of its last points and ``rim_m`` beyond."""
    idx = np.clip(np.floor((s - s.min()) / bin_m).astype(np.int64), 0, None)
    ends = []
    for sign in (1.0, -1.0):
        order = np.argsort(line_s * sign)
        tip = int(order[-1])
        if len(line) > END_FIT_BINS + 2:
            last, keep = order[-END_FIT_BINS:], order[-END_KEEP:]
            centre = float(line_s[last].mean())
            coeffs = np.polynomial.polynomial.polyfit(line_s[last] - centre, line[last], 2)
            line[keep] = np.polynomial.polynomial.polyval(line_s[keep] - centre, coeffs).T
            slope = np.polynomial.polynomial.polyder(coeffs)
            t = np.polynomial.polynomial.polyval(line_s[tip] - centre, slope).T * sign
        else:
            t = line[tip] - line[int(order[-2])]
        t = t / max(float(np.linalg.norm(t)), 1e-12)
        near = points[idx >= idx.max() - 1] if sign > 0 else points[idx <= 1]
        reach = max(float(np.max((near - line[tip]) @ t)), 0.0) + rim_m
        ends.append(line[tip] + reach * t)
    return np.vstack([ends[1], line, ends[0]])


def offset_to_axis(
    line: FloatArray, viewpoints: FloatArray, seen_by: FloatArray, offset: float
) -> FloatArray:
    """Move a seen-surface centreline (B, 3) by ``offset`` away from the cameras.

    ``viewpoints`` (C, 3) are the cameras' positions and ``seen_by`` (B, C) the share of each
    line point's surface each camera saw (rows sum to 1): the surface seen from several
    directions lies nearer the axis along their mean.
    """
    if offset == 0.0:
        return line
    t = np.gradient(line, axis=0)
    t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
    shift = np.zeros_like(line)
    for camera, share in zip(viewpoints, seen_by.T, strict=True):
        v = camera - line
        v -= np.sum(v * t, axis=1, keepdims=True) * t
        v /= np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)
        shift += share[:, None] * v
    out: FloatArray = line - offset * shift
    return out


def boundary(points: FloatArray, side: str, bin_m: float) -> BoolArray:
    """Which points (K,) lie on one side of a flat region's outline: far = +x, near = -x,
    left = +y, right = -y."""
    axis, sign = {"far": (0, 1.0), "near": (0, -1.0), "left": (1, 1.0), "right": (1, -1.0)}[side]
    across = points[:, 1 - axis]
    key = np.floor(across / bin_m).astype(np.int64)
    reach = sign * points[:, axis]
    keep = np.zeros(len(points), dtype=bool)
    for k in np.unique(key):
        sel = key == k
        keep |= sel & (reach >= reach[sel].max() - 0.5 * bin_m)
    return keep


def _tangents(line: FloatArray) -> FloatArray:
    t = np.gradient(line, axis=0)
    out: FloatArray = t / np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
    return out


class Walk(NamedTuple):
    path: FloatArray  # (L, 3) voxel means in walking order
    coverage: float  # fraction of the voxels the walk passed


class _Grid(NamedTuple):
    """The voxel means a walk goes through."""

    coarse: FloatArray  # (V, 3) voxel means
    flat: FloatArray  # (V, 3) the same times ``keep``
    keep: FloatArray  # (3,) 1 for the axes headings use; z is 0 when planar
    tree: Any  # scipy cKDTree of ``coarse``
    voxel: float


def walk(
    points: FloatArray, voxel: float, guide: FloatArray | None, planar: bool = True
) -> Walk | None:
    """Trace the curve through the points' voxel means step by step, going on straight ahead.

    A rope crossing itself is crossed straight, so each step takes an unvisited voxel within
    about 70 degrees of the last step, preferring near, straight and - with ``guide`` (tracked
    nodes, (n, 3)) - in the guide's direction at the walk's place along it, which only moves
    forward: that is what keeps the order through crossings. When a strand disappears under
    another the walk jumps ahead. The walk starts at the end nearest guide node 0 (or an end of
    the spanning path). Returns the path (L, 3), or None when it leaves more than 15 % of the
    voxels unvisited.
    """
    from scipy.spatial import cKDTree

    coarse = voxel_means(points, voxel)
    if len(coarse) < 3:
        return None
    keep = np.array([1.0, 1.0, 0.0 if planar else 1.0])  # planar: the voxels' z has layers
    grid = _Grid(coarse, coarse * keep, keep, cKDTree(coarse), voxel)
    start, heading = _walk_start(grid, points, guide)
    visited = np.zeros(len(coarse), dtype=bool)
    path = [coarse[start]]
    visited[grid.tree.query_ball_point(coarse[start], 0.8 * voxel)] = True
    at = 0  # index along the guide
    while True:
        p = path[-1]
        wanted, at = _guided_heading(guide, at, p, heading, keep)
        chosen = _next_voxel(grid, visited, p, heading, wanted)
        if chosen is None:
            break
        step = grid.flat[chosen] - p * keep
        heading = step / max(float(np.linalg.norm(step)), 1e-12)
        path.append(coarse[chosen])
        visited[grid.tree.query_ball_point(coarse[chosen], 0.8 * voxel)] = True
    if np.mean(visited) < 0.85 or len(path) < 3:
        return None
    return Walk(np.array(path), float(np.mean(visited)))


def _walk_start(
    grid: _Grid, points: FloatArray, guide: FloatArray | None
) -> tuple[int, FloatArray]:
    """The voxel a walk starts at and its first heading (3,), unit, times ``grid.keep``."""
    if guide is not None:
        start = int(grid.tree.query(guide[0])[1])
        heading = guide[min(3, len(guide) - 1)] - guide[0]
    else:
        ends = spanning_path(points, grid.voxel)
        start = int(grid.tree.query(ends[0])[1])
        heading = ends[min(2, len(ends) - 1)] - ends[0]
    heading = heading * grid.keep
    return start, heading / max(float(np.linalg.norm(heading)), 1e-12)


def _guided_heading(
    guide: FloatArray | None, at: int, p: FloatArray, heading: FloatArray, keep: FloatArray
) -> tuple[FloatArray, int]:
    """The guide's direction near ``p`` and the walk's new index along the guide."""
    if guide is None or at >= len(guide) - 3:
        return heading, at
    window = slice(at, min(at + 4, len(guide)))
    at += int(np.argmin(np.linalg.norm(guide[window] - p, axis=1)))
    ahead = guide[min(at + 3, len(guide) - 1)] - guide[max(at - 3, 0)]
    ahead = ahead * keep
    return ahead / max(float(np.linalg.norm(ahead)), 1e-12), at


def _next_voxel(
    grid: _Grid, visited: BoolArray, p: FloatArray, heading: FloatArray, wanted: FloatArray
) -> int | None:
    """The unvisited voxel to step to from ``p``: near, straight on and as wanted; or None."""
    for radius in (2.0 * grid.voxel, 3.5 * grid.voxel):
        near = [i for i in grid.tree.query_ball_point(p, radius) if not visited[i]]
        if not near:
            continue
        d = grid.flat[near] - p * grid.keep
        dist = np.maximum(np.linalg.norm(d, axis=1), 1e-12)
        straight = (d @ heading) / dist
        guided = (d @ wanted) / dist
        score = dist / radius + (1.0 - straight) + 0.5 * (1.0 - guided)
        score[straight <= 0.35] = np.inf
        if np.isfinite(score).any():
            return int(near[int(np.argmin(score))])
    return None


def walked_s(points: FloatArray, path: FloatArray) -> FloatArray:
    return _along(points, path)
