"""The tangent representation in three dimensions: a yaw and a pitch per node, and back.

Node ``i < n-1`` carries the direction of segment ``(i, i+1)`` as a yaw (from +x in the table
plane, unwrapped, as in :mod:`~tsreg_cli.tangent.curve`) and a pitch (above the table plane,
-pi/2 ... pi/2); the last node repeats the last segment's. Integrating
``l_i * (cos p cos y, cos p sin y, sin p)`` with the 3-D segment lengths ``l_i`` from an anchor
node gives the curve back exactly, heights included, and a curve integrated from any yaws and
pitches has exactly the length of the segment lengths it is given: a lifted, draped or folded
object keeps its length and its height profile.

A flat object has every pitch 0 and the same yaws as the planar representation.
:func:`needs_height` says when a state is not flat in the sense that matters: it lies in layers
(a stretch of it over another part of it) or leaves the table by more than a rope's handful.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import BoolArray, FloatArray
from tsreg_cli.errors import TangentError
from tsreg_cli.polyline import segment_lengths
from tsreg_cli.tangent.curve import MIN_SEGMENT, check_nodes

OFF_TABLE = 0.02
"""Metres: a state whose nodes span more height than this has left the table plane (a rope's
knot crossing lifts it ~1 cm, one diameter; a lifted end or a rope over a box far more)."""

LAYER_GAP = 0.001
"""Metres a node must lie above another to lie over it (a cloth layer is ~3 mm thick)."""

LAYER_ANGLE_DEG = 30.0
"""Degrees within which a part of the object runs along the part under it to be a layer on it."""

LAYER_LENGTH = 0.06
"""Metres of an object lying over another part of itself that make it layered: a fold in half
lays half the edge on the other half (14 cm and more on the shipped cloths), while a tightened
overhand knot runs its end along the loop for 3-5 cm (the shipped knot's last states), which is
still a knot of crossings on the table and stays planar."""


class SpatialCurve(NamedTuple):
    yaw: FloatArray  # (n,) radians, unwrapped
    pitch: FloatArray  # (n,) radians, -pi/2 ... pi/2
    segment_lengths: FloatArray  # (n-1,) 3-D length of each segment, metres


def _nearest_defined(values: FloatArray, defined: BoolArray) -> FloatArray:
    """``values`` with each undefined entry replaced by the nearest (in index) defined one."""
    if np.all(defined):
        return values
    known = np.flatnonzero(defined)
    index = np.arange(values.size)
    nearest = known[np.abs(index[:, None] - known[None, :]).argmin(axis=1)]
    out: FloatArray = values[nearest]
    return out


def to_spatial(nodes: FloatArray) -> SpatialCurve:
    """Yaws, pitches and 3-D segment lengths of ``nodes`` : (n, 3) float, metres.

    A vertical segment has no yaw (it takes the nearest defined one: it adds nothing
    horizontally); a segment of no length has no direction (it takes the nearest defined yaw and
    pitch: it adds nothing at all).
    """
    arr = check_nodes(nodes)
    d = np.diff(arr, axis=0)  # (n-1, 3)
    horizontal = np.hypot(d[:, 0], d[:, 1])
    lengths = np.linalg.norm(d, axis=1)
    has_length = lengths >= MIN_SEGMENT
    has_yaw = horizontal >= MIN_SEGMENT
    raw_yaw = np.arctan2(d[:, 1], d[:, 0])
    yaw = (
        np.unwrap(_nearest_defined(raw_yaw, has_yaw)) if np.any(has_yaw) else np.zeros_like(raw_yaw)
    )
    pitch = _nearest_defined(np.arctan2(d[:, 2], horizontal), has_length)
    return SpatialCurve(np.append(yaw, yaw[-1]), np.append(pitch, pitch[-1]), lengths)


def integrate_spatial(
    yaw: FloatArray,
    pitch: FloatArray,
    lengths: FloatArray,
    anchor: int,
    anchor_at: FloatArray,
) -> FloatArray:
    """Nodes (n, 3), metres, from yaws (n,) and pitches (n,) rad and segment lengths (n-1,) m.

    Node ``anchor`` is placed at ``anchor_at`` (3,) and the others follow by summing
    ``lengths[i] * (cos p cos y, cos p sin y, sin p)`` of node i's angles forwards and backwards.
    """
    n = yaw.shape[0]
    if pitch.shape != (n,) or lengths.shape != (n - 1,):
        raise TangentError(
            f"{n} yaws need {n} pitches and {n - 1} segment lengths, got {pitch.shape[0]} and "
            f"{lengths.shape[0]}"
        )
    if not 0 <= anchor < n:
        raise TangentError(f"anchor node {anchor} out of range for {n} nodes")
    y, p = yaw[:-1], pitch[:-1]
    steps = lengths[:, None] * np.column_stack(
        (np.cos(p) * np.cos(y), np.cos(p) * np.sin(y), np.sin(p))
    )
    xyz = np.vstack((np.zeros(3), np.cumsum(steps, axis=0)))
    out: FloatArray = xyz + (np.asarray(anchor_at, dtype=np.float64) - xyz[anchor])
    return out


def spatial_points(
    curve: SpatialCurve,
    fractions: FloatArray,
    span: int,
    index_scale: float,
    angle_scale: float,
    pitch_scale: float,
) -> FloatArray:
    """The (n, 3) point set CPD registers in three dimensions.

    x = fraction * (span - 1) * index_scale and y = degrees(yaw) * angle_scale as in the planar
    :func:`~tsreg_cli.tangent.curve.tangent_points`; z = degrees(pitch) * pitch_scale. With
    ``pitch_scale`` equal to ``angle_scale`` a degree of pitch weighs what a degree of yaw does:
    near the table plane a segment end moves equally far for either, so the point set's metric is
    the angle between directions.
    """
    if fractions.shape != curve.yaw.shape:
        raise TangentError(
            f"{curve.yaw.shape[0]} angles need as many arc-length fractions, got "
            f"{fractions.shape[0]}"
        )
    return np.column_stack(
        (
            fractions * (span - 1) * index_scale,
            np.degrees(curve.yaw) * angle_scale,
            np.degrees(curve.pitch) * pitch_scale,
        )
    )


def layered_length(nodes: FloatArray) -> float:
    """Metres of the object (n, 3) that lie over another part of it, as a layer does: the length
    of the segments whose start node has, in the table plane, a node nearer than one mean segment
    length that is at least 3 nodes away along the object, more than :data:`LAYER_GAP` lower and
    whose segment runs within :data:`LAYER_ANGLE_DEG` of parallel (a crossing runs across)."""
    arr = check_nodes(nodes)
    seg = segment_lengths(arr)
    reach = float(np.mean(seg))
    xy = arr[:, :2]
    d = np.diff(xy, axis=0)
    d = np.vstack((d, d[-1:]))  # (n, 2): node i's segment, the last node the last segment's
    unit = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), MIN_SEGMENT)
    parallel = np.abs(unit @ unit.T) > np.cos(np.radians(LAYER_ANGLE_DEG))
    close = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2) < reach
    index = np.arange(len(arr))
    apart = np.abs(index[:, None] - index[None, :]) >= 3
    lower = arr[:, 2][None, :] < arr[:, 2][:, None] - LAYER_GAP
    over = np.any(close & apart & lower & parallel, axis=1)[:-1]
    return float(np.sum(seg[over]))


def needs_height(nodes: FloatArray) -> bool:
    """Whether a state (n, 3) is not flat: layered over :data:`LAYER_LENGTH` or spanning more
    height than :data:`OFF_TABLE`."""
    arr = check_nodes(nodes)
    return bool(np.ptp(arr[:, 2]) > OFF_TABLE or layered_length(arr) > LAYER_LENGTH)
