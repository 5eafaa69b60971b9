"""LR Mate 200iD/7L kinematics: the chain, forward and inverse kinematics, FANUC J3 convention.

``lrmate`` holds the chain constants, limits and the J2/J3 conversion; ``solver`` forward and
inverse kinematics through py-opw-kinematics; ``config`` the F/N U/D T/B configuration of a
solution; ``poses`` homogeneous matrices and FANUC W, P, R; ``links`` the link frames, the arm's
points and its capsule envelope for collision checks (``link_envelopes`` the capsules derived from
the description's collision meshes, ``capsule_fit`` the fit that derives them). Joint values are
in the description convention unless a name says ``fanuc``.
"""

from tsreg_cli.kinematics.config import Config, turn_number
from tsreg_cli.kinematics.links import (
    Capsules,
    Gripper,
    arm_capsules,
    arm_points,
    link_capsules,
    link_frames,
)
from tsreg_cli.kinematics.lrmate import LIMITS_DEG, MAX_SPEED_DEG_S, REACH, from_fanuc, to_fanuc
from tsreg_cli.kinematics.poses import matrix_wpr, pose_matrix, wrap_deg, yaw_matrix
from tsreg_cli.kinematics.solver import (
    Branches,
    Choice,
    config_of,
    forward,
    inverse,
    solve_config,
    solve_nearest,
    within_limits,
)

__all__ = [
    "LIMITS_DEG",
    "MAX_SPEED_DEG_S",
    "REACH",
    "Branches",
    "Capsules",
    "Choice",
    "Config",
    "Gripper",
    "arm_capsules",
    "arm_points",
    "config_of",
    "forward",
    "from_fanuc",
    "inverse",
    "link_capsules",
    "link_frames",
    "matrix_wpr",
    "pose_matrix",
    "solve_config",
    "solve_nearest",
    "to_fanuc",
    "turn_number",
    "within_limits",
    "wrap_deg",
    "yaw_matrix",
]
