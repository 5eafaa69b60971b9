"""The arms at one moment: each arm's last tool pose and gripper reading at or before it."""

import math
from typing import Any, NamedTuple

ARMS = ("left", "right")


class Quaternion(NamedTuple):
    x: float
    y: float
    z: float
    w: float


class Pose(NamedTuple):
    """A tool centre point pose in ``world``."""

    position: tuple[float, float, float]  # metres
    orientation: Quaternion


class ArmState(NamedTuple):
    """One arm's last messages; None until its topic has had one."""

    pose: Pose | None = None
    closed: bool | None = None


class Arms(NamedTuple):
    left: ArmState = ArmState()
    right: ArmState = ArmState()

    def of(self, arm: str) -> ArmState:
        """The state of ``arm`` ("left" or "right")."""
        state: ArmState = getattr(self, arm)
        return state


def pose_of(msg: Any) -> Pose:
    """The pose of a geometry_msgs/PoseStamped; ValueError if it is not a finite rigid pose."""
    p, q = msg.pose.position, msg.pose.orientation
    position = (float(p.x), float(p.y), float(p.z))
    quaternion = Quaternion(float(q.x), float(q.y), float(q.z), float(q.w))
    if not all(math.isfinite(v) for v in (*position, *quaternion)):
        raise ValueError(f"pose {position} {tuple(quaternion)} is not finite")
    if math.hypot(*quaternion) < 1e-9:
        raise ValueError("orientation quaternion (0, 0, 0, 0) is not a rotation")
    return Pose(position, quaternion)
