"""The LR Mate 200iD/7L's links as capsules (segments with a radius) for the collision check.

Each link of the ROS-Industrial description (base_link, link_1 .. link_6) has a frame: the
description's chain (facts/fanuc.md, joint origins and axes of lrmate200id7l_macro.xacro), joint
values in the description convention (J3 from the upper arm; the controller's J3 is
description J3 - J2). The envelope of each link is one or two capsules fixed in its frame,
derived from the description's collision mesh of the link so that they contain it
(:mod:`tsreg_cli.kinematics.link_envelopes`, tools/derive_envelopes.py); the gripper's body and
fingers, which the description does not have, are the cell's (``tool_shape``).
"""

from typing import Final, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.kinematics.link_envelopes import LINK_CAPSULES

JOINT_ORIGINS: Final[FloatArray] = np.array(
    [
        [0.0, 0.0, 0.330],
        [0.050, 0.0, 0.0],
        [0.0, 0.0, 0.440],
        [0.0, 0.0, 0.035],
        [0.420, 0.0, 0.0],
        [0.080, 0.0, 0.0],
    ]
)
"""(6, 3) origin of joint k in the frame of the link before it, metres (the description's)."""

JOINT_AXES: Final[FloatArray] = np.array(
    [
        [0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [-1.0, 0.0, 0.0],
    ]
)
"""(6, 3) axis of joint k in its own frame (the description's)."""

TOOL0_FROM_LINK6: Final[FloatArray] = np.array(
    [[0.0, 0.0, 1.0, 0.0], [0.0, -1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
)
"""tool0 (the flange, z out of it, x up at the zero pose) in link_6: the description's fixed
joint rpy (pi, -pi/2, 0)."""

LINK_NAMES: Final = tuple(c.name for c in LINK_CAPSULES)
"""Name of each link capsule (a link cut in two has two of the same name)."""


class Capsules(NamedTuple):
    """k capsules at m times: segment ends ``start``, ``end`` (m, k, 3) metres, ``radius`` (k,),
    ``names`` (k,) the link each is."""

    start: FloatArray
    end: FloatArray
    radius: FloatArray
    names: tuple[str, ...]


def _turns(axis: FloatArray, angle: FloatArray) -> FloatArray:
    """Unit ``axis`` (3,), angles (m,) radians -> (m, 3, 3) rotations (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    out: FloatArray = np.eye(3) + s * k + (1.0 - c) * (k @ k)
    return out


def link_frames(joints: FloatArray) -> FloatArray:
    """(m, 6) joints, degrees, description convention -> (m, 7, 4, 4) the frames of base_link
    and link_1 .. link_6 in the base-plate frame (base_link's), metres."""
    q = np.radians(np.atleast_2d(np.asarray(joints, dtype=float)))
    m = len(q)
    frames = np.zeros((m, 7, 4, 4))
    frames[:, 0] = np.eye(4)
    for k in range(6):
        step = np.zeros((m, 4, 4))
        step[:, :3, :3] = _turns(JOINT_AXES[k], q[:, k])
        step[:, :3, 3] = JOINT_ORIGINS[k]
        step[:, 3, 3] = 1.0
        frames[:, k + 1] = frames[:, k] @ step
    return frames


def arm_points(joints: FloatArray) -> FloatArray:
    """(m, 6) joints, degrees, description convention -> (m, 4, 3) shoulder (J2 axis), elbow (J3
    axis), wrist centre (J5 axis) and flange centre in the base-plate frame, metres."""
    frames = link_frames(joints)
    out: FloatArray = frames[:, [2, 3, 5, 6]][:, :, :3, 3]
    return out


class Gripper(NamedTuple):
    """The gripper's envelope: a body from the flange towards the TCP, then the fingers, which end
    at the TCP (metres)."""

    body_radius: float
    finger_length: float
    finger_radius: float


def _link_capsules(frames: FloatArray) -> Capsules:
    """The link capsules moved by the (m, 7, 4, 4) link frames."""
    chosen = frames[:, [c.link for c in LINK_CAPSULES]]
    rotation, origin = chosen[:, :, :3, :3], chosen[:, :, :3, 3]
    start = np.array([c.start for c in LINK_CAPSULES])
    end = np.array([c.end for c in LINK_CAPSULES])
    radius = np.array([c.radius for c in LINK_CAPSULES])
    moved_start = np.einsum("mkij,kj->mki", rotation, start) + origin
    moved_end = np.einsum("mkij,kj->mki", rotation, end) + origin
    return Capsules(moved_start, moved_end, radius, LINK_NAMES)


def link_capsules(joints: FloatArray) -> Capsules:
    """The capsules of the description's links at ``joints`` (m, 6, degrees, description
    convention) in the base-plate frame."""
    return _link_capsules(link_frames(joints))


def arm_capsules(joints: FloatArray, tool: FloatArray, gripper: Gripper) -> Capsules:
    """The links and gripper of the arm at ``joints`` (m, 6, degrees, description convention) in
    the base-plate frame; ``tool`` (4, 4) is the TCP on the flange (tool0)."""
    frames = link_frames(joints)
    links = _link_capsules(frames)
    flange_frame = frames[:, 6] @ TOOL0_FROM_LINK6
    flange = flange_frame[:, :3, 3]
    tcp = (flange_frame @ tool)[:, :3, 3]
    reach = np.linalg.norm(tcp - flange, axis=1, keepdims=True)
    root = tcp + (flange - tcp) * (gripper.finger_length / np.maximum(reach, 1e-9))
    starts = np.concatenate([links.start, np.stack([flange, root], axis=1)], axis=1)
    ends = np.concatenate([links.end, np.stack([root, tcp], axis=1)], axis=1)
    radius = np.array([*links.radius, gripper.body_radius, gripper.finger_radius])
    return Capsules(starts, ends, radius, (*links.names, "gripper", "fingers"))
