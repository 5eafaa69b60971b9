"""Rendering a scene mesh with open3d's CPU raycaster: true z-depth and shaded colour."""

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.arrays import FloatArray
from tsreg_cli.sample.camera import Camera
from tsreg_cli.sample.meshes import Mesh

_LIGHT = np.array([0.25, -0.15, 1.0]) / np.linalg.norm([0.25, -0.15, 1.0])


class Render(NamedTuple):
    depth: NDArray[np.float32]  # (H, W) metres along the optical axis, inf where nothing was hit
    colour: FloatArray  # (H, W, 3) linear 0..1, before sensor effects


def render(camera: Camera, mesh: Mesh) -> Render:
    """Cast one ray per pixel; Lambert shading of the face albedo under a light from above."""
    import open3d as o3d

    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(
        o3d.core.Tensor(mesh.vertices.astype(np.float32)),
        o3d.core.Tensor(mesh.triangles.astype(np.uint32)),
    )
    rays = (
        _rays(camera)
        if camera.d
        else scene.create_rays_pinhole(
            o3d.core.Tensor(camera.k),
            o3d.core.Tensor(np.linalg.inv(camera.world_from_camera)),
            camera.width,
            camera.height,
        )
    )
    hit = scene.cast_rays(rays)
    # With rays whose camera-frame z component is 1 the hit distance is the z-depth.
    depth = hit["t_hit"].numpy()
    prim = hit["primitive_ids"].numpy().astype(np.int64)
    normals = hit["primitive_normals"].numpy().astype(np.float64)
    seen = np.isfinite(depth)
    albedo = np.zeros((*depth.shape, 3))
    albedo[seen] = mesh.colours[prim[seen]]
    direction = rays.numpy()[..., 3:]
    flip = np.sum(normals * direction, axis=-1) > 0
    normals[flip] *= -1.0
    lambert = np.clip(normals @ _LIGHT, 0.0, 1.0)
    colour = albedo * (0.35 + 0.65 * lambert)[..., None]
    return Render(depth, colour)


def _rays(camera: Camera) -> Any:
    """(H, W, 6) open3d rays through the lens: each pixel's ideal direction, camera z = 1."""
    import open3d as o3d

    grid = camera.ray_grid()
    local = np.concatenate([grid, np.ones((*grid.shape[:2], 1))], axis=-1)
    pose = camera.world_from_camera
    direction = local @ pose[:3, :3].T
    origin = np.broadcast_to(pose[:3, 3], direction.shape)
    rays = np.concatenate([origin, direction], axis=-1).astype(np.float32)
    return o3d.core.Tensor(rays)
