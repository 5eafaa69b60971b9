"""The tangent-space representation of one object state (what `tangent` writes)."""

from pydantic import Field, model_validator

from tsreg_cli.models.base import TsregModel, Vec3
from tsreg_cli.models.nodes import ObjectKind


class TangentScaling(TsregModel):
    """How a tangent curve becomes the 2-D point set CPD registers (paper: index*10, degrees).

    x is a node's arc-length fraction along the curve times ``(M - 1) * index_scale``, M the
    training state's node count: the paper's index * 10 for nodes spaced evenly, and a test
    state of another node count or length spans the same x range as the training.
    """

    index_scale: float = Field(
        10.0,
        ge=1e-6,
        le=1e6,
        description="x of a node is its arc-length fraction * (M - 1) * index_scale, M the "
        "training's node count (node index * index_scale for evenly spaced nodes)",
    )
    angle_scale: float = Field(
        1.0, ge=1e-6, le=1e6, description="y of node i is its angle in degrees * angle_scale"
    )
    pitch_scale: float = Field(
        1.0,
        ge=1e-6,
        le=1e6,
        description="3-D tangent space: z of node i is its pitch above the table plane in degrees "
        "* pitch_scale (equal to angle_scale: a degree of pitch weighs what a degree of yaw does)",
    )


class TangentSet(TsregModel):
    """Angles of a curve in the table plane, plus what is needed to integrate it back.

    Node i < n-1 carries the angle of segment (i, i+1), measured from +x, unwrapped; the last node
    repeats the last segment's angle.
    """

    kind: ObjectKind = "rope"
    angles_rad: list[float] = Field(min_length=3, description="one per node, unwrapped, radians")
    segment_lengths: list[float] = Field(
        min_length=2, description="horizontal length of each segment (n-1), metres"
    )
    heights: list[float] = Field(min_length=3, description="z of each node, metres")
    dl: float = Field(gt=0, description="mean horizontal segment length, metres")
    length: float = Field(gt=0, description="3-D arc length of the curve, metres")
    anchor: int = Field(ge=0, description="node the integration starts from")
    anchor_position: Vec3 = Field(description="world position of the anchor node, metres")
    scaling: TangentScaling = TangentScaling()
    points: list[tuple[float, float]] = Field(
        description="the tangent point set (arc-length fraction * (n - 1) * index_scale, degrees "
        "* angle_scale), n this state's node count"
    )

    @model_validator(mode="after")
    def _consistent_lengths(self) -> "TangentSet":
        n = len(self.angles_rad)
        if len(self.heights) != n or len(self.points) != n or len(self.segment_lengths) != n - 1:
            raise ValueError(
                f"{n} angles need {n} heights, {n} points and {n - 1} segment lengths; got "
                f"{len(self.heights)}, {len(self.points)} and {len(self.segment_lengths)}"
            )
        if self.anchor >= n:
            raise ValueError(f"anchor {self.anchor} out of range for {n} nodes")
        return self
