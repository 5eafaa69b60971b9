"""One state's ordered nodes from its frame's images (pure: no I/O).

The object's points are cleaned (open3d), ordered end to end by one frame's spanning path,
reduced to a smoothed centreline, moved from the seen surface to the axis, resampled and
directed. A state whose single-frame length differs from the previous state's crossed itself:
it is ordered with the nodes tracked up to it instead (:mod:`tsreg_cli.extract.crossing`); a
cloth's hem seen shorter may also be folded onto itself (:mod:`tsreg_cli.extract.fold`).
"""

from collections.abc import Sequence
from functools import partial
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import ExtractError
from tsreg_cli.extract.cloud import clean
from tsreg_cli.extract.crossing import order_crossing
from tsreg_cli.extract.curve import (
    centreline,
    offset_to_axis,
    single_frame_s,
    tracked_s,
    walked_s,
)
from tsreg_cli.extract.fold import folded_nodes
from tsreg_cli.extract.links import crossing_path
from tsreg_cli.extract.points import Cloud, Seeing, fused, object_points, outlined
from tsreg_cli.extract.source import Images
from tsreg_cli.models.extract_config import Cleanup, Curve
from tsreg_cli.polyline import arc_length, resample

RIM_PIXELS = 1.0  # the sensor loses about a pixel's width of an end, where the depth jumps
SAME_LENGTH = 0.03  # relative: a state this close to the previous length was ordered right


class Previous(NamedTuple):
    """What the states before this one tell about it."""

    nodes: FloatArray  # (n, 3) the previous state's nodes, metres
    tracked: FloatArray | None = None  # (n, 3) nodes tracked from it up to this frame, if on
    length: float = 0.0  # m, the object's length: the median of the states' so far (0: the
    # previous state's)


def state_nodes(
    views: Sequence[Images],
    seeing: Seeing,
    *,
    min_points: int,
    cleanup: Cleanup,
    curve: Curve,
    flat: bool,
    previous: Previous | None,
    label: str,
) -> FloatArray:
    """The state's ``curve.nodes`` nodes (n, 3), world, metres, node 0 first.

    ``views`` are the state's frame from each camera; their points are fused. ``flat``: the
    object is a cloth's hem or outline, which folds in creases. ``previous`` is None for the
    first state. ``label`` names the state in errors (fewer than ``min_points`` object points
    in the region).
    """
    cloud = _state_points(views, seeing, min_points, cleanup, label)
    points = cloud.points
    fit = partial(_fit, cloud, curve=curve, flat=flat, spacing=cleanup.voxel_m,
                  rim=RIM_PIXELS * _pixel_m(cloud, views))  # fmt: skip
    # A rope that crosses itself (seen as strands crossing or lying on each other) is ordered
    # through its crossings; one frame's spanning path would take a short cut there.
    linked = None if flat else crossing_path(points, curve.link_voxel_m)
    if linked is None:
        nodes = fit(single_frame_s(points, curve.link_voxel_m, flat))
    else:
        nodes = fit(walked_s(points, linked))
    if previous is None:
        return toward_reference(nodes, curve.reference_point)
    if previous.tracked is not None:
        # With the nodes tracked up to this state, the ordering is checked: a crossing the
        # geometry missed changes the length. The tracked order then guides walks through the
        # frame, and they compete with the one-frame ordering.
        length = previous.length or arc_length(previous.nodes)
        if linked is not None or abs(arc_length(nodes) - length) > SAME_LENGTH * length:
            # A cloth's hem seen shorter than it is may be folded onto itself.
            blur = curve.bin_m * curve.smooth_bins / 2
            folded = folded_nodes(nodes, length, previous.tracked, blur) if flat else None
            nodes = order_crossing(points, previous.tracked, length, curve.link_voxel_m, fit,
                                   linked, () if folded is None else (folded,))  # fmt: skip
    return orient(nodes, previous.nodes, curve)


def _state_points(
    views: Sequence[Images], seeing: Seeing, min_points: int, cleanup: Cleanup, label: str
) -> Cloud:
    found = [object_points(images, seeing) for images in views]
    count = sum(len(f.points) for f in found)
    if count < min_points:
        c, r = seeing.colour, seeing.region
        raise ExtractError(
            f"{label}: {count} object points in the region "
            f"({sum(f.pixels for f in found)} pixels by colour), need {min_points}; thresholds "
            f"hue {c.hue_deg[0]:g}-{c.hue_deg[1]:g} deg, saturation >= {c.saturation_min:g}, "
            f"value {c.value_min:g}-{c.value_max:g}, region x {r.x}, y {r.y}, z {r.z}"
        )
    cleaned = [clean(f.points, cleanup) if len(f.points) else f.points for f in found]
    return outlined(fused(cleaned, views), seeing)


def _seen_by(cloud: Cloud, line: FloatArray) -> FloatArray:
    """(B, C) the share of each camera among the points nearest each line point (B, 3)."""
    cameras = len(cloud.viewpoints)
    if cameras == 1:
        return np.ones((len(line), 1))
    from scipy.spatial import cKDTree

    _, nearest = cKDTree(line).query(cloud.points)
    counts = np.zeros((len(line), cameras))
    np.add.at(counts, (nearest, cloud.camera), 1.0)
    overall = np.bincount(cloud.camera, minlength=cameras) / len(cloud.camera)
    counts[counts.sum(axis=1) == 0] = overall
    out: FloatArray = counts / counts.sum(axis=1, keepdims=True)
    return out


def _pixel_m(cloud: Cloud, views: Sequence[Images]) -> float:
    """The width (m) of a pixel on the object, for the camera that sees it finest."""
    widths = []
    for k, images in enumerate(views):
        mine = cloud.points[cloud.camera == k]
        if len(mine):
            axis = images.world_from_camera[:3, 2]
            depth = float(np.median((mine - images.world_from_camera[:3, 3]) @ axis))
            widths.append(depth / images.camera.fx)
    return min(widths)


def _fit(
    cloud: Cloud, s: FloatArray, *, curve: Curve, flat: bool, spacing: float, rim: float
) -> FloatArray:
    """Nodes (n, 3) of the points ordered by arc-length coordinates ``s`` (K,)."""
    line = centreline(cloud.points, s, curve.bin_m, curve.smooth_bins, flat, spacing, rim)
    if flat:
        # A strip wider than the bins zigzags along the spanning path: the arc lengths along
        # the first centreline, which does not, give the bins their points again.
        s = tracked_s(cloud.points, line)
        line = centreline(cloud.points, s, curve.bin_m, curve.smooth_bins, flat, spacing, rim)
    line = offset_to_axis(line, cloud.viewpoints, _seen_by(cloud, line), curve.surface_offset_m)
    return resample(line, curve.nodes)


def orient(nodes: FloatArray, previous: FloatArray, curve: Curve) -> FloatArray:
    """Nodes (n, 3) run as the previous state's (``direction: previous``) or from the end
    nearest the reference point (``direction: reference``).
    """
    if curve.direction != "previous":
        return toward_reference(nodes, curve.reference_point)
    same = np.linalg.norm(nodes[0] - previous[0]) + np.linalg.norm(nodes[-1] - previous[-1])
    flip = np.linalg.norm(nodes[-1] - previous[0]) + np.linalg.norm(nodes[0] - previous[-1])
    return nodes if same <= flip else nodes[::-1].copy()


def toward_reference(nodes: FloatArray, reference_xy: tuple[float, float]) -> FloatArray:
    """Nodes (n, 3) from the end nearest the reference point (world x, y)."""
    ref = np.asarray(reference_xy)
    if np.linalg.norm(nodes[-1, :2] - ref) < np.linalg.norm(nodes[0, :2] - ref):
        return nodes[::-1].copy()
    return nodes
