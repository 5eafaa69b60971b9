"""From masked pixels to cleaned world points: back-projection, region of interest, open3d."""

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.arrays import FloatArray
from tsreg_cli.extract.geometry import Intrinsics, pixel_rays
from tsreg_cli.models.extract_config import Cleanup, Region


def back_project(
    mask: NDArray[np.bool_],
    depth: NDArray[np.float32],
    cam: Intrinsics,
    world_from_camera: FloatArray,
    depth_range: tuple[float, float],
    *,
    stride: int = 1,
) -> FloatArray:
    """World points (K, 3) of the masked pixels that have a depth reading in range.

    ``mask`` and ``depth`` may be every ``stride``-th pixel of the images (``image[::stride,
    ::stride]``); pixel coordinates are scaled back to the full image. A camera with lens
    distortion has it undone (each pixel's ray from :func:`pixel_rays`).
    """
    vs, us = np.nonzero(mask)
    z = depth[vs, us].astype(np.float64)
    u, v = us * stride, vs * stride
    ok = (z >= depth_range[0]) & (z <= depth_range[1])  # NaN fails both
    u, v, z = u[ok], v[ok], z[ok]
    if cam.distortion:
        rays = pixel_rays(cam)[v, u]
        pc = np.column_stack([rays[:, 0] * z, rays[:, 1] * z, z])
    else:
        pc = np.column_stack([(u - cam.cx) * z / cam.fx, (v - cam.cy) * z / cam.fy, z])
    out: FloatArray = pc @ world_from_camera[:3, :3].T + world_from_camera[:3, 3]
    return out


def in_region(points: FloatArray, region: Region) -> FloatArray:
    keep = np.ones(len(points), dtype=bool)
    for axis, (lo, hi) in enumerate((region.x, region.y, region.z)):
        keep &= (points[:, axis] >= lo) & (points[:, axis] <= hi)
    return points[keep]


def clean(points: FloatArray, cleanup: Cleanup) -> FloatArray:
    """Voxel-downsample and drop statistical outliers (open3d)."""
    import open3d as o3d

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    pcd = pcd.voxel_down_sample(cleanup.voxel_m)
    if len(pcd.points) > cleanup.outlier_neighbours:
        pcd, _ = pcd.remove_statistical_outlier(cleanup.outlier_neighbours, cleanup.outlier_std)
    return np.asarray(pcd.points, dtype=np.float64)


def voxel_means(points: FloatArray, size: float) -> FloatArray:
    """One mean point per occupied voxel of ``size`` metres (numpy, for the tracking frames)."""
    if len(points) == 0:
        return points
    cells = np.floor(points / size).astype(np.int64)
    cells -= cells.min(axis=0)
    span = cells.max(axis=0) + 1
    keys = (cells[:, 0] * span[1] + cells[:, 1]) * span[2] + cells[:, 2]  # one integer per voxel
    _, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
    sums = np.stack([np.bincount(inverse, weights=points[:, d]) for d in range(3)], axis=1)
    out: FloatArray = sums / counts[:, None]
    return out
