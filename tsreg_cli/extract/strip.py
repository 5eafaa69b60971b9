"""A flat strip as the edge (a cloth's hem): its folds are creases, its ends are cut square.

The hem is wider than the arc-length bins, so the bins at a fold or at an end slice it at a
slant: smoothing rounds a crease off (a fold of about 110 degrees loses 2-3 % of a short edge)
and the last medians hook sideways. Both are mended from the straight parts next to them.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray

CREASE_TURN_DEG = 45.0  # the straight parts either side of a crease turn at least this much
ARM_BINS = 5  # centreline points that must lie straight on each side of a crease
STRAIGHT = 0.2  # ... within this fraction of a bin
ROUNDING = 1.2  # bins: the smoothing pulls a crease in by less (about 8 mm); a bend, by more
END_BINS = 3  # centreline points the straight end is fitted to, after the last one


class Arm(NamedTuple):
    """A straight-line fit: centroid (3,), unit direction (3,) from first to last, and the
    largest distance (m) of a fitted point from the line."""

    centre: FloatArray
    direction: FloatArray
    deviation: float


def fit_arm(line: FloatArray) -> Arm:
    """The straight line through a short polyline (K, 3), K >= 2."""
    centre = line.mean(axis=0)
    rel = line - centre
    direction = np.linalg.svd(rel)[2][0]
    if (line[-1] - line[0]) @ direction < 0:
        direction = -direction
    off = rel - np.outer(rel @ direction, direction)
    return Arm(centre, direction, float(np.max(np.linalg.norm(off, axis=1))))


def meeting_point(a: Arm, b: Arm) -> FloatArray:
    """Midpoint (3,) of the closest points of two non-parallel lines."""
    w, c = a.centre - b.centre, float(a.direction @ b.direction)
    denom = max(1.0 - c * c, 1e-12)
    ta = (c * (b.direction @ w) - a.direction @ w) / denom
    tb = (b.direction @ w - c * (a.direction @ w)) / denom
    out: FloatArray = 0.5 * (a.centre + ta * a.direction + b.centre + tb * b.direction)
    return out


def sharpen_creases(line: FloatArray, gap: int, bin_m: float) -> FloatArray:
    """A smoothed centreline (B, 3) with each rounded crease replaced by its corner.

    A crease: ``ARM_BINS`` points straight on both sides of a point, ``gap`` points away from it
    (the smoothing's reach), turning by at least ``CREASE_TURN_DEG``, and the line passing within
    ``ROUNDING`` bins of where the arms' lines meet (a circular bend this sharp passes farther
    off). The points between the two arms give way to that meeting point.
    """
    found: list[tuple[float, int, FloatArray]] = []
    for i in range(ARM_BINS + gap, len(line) - ARM_BINS - gap):
        a = fit_arm(line[i - gap - ARM_BINS : i - gap + 1])
        b = fit_arm(line[i + gap : i + gap + ARM_BINS + 1])
        turn = np.degrees(np.arccos(np.clip(a.direction @ b.direction, -1.0, 1.0)))
        if max(a.deviation, b.deviation) > STRAIGHT * bin_m or turn < CREASE_TURN_DEG:
            continue
        corner = meeting_point(a, b)
        found.append((float(np.linalg.norm(line[i] - corner)), i, corner))
    if not found:
        return line
    pulled, i, corner = min(found, key=lambda f: f[0])
    if pulled > ROUNDING * bin_m:
        return line  # straight parts that far from their meeting point: a bend, not a crease
    before = sharpen_creases(line[: i - gap + 1], gap, bin_m)
    after = sharpen_creases(line[i + gap :], gap, bin_m)
    return np.vstack([before, corner, after])


def square_end(line: FloatArray, points: FloatArray, radius: float, spacing: float) -> FloatArray:
    """The centreline (B, 3) with its first point replaced by a straight end.

    The end continues the line fitted to the ``END_BINS`` points after the first, out to the
    outermost of the end's ``points`` (K, 3) within ``radius`` of that line and a quarter of
    their ``spacing`` (m, the voxel they are means of) beyond: the outermost voxel's mean lies
    half its filled part inside the cut end, a quarter voxel on average.
    Centreline points beyond the end (a hook) are dropped.
    """
    arm = fit_arm(line[1 : 1 + END_BINS][::-1])
    rel = points - arm.centre
    along = rel @ arm.direction
    lateral = np.linalg.norm(rel - np.outer(along, arm.direction), axis=1)
    inner = float((line[1] - arm.centre) @ arm.direction)
    near = (lateral < radius) & (along > inner - radius)
    reach = float(np.max(along[near])) + 0.25 * spacing if near.any() else inner
    rest = line[1:]
    rest = rest[(rest - arm.centre) @ arm.direction < reach]
    return np.vstack([arm.centre + reach * arm.direction, rest])
