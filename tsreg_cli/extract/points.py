"""The object's points in one frame: colour mask, back-projection into ``world``, region of
interest; for the frames between states also a coarse voxel grid (pure: no I/O). Several
cameras' points are fused into one :class:`Cloud` that remembers which camera saw each point.
"""

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray, IntArray
from tsreg_cli.errors import RecordingError
from tsreg_cli.extract.cloud import back_project, in_region, voxel_means
from tsreg_cli.extract.curve import boundary
from tsreg_cli.extract.segment import colour_mask
from tsreg_cli.extract.source import Images
from tsreg_cli.models.extract_config import ColourThresholds, ExtractConfig, Region


class Seeing(NamedTuple):
    """Which pixels are the object: the colour, region and depth-range parts of the config."""

    colour: ColourThresholds
    region: Region
    depth_range_m: tuple[float, float]
    outline: str | None = None  # cloth seen whole: keep its outline on this side (far = +x)
    bin_m: float = 0.01  # width of the outline's bins (``curve.bin_m``)

    @classmethod
    def of(cls, cfg: ExtractConfig) -> "Seeing":
        outline = cfg.edge if cfg.kind == "cloth_edge" and cfg.edge != "marked" else None
        return cls(cfg.colour, cfg.region, cfg.depth_range_m, outline, cfg.curve.bin_m)


class ObjectPoints(NamedTuple):
    points: FloatArray  # (K, 3) world, metres, inside the region
    pixels: int  # pixels of the object's colour, wherever they are


class Cloud(NamedTuple):
    """Points seen by one or more cameras."""

    points: FloatArray  # (K, 3) world, metres
    camera: IntArray  # (K,) index into ``viewpoints`` of the camera that saw each point
    viewpoints: FloatArray  # (C, 3) the cameras' positions, world, metres

    def subset(self, keep: IntArray | np.ndarray) -> "Cloud":
        return Cloud(self.points[keep], self.camera[keep], self.viewpoints)


def check_colour(images: Images, seeing: Seeing, where: str) -> None:
    """A grey (mono8) image can only be thresholded by value: say so if the config asks more."""
    if images.colour.ndim == 2 and seeing.colour.saturation_min > 0:
        raise RecordingError(
            f"{where}: the colour image is grey (mono8) and has no hue: set colour."
            "saturation_min: 0 and select the object by colour.value_min / value_max"
        )


def object_points(images: Images, seeing: Seeing) -> ObjectPoints:
    """The object's points in a frame (before any cleanup or outline)."""
    mask = colour_mask(images.colour, seeing.colour)
    pts = back_project(mask, images.depth, images.camera, images.world_from_camera,
                       seeing.depth_range_m, stride=images.stride)  # fmt: skip
    return ObjectPoints(in_region(pts, seeing.region), int(mask.sum()))


def fused(clouds: Sequence[FloatArray], views: Sequence[Images]) -> Cloud:
    """One cloud of each camera's points (K_c, 3), labelled with the camera."""
    camera = np.concatenate([np.full(len(c), k, dtype=np.int64) for k, c in enumerate(clouds)])
    viewpoints = np.array([v.world_from_camera[:3, 3] for v in views])
    return Cloud(np.vstack(list(clouds)), camera, viewpoints)


def outlined(cloud: Cloud, seeing: Seeing) -> Cloud:
    """The points on the outline's side, or all of them when there is no outline."""
    if not seeing.outline:
        return cloud
    return cloud.subset(boundary(cloud.points, seeing.outline, seeing.bin_m))


def tracking_points(images: Images, seeing: Seeing, voxel_m: float) -> FloatArray:
    """A frame between states as one mean point (K, 3) per ``voxel_m`` voxel, outlined."""
    points = voxel_means(object_points(images, seeing).points, voxel_m)
    if not seeing.outline:
        return points
    return points[boundary(points, seeing.outline, seeing.bin_m)]
