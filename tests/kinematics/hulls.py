"""The description's collision hulls (test fixture) and an exact distance between convex hulls.

data/lrmate200id7l_hulls.npz holds, per link of the ROS-Industrial LR Mate 200iD/7L description
(base_link, link_1 .. link_6), the vertices of the convex hull of its collision mesh in the link
frame, metres, float32 as in the STL (tools/derive_envelopes.py writes it; source and licence in
data/NOTICE.md).

:func:`hull_distance` is the Gilbert-Johnson-Keerthi distance of two convex hulls given by their
points: the point of the Minkowski difference A - B nearest the origin, found on a simplex of at
most four of its support points. It returns a bracket: ``upper`` is the length of that point
(a pair of hull points this far apart exists), ``lower`` the separation of the hulls along its
direction (every pair is at least this far apart); the true distance lies between.
"""

from itertools import combinations
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tests.kinematics.chain import chain_frames
from tsreg_cli.arrays import FloatArray

FIXTURE = Path(__file__).parent / "data" / "lrmate200id7l_hulls.npz"
LINKS = ("base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6")


def link_hulls() -> list[FloatArray]:
    """The (n_k, 3) hull vertices of each of the seven links, link frames, metres."""
    with np.load(FIXTURE) as data:
        return [np.asarray(data[name], dtype=np.float64) for name in LINKS]


def hulls_at(hulls: list[FloatArray], joints: FloatArray, base: FloatArray) -> list[FloatArray]:
    """The hulls moved to the (6,) ``joints`` (degrees, description convention) of an arm whose
    base plate is the (4, 4) ``base`` pose, by the tabulated chain (tests/kinematics/chain.py)."""
    frames = [base, *(base @ f for f in chain_frames(joints))]
    return [h @ f[:3, :3].T + f[:3, 3] for h, f in zip(hulls, frames, strict=True)]


class Bracket(NamedTuple):
    """lower <= distance between the hulls <= upper, metres (lower < 0: they may overlap)."""

    lower: float
    upper: float


def _nearest_on_simplex(points: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(k <= 4, 3) points -> the point of their hull nearest the origin and the (j, 3) points of
    the face it lies on (every face tried: solve for the affine nearest point, keep the ones with
    non-negative weights)."""
    best: tuple[float, FloatArray, FloatArray] | None = None
    for size in range(1, len(points) + 1):
        for chosen in combinations(range(len(points)), size):
            p = points[list(chosen)]
            system = np.zeros((size + 1, size + 1))
            system[:size, :size] = p @ p.T
            system[:size, size] = system[size, :size] = 1.0
            rhs = np.zeros(size + 1)
            rhs[size] = 1.0
            weights = np.linalg.lstsq(system, rhs, rcond=None)[0][:size]
            if np.any(weights < -1e-12):
                continue
            weights = np.clip(weights, 0.0, None)
            weights /= weights.sum()
            nearest = weights @ p
            norm = float(nearest @ nearest)
            if best is None or norm < best[0] - 1e-18:
                best = (norm, nearest, p[weights > 1e-12])
    assert best is not None
    return best[1], best[2]


def hull_distance(a: FloatArray, b: FloatArray, tol: float = 1e-10) -> Bracket:
    """(n, 3) and (p, 3) points -> the bracket of the distance between their convex hulls."""
    v = a[0] - b[0]
    simplex = v[None, :]
    lower = -np.inf
    for _ in range(200):
        norm = float(np.linalg.norm(v))
        if norm < 1e-12:
            return Bracket(min(lower, 0.0), norm)
        w = a[np.argmin(a @ v)] - b[np.argmax(b @ v)]  # support of A - B towards -v
        lower = max(lower, float(v @ w) / norm)
        if norm - lower <= tol:
            break
        v, simplex = _nearest_on_simplex(np.vstack([simplex, w]))
    return Bracket(lower, float(np.linalg.norm(v)))
