"""Ordering a state in which the rope crosses itself, with the nodes tracked up to it.

Walks on a few voxel grids (heading in the table plane or in 3-D) and the plain tracked order
compete. The rope keeps its length and a right walk passes all of its points, so the candidate
nearest the previous length, with the most coverage, wins.
"""

import itertools
from collections.abc import Callable, Sequence

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.extract.curve import tracked_s, walk, walked_s
from tsreg_cli.polyline import arc_length, resample

WALK_GRIDS = (
    0.7,
    0.75,
    0.8,
    0.85,
    0.9,
    0.95,
    1.0,
    1.05,
    1.1,
    1.2,
    1.3,
)  # voxel sizes of the walks, times the link voxel
TRACKED_COVERAGE = 0.8  # the tracked order alone counts as a walk that missed a fifth
COVERAGE_WEIGHT = 0.1  # relative length error worth one unvisited fraction of the voxels
STRAY_WEIGHT = 0.2  # ... worth the fraction of the points the fitted curve passes far from
STRAY_M = 0.008  # a point this far from the fitted curve is one it does not explain


def order_crossing(
    points: FloatArray,
    tracked: FloatArray,
    previous_length: float,
    voxel: float,
    fit: Callable[[FloatArray], FloatArray],
    linked: FloatArray | None,
    shapes: Sequence[FloatArray] = (),
) -> FloatArray:
    """The nodes of the best ordering; ``fit`` turns arc-length coordinates (K,) into nodes.
    ``linked`` is the path the one-frame ordering through crossings found, if any; ``shapes``
    are nodes (n, 3) found otherwise (a folded edge), scored with the walks."""
    scored = [(fit(tracked_s(points, tracked)), TRACKED_COVERAGE)]
    scored += [(s, coverage(points, resample(s, 8 * len(s)), voxel)) for s in shapes]
    if linked is not None:
        scored.append((fit(walked_s(points, linked)), coverage(points, linked, voxel)))
    for scale, planar in itertools.product(WALK_GRIDS, (True, False)):
        found = walk(points, scale * voxel, tracked, planar)
        if found is not None:
            scored.append((fit(walked_s(points, found.path)), found.coverage))

    def cost(candidate: tuple[FloatArray, float]) -> float:
        nodes, coverage = candidate
        length = abs(arc_length(nodes) / previous_length - 1.0)
        return length + COVERAGE_WEIGHT * (1.0 - coverage) + STRAY_WEIGHT * strays(points, nodes)

    return min(scored, key=cost)[0]


def strays(points: FloatArray, nodes: FloatArray) -> float:
    """The fraction of the points (K, 3) farther than ``STRAY_M`` from the curve through the
    nodes (n, 3): a wrong order cuts corners and leaves strands unexplained."""
    from scipy.spatial import cKDTree

    gap, _ = cKDTree(resample(nodes, 8 * len(nodes))).query(points)
    return float(np.mean(gap > STRAY_M))


def coverage(points: FloatArray, path: FloatArray, voxel: float) -> float:
    """The fraction of the points' voxel means (``voxel`` m) that a path (L, 3) passes within
    0.8 voxel of, as a walk counts what it visited."""
    from scipy.spatial import cKDTree

    from tsreg_cli.extract.cloud import voxel_means

    gap, _ = cKDTree(path).query(voxel_means(points, voxel))
    return float(np.mean(gap < 0.8 * voxel))
