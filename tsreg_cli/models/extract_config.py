"""The `tsreg extract` configuration (YAML or JSON); defaults match the sample recordings.

Every field has a unit in its name or description and a bound: a value outside it is refused
when the file is read (one line naming the field), before any recording is opened.
``docs/extract-config.md`` is generated from these models (a test keeps it in step).
"""

from typing import Annotated, Literal

from pydantic import AfterValidator, Field, model_validator
from pydantic_core import PydanticCustomError

from tsreg_cli.models.base import TsregModel
from tsreg_cli.models.nodes import ObjectKind


def increasing(value: tuple[float, float]) -> tuple[float, float]:
    low, high = value
    if not low < high:
        raise PydanticCustomError(
            "reversed_range",
            f"({low:g}, {high:g}) is reversed or empty: give (low, high) with low < high",
        )
    return value


Range = Annotated[tuple[float, float], AfterValidator(increasing)]
"""(low, high) with low < high."""


class CameraTopics(TsregModel):
    """One RGB-D camera: its colour and depth images and their camera info."""

    colour: str = Field(
        "/camera/rgb/image_color",
        description="sensor_msgs/Image (rgb8, bgr8, rgba8, bgra8, mono8) or "
        "sensor_msgs/CompressedImage (JPEG or PNG)",
    )
    depth: str = Field(
        "/camera/depth_registered/image_raw",
        description="registered to the colour image: sensor_msgs/Image 16UC1 (mm) or 32FC1 (m), "
        "or sensor_msgs/CompressedImage 'compressedDepth' (PNG)",
    )
    camera_info: str = Field(
        "/camera/rgb/camera_info",
        description="sensor_msgs/CameraInfo of the colour camera (K or k, D or d)",
    )
    frame_id: str = Field(
        "",
        description="the camera's optical frame in tf; empty: the colour image's header.frame_id",
    )
    rectified: bool = Field(
        False,
        description="the images are rectified (image_rect*): use the camera info's projection P "
        "and ignore D; otherwise D is undone when back-projecting (all-zero D: nothing to undo)",
    )


class Topics(TsregModel):
    """Where the recording keeps each stream (message types in the README)."""

    cameras: list[CameraTopics] = Field(
        default_factory=lambda: [CameraTopics()],
        min_length=1,
        max_length=4,
        description="one entry per camera; their points are fused before ordering",
    )
    tf_static: str = Field("/tf_static", description="tf2_msgs/TFMessage, latched transforms")
    tf: str = Field(
        "/tf", description="tf2_msgs/TFMessage; the latest transform at or before a frame is used"
    )
    marker: str = Field("/operator/marker", description="std_msgs/String, the operator's keys")
    left_pose: str = Field("/left/tool_pose", description="geometry_msgs/PoseStamped in world")
    right_pose: str = Field("/right/tool_pose", description="geometry_msgs/PoseStamped in world")
    left_gripper: str = Field("/left/gripper_closed", description="std_msgs/Bool, true = closed")
    right_gripper: str = Field("/right/gripper_closed", description="std_msgs/Bool, true = closed")

    @model_validator(mode="after")
    def _distinct_images(self) -> "Topics":
        images = [t for c in self.cameras for t in (c.colour, c.depth)]
        twice = sorted({t for t in images if images.count(t) > 1})
        if twice:
            raise ValueError(f"cameras: topic(s) {twice} given more than once")
        return self


class ColourThresholds(TsregModel):
    """Object pixels in HSV: hue within [lo, hi] degrees (lo > hi wraps through 0).

    A mono8 colour image has no hue: set ``saturation_min: 0`` and select the object by its
    brightness, ``value_min`` to ``value_max``.
    """

    hue_deg: tuple[float, float] = Field(
        (340.0, 20.0),
        description="degrees, each in [0, 360]; lo > hi wraps through 0 (red: (340, 20))",
    )
    saturation_min: float = Field(0.5, ge=0.0, le=1.0, description="0-1, chroma / max(r, g, b)")
    value_min: float = Field(0.2, ge=0.0, le=1.0, description="0-1, max(r, g, b) / 255")
    value_max: float = Field(1.0, ge=0.0, le=1.0, description="0-1, max(r, g, b) / 255")

    @model_validator(mode="after")
    def _checked(self) -> "ColourThresholds":
        if not all(0.0 <= h <= 360.0 for h in self.hue_deg):
            raise ValueError(f"hue_deg {self.hue_deg}: each bound must lie in [0, 360] degrees")
        if self.value_min > self.value_max:
            raise ValueError(f"value_min {self.value_min:g} is above value_max {self.value_max:g}")
        return self


class Region(TsregModel):
    """Region of interest in the world frame, metres; the table top is z = 0."""

    x: Range = Field((0.25, 0.85), description="metres, world x (low, high)")
    y: Range = Field((-0.40, 0.40), description="metres, world y (low, high)")
    z: Range = Field((0.002, 0.10), description="metres; the lower bound removes the table")


class Cleanup(TsregModel):
    """open3d voxel downsampling and statistical outlier removal of each state's points."""

    voxel_m: float = Field(
        0.003, gt=0.0, le=0.01, description="metres; finer than curve.bin_m (checked)"
    )
    outlier_neighbours: int = Field(12, ge=2, le=200, description="neighbours per point")
    outlier_std: float = Field(
        2.0, gt=0.0, le=20.0, description="standard deviations beyond which a point is dropped"
    )


class Curve(TsregModel):
    """Ordering the points end to end and resampling them as nodes."""

    nodes: int = Field(50, ge=3, le=1000, description="nodes per state (NodeSet.nodes)")
    bin_m: float = Field(
        0.01,
        gt=0.0,
        le=0.02,
        description="metres of arc length over which points are averaged; coarser bins cut "
        "the corners of a curled rope",
    )
    smooth_bins: int = Field(
        7, ge=0, le=25, description="bins a cubic smoothing window spans (below 5: no smoothing)"
    )
    link_voxel_m: float = Field(
        0.01, gt=0.0, le=0.03, description="metres; grid of the spanning-tree ordering"
    )
    surface_offset_m: float = Field(
        0.0039,
        ge=0.0,
        le=0.05,
        description="metres: the seen surface lies this much nearer the camera than the axis "
        "(pi/4 of the radius for a round rope, 0 for a flat edge)",
    )
    reference_point: tuple[float, float] = Field(
        (0.62, 0.30),
        description="world x, y, metres: node 0 of the first state of each recording is the "
        "end nearest it (put it by the end that is pinned, or that the demonstration starts "
        "from)",
    )
    direction: Literal["previous", "reference"] = Field(
        "previous",
        description="later states: node 0 is the end nearest the previous state's node 0 "
        "(previous) or the end nearest reference_point (reference)",
    )
    pinned: list[int] = Field(
        default_factory=list,
        description="node indices held fixed in the scene (NodeSet.pinned) of every state of "
        "the recording; negative counts from the last node",
    )


class Tracking(TsregModel):
    """CPD tracking of the nodes through the frames between two states (for self-crossings)."""

    enabled: bool = Field(True, description="follow the nodes from state to state")
    pixel_stride: int = Field(2, ge=1, le=8, description="every n-th pixel of in-between frames")
    voxel_m: float = Field(0.006, gt=0.0, le=0.03, description="metres; one point per voxel")
    beta: float = Field(0.7, gt=0.0, le=100.0, description="CPD kernel width, normalised units")
    lam: float = Field(0.5, gt=0.0, le=1000.0, description="CPD smoothness weight")
    w: float = Field(0.05, ge=0.0, lt=1.0, description="CPD outlier weight, 0-1")
    max_iter: int = Field(30, ge=1, le=1000, description="CPD iterations per frame at most")
    tol: float = Field(
        1e-4, ge=0.0, le=1.0, description="CPD stops at this relative objective change"
    )
    still_m: float = Field(
        0.003,
        ge=0.0,
        le=0.05,
        description="metres: a frame whose points moved less than this is not registered",
    )
    sigma_init_m: float = Field(
        0.03,
        gt=0.0,
        le=0.5,
        description="metres: initial mixture width, about the largest motion per frame",
    )
    grasp_radius_m: float = Field(
        0.03, gt=0.0, le=0.2, description="metres: a closing gripper this near a node holds it"
    )
    spread_m: float = Field(
        0.12,
        gt=0.0,
        le=2.0,
        description="metres of rope along which a held node's motion is predicted",
    )


class ExtractConfig(TsregModel):
    """How `tsreg extract` turns a recording into node sets and a demonstration."""

    kind: ObjectKind = Field("rope", description="the object: a rope, or a cloth's edge")
    edge: Literal["marked", "far", "near", "left", "right"] = Field(
        "marked",
        description="cloth: 'marked' = the colour thresholds select the edge's hem; otherwise "
        "they select the whole cloth and its boundary on that side (far = +x) is the edge",
    )
    topics: Topics = Topics()
    colour: ColourThresholds = ColourThresholds()
    region: Region = Region()
    depth_range_m: Range = Field(
        (0.4, 4.0), description="metres along the optical axis; other readings are dropped"
    )
    min_pixels: int = Field(
        60, ge=1, le=1_000_000, description="fewer object points in a state is an error"
    )
    cleanup: Cleanup = Cleanup()
    curve: Curve = Curve()
    tracking: Tracking = Tracking()
    sync_tolerance_ms: float = Field(
        50.0,
        gt=0.0,
        le=1000.0,
        description="milliseconds: a colour and a depth image this close in time form a frame "
        "(nearest first, each image in one frame at most)",
    )
    sync_stamps: Literal["header", "log"] = Field(
        "header",
        description="which times pair colour with depth: the images' header stamps (when the "
        "camera took them) or the recorder's log times (when they arrived); markers, poses and "
        "grippers always go by log time",
    )

    @model_validator(mode="after")
    def _consistent(self) -> "ExtractConfig":
        bad = [i for i in self.curve.pinned if not -self.curve.nodes <= i < self.curve.nodes]
        if bad:
            raise ValueError(f"curve.pinned {bad} out of range for {self.curve.nodes} nodes")
        if self.cleanup.voxel_m >= self.curve.bin_m:
            raise ValueError(
                f"cleanup.voxel_m {self.cleanup.voxel_m:g} m must be finer than curve.bin_m "
                f"{self.curve.bin_m:g} m: each bin's median needs several points"
            )
        return self
