"""A flat edge folded onto itself: the seen strip and the layer hidden under its top.

From above, a hem laid back over itself is one strip shorter than the hem: the top layer hides
the bottom one where they overlap, and the two differ in height by a cloth thickness, close to
the depth noise, so the points alone do not tell where the top layer ends. The hem keeps its
length, which does: the overlap is the length the strip lacks. The folded curve runs along the
top layer from its free end to the fold, turns, and runs back under it along the bottom layer,
then on along the strip. The bottom layer lies at the height the strip has beside the overlap
(on the table, like the rest of the cloth), the top layer at the height the strip has over it
(one thickness up, measured, not assumed); each is taken as flat where they overlap, so the
strip's smoothing across the step does not tilt them. Either end of the strip may be the fold;
the nodes tracked up to the state tell which.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.polyline import arc_length, cumulative_length, resample

DENSE = 8  # the seen strip is cut at the overlap on a polyline this many times the nodes


class Folded(NamedTuple):
    nodes: FloatArray  # (n, 3) world, metres: the free end of the top layer first
    overlap: float  # m of the strip the top layer covers
    step: float  # m, the top layer's height above the hidden bottom one


def fold_over(strip: FloatArray, length: float, blur: float) -> Folded | None:
    """The edge of ``length`` m whose seen ``strip`` (n, 3, metres, ordered end to end) ends
    in a fold at its last node; None when the strip is not shorter than the edge by more than
    a node spacing nor longer than half of it (a fold then would hide more than it shows).

    The strip's smoothing spreads the top layer's step over ``blur`` m either side of its free
    end; there, as along the overlap, the layers lie at their own heights.
    """
    seen = arc_length(strip)
    count = len(strip)
    if not length - seen > length / (count - 1) or seen < length / 2:
        return None
    dense = resample(strip, DENSE * count)
    s = cumulative_length(dense)
    overlap = length - seen  # the turn at the fold, within a thickness, is neglected
    at = seen - overlap
    beside = (s > at - overlap) & (s < at)
    bottom_z = _height(dense[beside & (s < at - blur)], dense[beside])
    top_z = _height(dense[s > at + blur], dense[s > at])
    top = _cut(dense, s, at)
    top.before[s[: len(top.before)] > at - blur, 2] = bottom_z
    top.after[:, 2] = top_z
    hidden = top.after[::-1].copy()
    hidden[:, 2] = bottom_z
    curve = np.vstack([top.after, hidden, top.before[::-1]])
    return Folded(resample(curve, count), overlap, max(top_z - bottom_z, 0.0))


class _Cut(NamedTuple):
    before: FloatArray  # (A, 3) the strip up to the cut, the cut point last
    after: FloatArray  # (B, 3) the strip from the cut point on


def _cut(dense: FloatArray, s: FloatArray, at: float) -> _Cut:
    k = int(np.clip(np.searchsorted(s, at), 1, len(s) - 1))
    w = (at - s[k - 1]) / max(s[k] - s[k - 1], 1e-12)
    point = (1.0 - w) * dense[k - 1] + w * dense[k]
    return _Cut(np.vstack([dense[:k], point]), np.vstack([point, dense[k:]]))


def _height(points: FloatArray, wider: FloatArray) -> float:
    """The mean height (m) of the points (K, 3), or of the ``wider`` ones when there are none
    (a short overlap within the blur)."""
    chosen = points if len(points) else wider
    return float(np.mean(chosen[:, 2]))


def folded_nodes(
    strip: FloatArray, length: float, tracked: FloatArray, blur: float
) -> FloatArray | None:
    """The folded edge's nodes (n, 3) nearest the tracked ones (n, 3): the fold at either end
    of the strip, the nodes run either way; None when the strip is no fold of the edge."""
    found = (fold_over(strip, length, blur), fold_over(strip[::-1], length, blur))
    options = [f.nodes for f in found if f is not None]
    if not options:
        return None
    options += [o[::-1] for o in options]
    return min(options, key=lambda o: float(np.mean(np.linalg.norm(o - tracked, axis=1))))
