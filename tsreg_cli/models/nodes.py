"""Object states, key frames and demonstrations: what `extract` writes and `warp` reads."""

import math
from typing import Literal

from pydantic import Field, field_validator, model_validator

from tsreg_cli.models.base import MAX_STAMP_NS, AnglesDeg, TsregModel, Vec3

ObjectKind = Literal["rope", "cloth_edge"]
Arm = Literal["left", "right"]
GripperState = Literal["open", "closed"]

MIN_TABLE_EXTENT_M = 1e-9
"""Nodes closer than this to each other in (x, y) are one table-plane position (as for the
tangent angles: a shorter horizontal segment has no direction)."""


class NodeSet(TsregModel):
    """One state of the object: ordered nodes along a rope or a cloth edge."""

    kind: ObjectKind = "rope"
    frame_id: Literal["world"] = "world"
    stamp_ns: int = Field(
        0, ge=0, le=MAX_STAMP_NS, description="ROS time of the state, nanoseconds"
    )
    nodes: list[Vec3] = Field(min_length=3, description="metres, world frame, ordered end to end")
    pinned: list[int] = Field(
        default_factory=list, description="indices of nodes held fixed in the scene"
    )

    @field_validator("nodes")
    @classmethod
    def _spread_on_the_table(cls, nodes: list[Vec3]) -> list[Vec3]:
        x0, y0 = nodes[0][0], nodes[0][1]
        if not any(math.hypot(x - x0, y - y0) >= MIN_TABLE_EXTENT_M for x, y, _ in nodes):
            raise ValueError(
                f"all {len(nodes)} nodes lie at one table-plane position ({x0:.4g}, {y0:.4g}) m: "
                "an object state needs nodes along its length (they coincide, or stand in one "
                "vertical line, where no direction on the table is defined)"
            )
        return nodes

    @model_validator(mode="after")
    def _pinned_in_range(self) -> "NodeSet":
        bad = [i for i in self.pinned if not 0 <= i < len(self.nodes)]
        if bad:
            raise ValueError(f"pinned indices {bad} out of range for {len(self.nodes)} nodes")
        return self


class KeyFrame(TsregModel):
    """One recorded (or warped) gripper pose of one arm."""

    arm: Arm
    label: str = Field(min_length=1, description="e.g. approach, grasp, lift, place, release")
    position: Vec3 = Field(description="metres, world frame")
    wpr_deg: AnglesDeg = Field(description="FANUC W, P, R: fixed-axis X, Y, Z rotations, degrees")
    gripper: GripperState


class Step(TsregModel):
    """One operation of a demonstration: the object before and after, and the key frames."""

    before: NodeSet
    after: NodeSet
    keyframes: list[KeyFrame] = Field(min_length=1)


class Demonstration(TsregModel):
    """A training demonstration: its steps in the order they were taught."""

    steps: list[Step] = Field(min_length=1)

    @field_validator("steps")
    @classmethod
    def _same_node_count(cls, steps: list[Step]) -> list[Step]:
        counts = {len(s.before.nodes) for s in steps} | {len(s.after.nodes) for s in steps}
        if len(counts) > 1:
            raise ValueError(
                f"every state must have the same number of nodes, got {sorted(counts)}"
            )
        return steps
