"""Poses as 4x4 matrices and FANUC X, Y, Z, W, P, R (fixed-axis X, then Y, then Z)."""

import warnings

import numpy as np
from scipy.spatial.transform import Rotation

from tsreg_cli.arrays import FloatArray


def pose_matrix(xyz: FloatArray, wpr_deg: FloatArray) -> FloatArray:
    """(..., 3) positions and (..., 3) W, P, R degrees -> (..., 4, 4) homogeneous matrices."""
    xyz = np.asarray(xyz, dtype=float)
    wpr = np.asarray(wpr_deg, dtype=float)
    shape = np.broadcast_shapes(xyz.shape, wpr.shape)[:-1]
    out = np.zeros((*shape, 4, 4))
    out[..., :3, :3] = (
        Rotation.from_euler("xyz", wpr.reshape(-1, 3), degrees=True)
        .as_matrix()
        .reshape(*wpr.shape[:-1], 3, 3)
    )
    out[..., :3, 3] = xyz
    out[..., 3, 3] = 1.0
    return out


def matrix_wpr(matrix: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(..., 4, 4) matrices -> ((..., 3) positions, (..., 3) W, P, R degrees)."""
    matrix = np.asarray(matrix, dtype=float)
    rot = Rotation.from_matrix(matrix[..., :3, :3].reshape(-1, 3, 3))
    with warnings.catch_warnings():
        # at P = +/-90 deg only W - R (or W + R) is defined; scipy then sets R = 0, as we want
        warnings.simplefilter("ignore", UserWarning)
        wpr = rot.as_euler("xyz", degrees=True).reshape(*matrix.shape[:-2], 3)
    return matrix[..., :3, 3].copy(), wpr


def yaw_matrix(xyz: tuple[float, float, float], yaw_deg: float) -> FloatArray:
    """(4, 4) frame at ``xyz`` turned by ``yaw_deg`` about z."""
    return pose_matrix(np.asarray(xyz, dtype=float), np.array([0.0, 0.0, yaw_deg]))


def wrap_deg(angle: FloatArray) -> FloatArray:
    """Angles wrapped into (-180, 180] degrees."""
    wrapped: FloatArray = 180.0 - np.mod(180.0 - np.asarray(angle, dtype=np.float64), 360.0)
    return wrapped
